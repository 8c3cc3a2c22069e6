// Rotation helpers: skew matrix, exponential and logarithm maps, and the box-plus / box-minus
// operators on unit quaternions (Hamilton, stored x y z w as in q). Perturbations are local
// (right): q ⊞ δ = q ⊗ Exp(δ), q1 ⊟ q0 = Log(q0⁻¹ ⊗ q1), matching ω_IB expressed in B.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace walkex::model {

Eigen::Matrix3d skew(const Eigen::Vector3d& v);
/// Rotation vector → quaternion (exact for any angle; series near zero).
Eigen::Quaterniond quatExp(const Eigen::Vector3d& phi);
/// Quaternion → rotation vector with angle in [0, π]; the sign of q is irrelevant.
Eigen::Vector3d quatLog(const Eigen::Quaterniond& q);
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R);
Eigen::Quaterniond boxPlus(const Eigen::Quaterniond& q, const Eigen::Vector3d& delta);
Eigen::Vector3d boxMinus(const Eigen::Quaterniond& q1, const Eigen::Quaterniond& q0);

}  // namespace walkex::model
