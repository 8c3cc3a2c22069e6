// A scenario's scripted reference, apart from reading the scenario (scenario.cpp): it needs the
// model's kinematics, the parser does not.
#include <cmath>
#include <stdexcept>

#include "walkex/harness/scenario.hpp"

namespace walkex::harness {
namespace {

constexpr double kDeg = M_PI / 180.0;

control::PostureSine postureSine(const ScenarioReference::PostureSine& p) {
  control::PostureSine c;
  c.height_amplitude = p.height_amplitude_m;
  c.roll_amplitude = p.roll_amplitude_deg * kDeg;
  c.pitch_amplitude = p.pitch_amplitude_deg * kDeg;
  c.frequency = p.frequency_hz;
  return c;
}

control::StraightDrive straightDrive(const ScenarioReference& r, double heading) {
  control::StraightDrive c;
  c.speed = r.drive.speed_mps;
  c.distance = r.drive.distance_m;
  c.acceleration = r.drive.acceleration_mps2;
  c.start_delay = r.drive.start_delay_s;
  c.curvature = r.type == ScenarioReference::Type::kDriveArc ? r.arc.curvature_per_m : 0.0;
  c.heading = heading;
  return c;
}

}  // namespace

interface::Reference scriptedReference(const model::Model& model, const Scenario& s,
                                       const Eigen::VectorXd& q0, double heading) {
  const double dt = 1.0 / s.control_rate_hz;
  using Type = ScenarioReference::Type;
  switch (s.reference.type) {
    case Type::kStand:
      return control::standReference(model, q0, s.duration_s, dt, heading);
    case Type::kPostureSine:
      return control::postureSineReference(model, q0, postureSine(s.reference.posture_sine),
                                           s.duration_s, dt, heading);
    case Type::kDriveStraight:
    case Type::kDriveArc: {
      const control::StraightDrive drive = straightDrive(s.reference, heading);
      // duration_s: auto: the reference ends where the drive stops; the run settles after it.
      return control::straightDriveReference(
          model, q0, drive, s.duration_auto ? control::straightDriveEndTime(drive) : s.duration_s,
          dt);
    }
    case Type::kPlanDrive:
    case Type::kPlanStep:
      break;
  }
  throw std::invalid_argument(
      s.source +
      ": a planned maneuver (plan_drive / plan_step) has no scripted reference: plan it first");
}

}  // namespace walkex::harness
