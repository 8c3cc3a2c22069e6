#include "walkex/model/data.hpp"

namespace walkex::model {

Data::Data(const Model& model)
    : R_world(model.nBodies(), Eigen::Matrix3d::Identity()),
      p_world(model.nBodies(), Eigen::Vector3d::Zero()),
      R_frame(model.nFrames(), Eigen::Matrix3d::Identity()),
      p_frame(model.nFrames(), Eigen::Vector3d::Zero()),
      S(model.nBodies(), Vector6d::Zero()),
      Y(model.nBodies()),
      V(model.nBodies(), Vector6d::Zero()),
      A_bias(model.nBodies(), Vector6d::Zero()),
      Yc(model.nBodies()),
      F(model.nBodies(), Vector6d::Zero()),
      A(model.nBodies(), Vector6d::Zero()),
      M(Eigen::MatrixXd::Zero(model.nu(), model.nu())),
      h(Eigen::VectorXd::Zero(model.nu())),
      tau(Eigen::VectorXd::Zero(model.nu())),
      J_com(Matrix3Xd::Zero(3, model.nu())) {}

}  // namespace walkex::model
