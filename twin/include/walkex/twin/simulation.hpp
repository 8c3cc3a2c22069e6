// The physics of the digital twin: the machine as a Bullet btMultiBody (double precision) on
// the truth terrain, wheels in contact through the wheel–soil force element, the front
// parallelograms held by gear constraints. No Bullet type appears here: everything is in the
// model's coordinates (q, u) and SI units.
//
// Keeps references to the model and the terrain: both must outlive it. Not copyable (owns the
// Bullet world); movable.
#pragma once

#include <array>
#include <memory>

#include <Eigen/Core>

#include "walkex/model/model.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/wheel_soil_contact.hpp"

namespace walkex::twin {

/// Rigid contact of base, cabin and shovel with the terrain (a crash): penalty force elements on
/// sample points of each body's equivalent-inertia box (exact for single-box links), with
/// regularised Coulomb friction μ of the local soil.
struct RigidContactOptions {
  double stiffness = 1e7;       ///< N/m per contact point
  double damping = 2e5;         ///< N·s/m per contact point
  double slip_velocity = 0.01;  ///< m/s: friction is regularised below it
};

/// The end stops of every joint with position limits (a cylinder at the end of its stroke, a
/// slewing ring without one has none): a unilateral spring-damper past the limit that only pushes
/// back. Its stiffness and damping are ω² I and 2ζω I about the smallest inertia the joint can
/// move (1/(M⁻¹)_jj at the nominal posture), so that no stop rings faster than ω: the explicit
/// step stays stable (ω·dt = 0.3 at 1 kHz; it needs < 2), where a stop as stiff as steel would
/// not. At ω = 300 rad/s half its effort limit holds a leg's STEER 0.004 rad past its stop (0.035
/// rad at most as it arrives: Simulation.AJointPushedPastItsLimitRestsOnItsEndStop).
struct EndStopOptions {
  bool enabled = true;
  double omega = 300.0;  ///< rad/s
  double zeta = 1.0;
};

struct SimulationOptions {
  double physics_rate = 1000.0;  ///< Hz
  WheelGeometry wheel;
  ContactOptions contact;
  RigidContactOptions rigid;
  EndStopOptions end_stops;
};

class Simulation {
 public:
  /// The four wheels in the order LF, RF, LH, RH.
  static constexpr int kWheels = 4;

  Simulation(const model::Model& model, const terrain::Terrain& terrain,
             SimulationOptions options = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Sets the machine's state; mimic joints follow their masters.
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& u);
  void state(Eigen::VectorXd& q, Eigen::VectorXd& u) const;
  /// Efforts on the independent joints (size n_joints, in Model::joints() order), held until set
  /// again: N·m or N.
  void setJointEfforts(const Eigen::VectorXd& efforts);
  /// One physics step of 1/physics_rate s.
  void step();

  double time() const;
  double timeStep() const;
  /// The wheel–soil contact of the last step.
  const WheelContact& wheelContact(int wheel) const;
  /// The wheels' soil shear states: what a machine standing on the ground has built up to hold
  /// itself there. setState() clears them (a machine set down anew); setSoilStates() after it
  /// gives them back, so that a machine settled on a slope does not start by sliding.
  std::array<WheelSoilContact, kWheels> soilStates() const;
  void setSoilStates(const std::array<WheelSoilContact, kWheels>& states);
  /// A wheel's geometry in use (its radius the model's wheelRadius(wheel) when the options left
  /// it 0).
  const WheelGeometry& wheelGeometry(int wheel = 0) const;
  /// Points of base, cabin or shovel touching the terrain in the last step (0: no crash).
  int rigidContactPoints() const;
  /// The lowest point of the body, cabin and arm (every body off the legs, as its
  /// equivalent-inertia box) over the truth terrain, at the last step's kinematics, m (negative:
  /// below it; +inf off the terrain).
  double bodyClearance() const;
  const terrain::HeightField& terrainTruth() const;
  /// Whether any of them has touched the terrain since the last setState().
  bool crashed() const;
  /// The end stop's torque (force on a prismatic joint) on each joint at the last step, in
  /// Model::joints() order: 0 within the limits.
  const Eigen::VectorXd& endStopEfforts() const;
  /// World pose of a body's centre of mass as Bullet has it (for tests of the builder).
  Eigen::Vector3d bulletCenterOfMass(int body) const;
  Eigen::Matrix3d bulletPrincipalFrame(int body) const;
  /// The rotation from a body's frame to the principal-axis frame Bullet simulates it in.
  const Eigen::Matrix3d& principalAxes(int body) const;
  /// Largest |q_mimic − (scale·q_master + offset)| in Bullet's own joint positions, rad.
  double mimicError() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace walkex::twin
