#include "walkex/interface/robot_interface.hpp"

#include <limits>

namespace walkex::interface {

Measurement::Measurement(const model::Model& model)
    : joint_position(
          Eigen::VectorXd::Constant(model.nJoints(), std::numeric_limits<double>::quiet_NaN())),
      joint_velocity(
          Eigen::VectorXd::Constant(model.nJoints(), std::numeric_limits<double>::quiet_NaN())),
      joint_effort(
          Eigen::VectorXd::Constant(model.nJoints(), std::numeric_limits<double>::quiet_NaN())) {}

Command::Command(const model::Model& model) : value(Eigen::VectorXd::Zero(model.nJoints())) {}

}  // namespace walkex::interface
