// Small value types shared by the model library's public headers.
#pragma once

#include <Eigen/Core>

namespace walkex::model {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// How a frame quantity is expressed. Both have the frame's origin as reference point.
enum class ReferenceFrame {
  kWorldAligned,  ///< axes of the inertial frame I (Pinocchio's LOCAL_WORLD_ALIGNED)
  kLocal,         ///< axes of the frame itself
};

}  // namespace walkex::model
