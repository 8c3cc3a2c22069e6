// The ground's normal the whole-body controller's friction pyramids stand on (the contact
// kinematics keep +z: wbc/contact_kinematics.hpp), estimated from the legs themselves:
// the plane through the stance wheels' centres, fitted each tick and low-passed. On a uniform
// slope the centres lie in a plane parallel to the ground (each is one radius above its contact
// along the normal), so the plane's normal is the slope's; over a bump or a step it is the stance
// polygon's mean plane. Nothing here needs a map: the same estimate runs on the machine. Without
// three stance wheels that span an area, or for a fit tilted beyond max_tilt, the last estimate
// is kept (+z before the first).
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>

#include "walkex/interface/reference.hpp"

namespace walkex::control {

struct GroundNormalOptions {
  bool enabled = false;   ///< false: +z under every wheel
  double filter_s = 0.2;  ///< s: the low-pass's time constant
  double max_tilt = 0.6;  ///< rad: a steeper fit is not believed
};

class GroundNormal {
 public:
  explicit GroundNormal(GroundNormalOptions options = {});
  /// One tick: the wheel centres (I) and which wheels stand; dt in s (0: the first tick, the fit
  /// taken as it is). Returns the normal.
  const Eigen::Vector3d& update(const std::array<Eigen::Vector3d, interface::kLegs>& centres,
                                const std::array<bool, interface::kLegs>& stance, double dt);
  const Eigen::Vector3d& normal() const { return n_; }
  /// The least-squares plane z = a + b·x + c·y through the stance centres: its upward unit
  /// normal, or nothing with fewer than three of them or when they (nearly) lie on a line.
  static std::optional<Eigen::Vector3d> fit(
      const std::array<Eigen::Vector3d, interface::kLegs>& centres,
      const std::array<bool, interface::kLegs>& stance);

 private:
  GroundNormalOptions o_;
  Eigen::Vector3d n_ = Eigen::Vector3d::UnitZ();
  bool started_ = false;
};

}  // namespace walkex::control
