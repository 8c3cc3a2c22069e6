// Hydraulic actuator models of the digital twin: what a commanded torque or speed becomes at the
// joint. The controller knows none of their internals; it only sees what the sensors report.
//
// Torque joints (pressure-feedback valves on cylinders): the command passes a dead time, the
// pressure follows with a first-order lag and saturates at the relief pressure (the effort
// limit); the cylinder cannot push faster than its flow allows (the valve orifice's load
// pressure falls as 1 − (v/v_max)² while pushing); seal friction is Coulomb +
// viscous with a Stribeck rise to breakaway near standstill, as a LuGre bristle model: below
// breakaway the seals deflect elastically by at most the presliding displacement and the joint
// sticks; a narrow Stribeck dip, as on TELE, gives stick-slip. (A sign function regularised with
// tanh was tried first: it cannot stick, so a standing machine crept and swayed by stick-slip
// at ≈ 3–7 mm/s under a joint PD hold.)
//
// Velocity joints and wheel motors (proportional valves): the controller turns a speed command
// into valve current by a fixed linear calibration; the true current-to-flow map has a dead band,
// a power-law shape and a gain error, the drive follows with a dead time and a first-order lag,
// and it loses speed under load (leakage grows with pressure).
//
// Parameters come from machine.yaml's `hydraulics` entries (see assets/heap/machine.yaml).
// Copyable values; step() allocates nothing.
#pragma once

#include <vector>

#include "walkex/model/machine_config.hpp"

namespace walkex::twin {

/// A fixed dead time at the physics rate: what goes in comes out n steps later (0 before).
class DelayLine {
 public:
  DelayLine() = default;
  DelayLine(double dead_time_s, double dt);
  double push(double value);
  int steps() const { return static_cast<int>(buffer_.size()); }
  /// Empties the line, or fills it with a value held for longer than the dead time.
  void reset(double value = 0.0);

 private:
  std::vector<double> buffer_;
  size_t head_ = 0;
};

struct TorqueActuatorParams {
  double dead_time_s = 0.03;
  double pressure_time_constant_s = 0.05;
  double effort_limit = 1e5;  ///< N·m or N
  double coulomb_friction = 0.0;
  double viscous_friction = 0.0;          ///< per rad/s or m/s
  double static_friction = 0.0;           ///< breakaway
  double stribeck_velocity = 0.01;        ///< rad/s or m/s
  double presliding_displacement = 1e-3;  ///< rad or m: the seals' elastic travel at breakaway
  double flow_limited_speed = 0.5;        ///< rad/s or m/s
  /// kg·m² or kg: the smallest inertia the joint can move (1/(M⁻¹)_kk); not a machine.yaml key.
  /// The bristle damping is critical for it, so that the stiff presliding spring stays
  /// well damped at the physics rate.
  double inertia = 1.0;
  double gain = 1.0;       ///< delivered pressure ÷ commanded (a miscalibrated valve)
  double dead_band = 0.0;  ///< fraction of the effort limit the spool's overlap swallows
};

struct VelocityActuatorParams {
  double dead_time_s = 0.03;
  double lag_time_constant_s = 0.12;
  double dead_band = 0.0;       ///< fraction of full current with no flow
  double flow_exponent = 1.0;   ///< flow ∝ (normalised current past the dead band)^exponent
  double gain_error = 0.0;      ///< true full-scale speed = (1 + gain_error) · velocity_limit
  double load_droop = 0.0;      ///< fraction of speed lost at full rated effort
  double velocity_limit = 1.0;  ///< rad/s: what the calibration maps full current to
  double effort_limit = 1e4;    ///< N·m: rated effort
};

/// A twin's actuator built differently from machine.yaml's (a scenario's twin.actuators entry):
/// scales of its times and friction, and errors of its valve. Defaults change nothing.
struct ActuatorVariation {
  double dead_time_scale = 1.0;  ///< valve and hoses' dead time × this
  double time_constant_scale =
      1.0;                  ///< the pressure loop's (torque) or spool's (velocity) lag × this
  double gain_error = 0.0;  ///< torque: delivered pressure × (1 + this); velocity: added to its own
  double dead_band = 0.0;   ///< fraction of full command lost to spool overlap, added to its own
  double friction_scale = 1.0;  ///< torque joints' seal friction × this (the motors have none)
  double flow_limit_scale =
      1.0;       ///< the pump's flow share: flow-limited or full-scale speed × this
  int line = 0;  ///< of its entry, for errors found once the joints are known
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(dead_time_scale).in(0.0, 20.0).optional());
    a(WALKEX_FIELD(time_constant_scale).above(0.0, 20.0).optional());
    a(WALKEX_FIELD(gain_error).in(-0.9, 0.9).optional());
    a(WALKEX_FIELD(dead_band).in(0.0, 0.5).optional().doc("fraction of full command"));
    a(WALKEX_FIELD(friction_scale).in(0.0, 20.0).optional().doc("torque joints' seals"));
    a(WALKEX_FIELD(flow_limit_scale).above(0.0, 20.0).optional());
  }
};

/// The parameters with a variation applied; std::invalid_argument where the result leaves the
/// model's range (a velocity joint's dead band and gain error past ±0.9).
TorqueActuatorParams varied(TorqueActuatorParams p, const ActuatorVariation& v);
VelocityActuatorParams varied(VelocityActuatorParams p, const ActuatorVariation& v);

/// From a machine.yaml joint entry; throws model::ModelError naming the file, joint and key
/// when a parameter is missing or out of range.
TorqueActuatorParams torqueActuatorParams(const model::JointActuation& joint,
                                          const std::string& source);
VelocityActuatorParams velocityActuatorParams(const model::JointActuation& joint,
                                              const std::string& source);

class TorqueActuator {
 public:
  TorqueActuator(const TorqueActuatorParams& params, double dt);
  /// One physics step: the held command and the joint's speed in, the torque on the joint out.
  double step(double command, double joint_velocity);
  /// The pressure-generated torque (what the pressure sensors measure), before friction.
  double pressureTorque() const { return pressure_; }
  /// Seal friction in steady sliding at a joint speed (positive opposes positive motion): the
  /// Stribeck curve the bristle model settles to.
  double friction(double joint_velocity) const;
  /// The seal friction applied in the last step (from the bristle state).
  double lastFriction() const { return friction_; }
  /// Fault hooks: a weak actuator delivers `scale` of its pressure; a stuck one holds none.
  void setStrength(double scale) { strength_ = scale; }
  /// At rest, or (pressure ≠ 0) settled on that held torque: the dead time and lag are full of it.
  void reset(double pressure = 0.0);
  const TorqueActuatorParams& params() const { return p_; }

 private:
  TorqueActuatorParams p_;
  DelayLine delay_;
  double bristleFriction(double joint_velocity);  // advances the bristle state
  double alpha_;                                  // exact discretisation of the first-order lag
  double dt_;
  double sigma0_, sigma1_;  // bristle stiffness and damping
  double pressure_ = 0.0;
  double bristle_ = 0.0;  // LuGre z: mean seal deflection
  double friction_ = 0.0;
  double strength_ = 1.0;
};

class VelocityActuator {
 public:
  VelocityActuator(const VelocityActuatorParams& params, double dt);
  /// The controller's fixed calibration: speed command → normalised valve current in [−1, 1].
  static double valveCurrent(double speed_command, double velocity_limit);
  /// One physics step: valve current and the load the drive carries in, delivered speed out.
  double step(double valve_current, double load_effort);
  double deliveredSpeed() const { return speed_; }
  /// The true static map (no lag, no load): what a constant current settles to.
  double trueSpeed(double valve_current) const;
  void setStrength(double scale) { strength_ = scale; }
  void reset();
  const VelocityActuatorParams& params() const { return p_; }

 private:
  VelocityActuatorParams p_;
  DelayLine delay_;
  double alpha_;
  double speed_ = 0.0;
  double strength_ = 1.0;
};

}  // namespace walkex::twin
