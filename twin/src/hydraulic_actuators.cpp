#include "walkex/twin/hydraulic_actuators.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "walkex/common/config/field.hpp"

namespace walkex::twin {

DelayLine::DelayLine(double dead_time_s, double dt)
    : buffer_(static_cast<size_t>(std::lround(std::max(0.0, dead_time_s) / dt)), 0.0) {}

double DelayLine::push(double value) {
  if (buffer_.empty()) return value;
  const double out = buffer_[head_];
  buffer_[head_] = value;
  head_ = (head_ + 1) % buffer_.size();
  return out;
}

void DelayLine::reset(double value) {
  std::fill(buffer_.begin(), buffer_.end(), value);
  head_ = 0;
}

namespace {

// machine.yaml's reader has checked each parameter's range; which ones a joint needs depends on
// its actuation, known here.
double require(const model::JointActuation& j, const std::string& source, const char* key,
               const std::optional<double>& value) {
  if (!value)
    throw ConfigError(source, j.line, "joints." + j.name + ".hydraulics." + key,
                      "missing (the twin's actuator model needs it)");
  return *value;
}

}  // namespace

TorqueActuatorParams torqueActuatorParams(const model::JointActuation& j,
                                          const std::string& source) {
  const model::HydraulicParameters& h = j.hydraulics;
  TorqueActuatorParams p;
  p.dead_time_s = require(j, source, "dead_time_s", h.dead_time_s);
  p.pressure_time_constant_s =
      require(j, source, "pressure_time_constant_s", h.pressure_time_constant_s);
  p.coulomb_friction = require(j, source, "coulomb_friction", h.coulomb_friction);
  p.viscous_friction = require(j, source, "viscous_friction", h.viscous_friction);
  p.static_friction = require(j, source, "static_friction", h.static_friction);
  p.stribeck_velocity = require(j, source, "stribeck_velocity", h.stribeck_velocity);
  p.presliding_displacement =
      require(j, source, "presliding_displacement", h.presliding_displacement);
  p.flow_limited_speed = require(j, source, "flow_limited_speed", h.flow_limited_speed);
  p.effort_limit = j.limits.effort;
  return p;
}

VelocityActuatorParams velocityActuatorParams(const model::JointActuation& j,
                                              const std::string& source) {
  const model::HydraulicParameters& h = j.hydraulics;
  VelocityActuatorParams p;
  p.dead_time_s = require(j, source, "dead_time_s", h.dead_time_s);
  p.lag_time_constant_s = require(j, source, "lag_time_constant_s", h.lag_time_constant_s);
  p.dead_band = require(j, source, "dead_band", h.dead_band);
  p.flow_exponent = require(j, source, "flow_exponent", h.flow_exponent);
  p.gain_error = require(j, source, "gain_error", h.gain_error);
  p.load_droop = require(j, source, "load_droop", h.load_droop);
  p.velocity_limit = j.limits.velocity;
  p.effort_limit = j.limits.effort;
  return p;
}

TorqueActuatorParams varied(TorqueActuatorParams p, const ActuatorVariation& v) {
  p.dead_time_s *= v.dead_time_scale;
  p.pressure_time_constant_s *= v.time_constant_scale;
  p.gain *= 1.0 + v.gain_error;
  p.dead_band += v.dead_band;
  p.coulomb_friction *= v.friction_scale;
  p.viscous_friction *= v.friction_scale;
  p.static_friction *= v.friction_scale;
  p.flow_limited_speed *= v.flow_limit_scale;
  if (!(p.dead_band < 1.0))
    throw std::invalid_argument("dead band " + std::to_string(p.dead_band) +
                                " of the effort limit: expected below 1");
  return p;
}

VelocityActuatorParams varied(VelocityActuatorParams p, const ActuatorVariation& v) {
  p.dead_time_s *= v.dead_time_scale;
  p.lag_time_constant_s *= v.time_constant_scale;
  if (v.gain_error != 0.0 || v.flow_limit_scale != 1.0)  // (1 + e) − 1 need not give e back
    p.gain_error = (1.0 + p.gain_error + v.gain_error) * v.flow_limit_scale - 1.0;
  p.dead_band += v.dead_band;
  if (!(p.dead_band <= 0.9) || !(p.gain_error > -1.0))
    throw std::invalid_argument("dead band " + std::to_string(p.dead_band) +
                                " and full-scale flow " + std::to_string(1.0 + p.gain_error) +
                                ": expected a dead band up to 0.9 and a positive flow");
  return p;
}

TorqueActuator::TorqueActuator(const TorqueActuatorParams& params, double dt)
    : p_(params),
      delay_(params.dead_time_s, dt),
      alpha_(1.0 - std::exp(-dt / params.pressure_time_constant_s)),
      dt_(dt),
      sigma0_(params.static_friction / params.presliding_displacement),
      sigma1_(2.0 * std::sqrt(sigma0_ * params.inertia)) {}

double TorqueActuator::friction(double v) const {
  const double vs = p_.stribeck_velocity;
  const double level = p_.coulomb_friction +
                       (p_.static_friction - p_.coulomb_friction) * std::exp(-(v / vs) * (v / vs));
  return (v > 0.0 ? level : v < 0.0 ? -level : 0.0) + p_.viscous_friction * v;
}

double TorqueActuator::bristleFriction(double v) {
  // Elasto-plastic bristles (Dupont et al., 2002), a LuGre variant: dz/dt = v (1 − α(z, v) z/z_ss)
  // with z_ss = g(v)/σ0 the sliding deflection. α = 0 (pure elastic stick) up to the breakaway
  // deflection z_ba and while unloading, rising smoothly to 1 at z_ss. Plain LuGre (α ≡ 1) drifts
  // under any load below breakaway, and with the Stribeck drop a load rising at the pressure
  // lag's rate tore the light steer joints loose at 90 % of breakaway.
  const double vs = p_.stribeck_velocity;
  const double g = p_.coulomb_friction +
                   (p_.static_friction - p_.coulomb_friction) * std::exp(-(v / vs) * (v / vs));
  const double z0 = bristle_;
  if (g <= 0.0) {
    bristle_ = 0.0;  // no seal friction at all
  } else if (v != 0.0) {
    const double z_ss = g / sigma0_;
    const double z_ba = 0.9 * p_.coulomb_friction / sigma0_;
    const double loading = z0 * v > 0.0 ? std::abs(z0) : 0.0;
    if (loading >= z_ss) {
      // Sliding: linear in z for the held speed, integrated exactly towards the sliding deflection.
      const double target = std::copysign(z_ss, v);
      bristle_ = target + (z0 - target) * std::exp(-std::abs(v) * dt_ / z_ss);
    } else {
      double alpha = 0.0;
      if (loading > z_ba)
        alpha = 0.5 + 0.5 * std::sin(M_PI * (loading - 0.5 * (z_ss + z_ba)) / (z_ss - z_ba));
      bristle_ = z0 + v * dt_ * (1.0 - alpha * loading / z_ss);
      if (bristle_ * v > 0.0 && std::abs(bristle_) > z_ss) bristle_ = std::copysign(z_ss, v);
    }
  }
  const double dz = (bristle_ - z0) / dt_;
  // Constant bristle damping (not faded with speed as some LuGre variants do): on the light
  // steer joints the transient of a load change passes well above the Stribeck speed, and a
  // faded damper lets the presliding spring ring past breakaway.
  return sigma0_ * bristle_ + sigma1_ * dz + p_.viscous_friction * v;
}

double TorqueActuator::step(double command, double v) {
  // The relief valve caps the pressure the valve can ask for.
  double asked = p_.gain * command;
  if (p_.dead_band > 0.0) {  // the spool's overlap: nothing flows until the command passes it
    const double band = p_.dead_band * p_.effort_limit;
    asked = std::abs(asked) <= band ? 0.0 : asked - std::copysign(band, asked);
  }
  const double cmd = std::clamp(asked, -p_.effort_limit, p_.effort_limit);
  pressure_ += alpha_ * (delay_.push(cmd) - pressure_);
  // Pushing, the valve's orifice needs a pressure drop for the flow: Q ∝ √(p_s − p_L), so the
  // load pressure it can hold falls as (1 − (v/v_max)²) and vanishes at the flow-limited speed.
  // (A linear fall was used first: at 12 % of the top speed it took 12 % of the holding torque,
  // and a base lifting at 0.1 Hz lagged by 6 cm while lowering tracked.)
  const double push_speed = std::max(0.0, pressure_ >= 0.0 ? v : -v) / p_.flow_limited_speed;
  const double flow_factor = std::clamp(1.0 - push_speed * push_speed, 0.0, 1.0);
  friction_ = bristleFriction(v);
  return strength_ * pressure_ * flow_factor - friction_;
}

void TorqueActuator::reset(double pressure) {
  pressure_ = std::clamp(pressure, -p_.effort_limit, p_.effort_limit);
  delay_.reset(pressure_);
  bristle_ = friction_ = 0.0;
}

VelocityActuator::VelocityActuator(const VelocityActuatorParams& params, double dt)
    : p_(params),
      delay_(params.dead_time_s, dt),
      alpha_(1.0 - std::exp(-dt / params.lag_time_constant_s)) {}

double VelocityActuator::valveCurrent(double speed_command, double velocity_limit) {
  return std::clamp(speed_command / velocity_limit, -1.0, 1.0);
}

double VelocityActuator::trueSpeed(double current) const {
  const double u = std::clamp(current, -1.0, 1.0);
  const double a = std::abs(u);
  if (a <= p_.dead_band) return 0.0;
  const double s = (a - p_.dead_band) / (1.0 - p_.dead_band);
  return std::copysign((1.0 + p_.gain_error) * std::pow(s, p_.flow_exponent) * p_.velocity_limit,
                       u);
}

double VelocityActuator::step(double current, double load_effort) {
  const double droop = 1.0 - p_.load_droop * std::min(1.0, std::abs(load_effort) / p_.effort_limit);
  const double target = strength_ * trueSpeed(delay_.push(current)) * droop;
  speed_ += alpha_ * (target - speed_);
  return speed_;
}

void VelocityActuator::reset() {
  delay_.reset();
  speed_ = 0.0;
}

}  // namespace walkex::twin
