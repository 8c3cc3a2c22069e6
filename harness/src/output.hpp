// Small helpers the harness commands share: atomic output files, Euler angles for logs, and
// percentiles for timing figures.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "walkex/model/model.hpp"

namespace walkex::harness {

/// Writes to path.tmp, then renames: a failed run leaves no partial file behind.
void writeAtomically(const std::string& path, const std::string& text);
/// Text safe inside XML or HTML, in an element or a quoted attribute (control characters XML 1.0
/// forbids become '?').
std::string markupEscape(const std::string& s);
/// Roll, pitch, yaw (Z-Y-X) of a rotation.
Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& R);
/// Of the base in a configuration q (quaternion at q[3..6], x y z w).
Eigen::Vector3d baseRollPitchYaw(const Eigen::VectorXd& q);
/// The p-quantile (0 … 1; 1 the maximum) of the values, nearest rank; 0 when empty.
double percentile(std::vector<double> v, double p);

}  // namespace walkex::harness
