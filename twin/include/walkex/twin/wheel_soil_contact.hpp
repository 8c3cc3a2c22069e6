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
// (Wong, Theory of Ground Vehicles, ch. 2 and 4.)
//
// Where the wheel touches: rays from the centre in the wheel plane, every 5° around the rim,
// each meeting the height field at some distance t; its radial penetration is r − t (the radial
// spring model of tyre enveloping, Davis 1974). Each run of penetrating rays is one patch, at its
// deepest ray (refined between rays by a golden-section search), with its normal along that ray
// back to the centre, and its normal the ground's under the run. On a plane this is the rim point
// along −n and the plane's normal, the classic model; at a step edge it is a second patch ahead of
// the wheel, pushing it back and up, which a single patch below the centre cannot give (a wheel
// would drive into the step face until its centre crossed the edge, then be thrown up by the whole
// step height). The two deepest patches carry force, each with its own shear state.
#pragma once

#include <array>
#include <cstddef>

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

/// The contact of one wheel: the deepest patch's kinematics and forces, with `force` and `moment`
/// the resultant of every patch.
struct WheelContact {
  bool in_contact = false;
  int patches = 0;                                     ///< patches carrying force: 0, 1 or 2
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     ///< lowest rim point, in I
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< terrain normal there
  Eigen::Vector3d rolling = Eigen::Vector3d::UnitX();  ///< e_x: ⟂ axis and normal, forward
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     ///< resultant on the wheel, in I
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();    ///< resultant about the centre, in I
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

/// Where a patch touches: the deepest ray of a run of penetrating rays.
struct PatchGeometry {
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  ///< unit ray from the centre, in I
  double penetration = 0.0;                               ///< m, r − distance to the ground
  /// The ground's normals where the run's rays meet it, averaged with their penetrations as
  /// weights: a plane's own normal on a plane; where a patch spans flat ground and the foot of a
  /// ramp, a normal between the two, as the soil's pressure over the whole patch gives.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

/// At most two patches, deepest first: a fixed-size value, so that the twin's 1 kHz step does not
/// allocate.
struct Patches {
  std::array<PatchGeometry, 2> at{};
  int count = 0;
  std::size_t size() const { return static_cast<std::size_t>(count); }
  const PatchGeometry& operator[](std::size_t i) const { return at[i]; }
  /// Keeps `p` if it is among the two deepest so far.
  void offer(const PatchGeometry& p);
};

/// The patches of a wheel from rays around its rim; none when the wheel is clear of the ground or
/// off the height field. A centre at or below the ground gives one patch below it, its
/// penetration measured to the ground's local plane.
Patches findPatches(const WheelGeometry& wheel, const WheelState& state,
                    const terrain::HeightField& ground);

/// One wheel's contact with its patches' shear states. Copyable value.
class WheelSoilContact {
 public:
  /// Advances the shear states by dt and returns the contact. Off the height field: no contact.
  WheelContact update(const WheelGeometry& wheel, const WheelState& state,
                      const terrain::HeightField& ground, const terrain::SoilParameters& soil,
                      const ContactOptions& options, double dt);
  void reset() { patches_ = {}; }
  /// The deepest patch's shear displacement along (e_x, e_y), m.
  const Eigen::Vector2d& shearDisplacement() const { return patches_[0].shear; }

 private:
  struct PatchState {
    Eigen::Vector2d shear = Eigen::Vector2d::Zero();      ///< along (e_x, e_y), m
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< of its ray last step; 0: unused
  };
  std::array<PatchState, 2> patches_{};
};

}  // namespace walkex::twin
