// Wheel–soil contact as a terramechanics force element (no rigid Bullet contact): from the wheel's
// pose and motion and the truth height field, the sinkage of the lowest rim point, then
//   normal force   Bekker's rigid-wheel law  W = (3 − n)/3 · (k_c + b·k_φ) · √D · z^((2n+1)/2)
//                  plus damping on the sinkage rate (never pulling),
//   compaction     rolling resistance  R_c = (k_c + b·k_φ) · z^(n+1) / (n + 1),
//   shear          Janosi–Hanamoto on the patch's shear displacement j (a 2-D state along e_x,
//                  e_y): |F| = (A·c + W·tan φ)·(1 − e^(−|j|/K)), opposing j, plus damping on dj/dt,
//                  never above A·c + W·tan φ. j grows with the slip velocity of
//                  the rim against the ground and relaxes as soil passes through the patch,
//                  dj/dt = s − (|rω| / (L/2))·j, so steady rolling at slip i gives the mean patch
//                  displacement i·L/2 of Janosi's integral, and a standing wheel holds its load
//                  without creeping (a slip-ratio law cannot: it needs motion to make force).
// (Wong, Theory of Ground Vehicles, ch. 2 and 4.) Forces act at the contact point; the twin
// applies them to the wheel link as an external force.
#pragma once

#include <Eigen/Core>

#include "walkex/terrain/height_field.hpp"
#include "walkex/terrain/soil.hpp"

namespace walkex::twin {

struct WheelGeometry {
  double radius = 0.0;  ///< m; 0: the model's wheelRadius() (Simulation fills it in)
  double width = 0.6;   ///< m, the contact width b
};

struct WheelState {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    ///< in I
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();     ///< unit spin axis in I (the wheel's y)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< of the centre, in I
  double spin = 0.0;                                   ///< rad/s about `axis`
};

struct ContactOptions {
  double corner_mass = 3650.0;  ///< kg carried by one wheel, for the damping (a quarter machine)
  /// kg: the wheel's spin inertia seen at the rim, I_spin/r², for the damping of the shear mode
  /// along e_x. That mode moves the spinning wheel, not the machine: damped with the corner mass
  /// it is ≈ 10× over-damped and explicit integration at 1 kHz turns it into a 2-step
  /// oscillation (measured: the front wheels chattered at ±0.2 rad/s, saturating their
  /// traction, and the standing machine slid sideways at 1.7 mm/s). The Simulation sets it
  /// from the model's wheel body (HEAP: 100 kg).
  double rim_mass = 100.0;
  double damping_ratio = 0.7;   ///< of the sinkage mode linearised at the current sinkage
  double slip_velocity = 0.05;  ///< v_ε, m/s: slip is regularised below it
};

struct WheelContact {
  bool in_contact = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     ///< lowest rim point, in I
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< terrain normal there
  Eigen::Vector3d rolling = Eigen::Vector3d::UnitX();  ///< e_x: ⟂ axis and normal, forward
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     ///< on the wheel at `point`, in I
  double sinkage = 0.0;                                ///< m, along the normal
  double normal_force = 0.0;                           ///< N
  double traction = 0.0;                               ///< N along e_x (shear)
  double rolling_resistance = 0.0;                     ///< N, opposing motion along e_x
  double lateral_force = 0.0;                          ///< N along e_y = n × e_x
  double shear_limit = 0.0;                            ///< A·c + W·tan φ, N
  double slip = 0.0;  ///< longitudinal (rω − v_x)/max(|rω|, |v_x|, v_ε), in [−1, 1]
};

/// Bekker's static sinkage of a rigid wheel carrying `load` (the law's inverse, closed form).
double bekkerStaticSinkage(const WheelGeometry& wheel, const terrain::SoilParameters& soil,
                           double load);

/// One wheel's contact with its shear state. Copyable value.
class WheelSoilContact {
 public:
  /// Advances the shear state by dt and returns the contact. Off the height field: no contact.
  WheelContact update(const WheelGeometry& wheel, const WheelState& state,
                      const terrain::HeightField& ground, const terrain::SoilParameters& soil,
                      const ContactOptions& options, double dt);
  void reset() { shear_.setZero(); }
  const Eigen::Vector2d& shearDisplacement() const { return shear_; }

 private:
  Eigen::Vector2d shear_ = Eigen::Vector2d::Zero();  ///< along (e_x, e_y), m
};

}  // namespace walkex::twin
