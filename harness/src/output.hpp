// Small helpers the harness commands share: atomic output files and Euler angles for logs.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace walkex::harness {

/// Writes to path.tmp, then renames: a failed run leaves no partial file behind.
void writeAtomically(const std::string& path, const std::string& text);
/// Roll, pitch, yaw (Z-Y-X) of a rotation.
Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& R);
/// Of the base in a configuration q (quaternion at q[3..6], x y z w).
Eigen::Vector3d baseRollPitchYaw(const Eigen::VectorXd& q);

}  // namespace walkex::harness
