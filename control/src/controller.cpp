#include "walkex/control/controller.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "walkex/control/flow_compensation.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/kinematics.hpp"

namespace walkex::control {
namespace {

double now_us() {
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Joint-position difference, wrapped for continuous joints.
double jointError(const model::Joint& j, double ref, double q) {
  const double e = ref - q;
  return j.continuous ? std::atan2(std::sin(e), std::cos(e)) : e;
}

bool endsWith(const std::string& name, const std::string& suffix) {
  return name.size() >= suffix.size() &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int legOf(const model::Joint& j) {
  for (int l = 0; l < interface::kLegs; ++l)
    if (j.name.rfind(interface::kLegNames[l], 0) == 0) return l;
  return -1;
}

}  // namespace

Controller::Controller(const model::Model& model, const ControllerConfig& config)
    : model_(model),
      config_(config),
      mixer_(model),
      wheel_(WheelSpeedGains{config.wheel_speed.kp, config.wheel_speed.ki,
                             config.wheel_speed.integral_limit, model.wheelRadius(),
                             model.joint(model.jointId("LF_WHEEL")).limits.velocity,
                             config.wheel_speed.dead_band, config.wheel_speed.dead_band_width,
                             config.wheel_speed.slip_freeze_mps, config.wheel_speed.slip_limit_mps,
                             config.wheel_speed.slip_limit_ratio}),
      steering_(SteeringGains{config.steering_compensation.gain,
                              config.steering_compensation.integral,
                              config.steering_compensation.max_angle_deg * M_PI / 180.0,
                              config.steering_compensation.full_speed_mps}),
      compensated_(model),
      ik_(model, config),
      q_(model.nominalConfiguration()),
      u_(Eigen::VectorXd::Zero(model.nu())),
      torques_(Eigen::VectorXd::Zero(model.nJoints())),
      velocities_(Eigen::VectorXd::Zero(model.nJoints())) {
  for (const model::Joint& j : model.joints()) leg_of_.push_back(legOf(j));
  normals_.fill(Eigen::Vector3d::UnitZ());
  // A heading correction δ is δ / (∂ψ_wheel/∂q_STEER) of STEER: the legs' steering axes need not
  // point up (a mirrored leg's turns the wheel the other way).
  model::Data data(model);
  model::forwardKinematics(model, data, model.nominalConfiguration());
  model::Matrix6Xd J(6, model.nu());
  for (int l = 0; l < interface::kLegs; ++l) {
    const std::string leg = interface::kLegNames[l];
    const model::Joint& steer = model.joint(model.jointId(leg + "_STEER"));
    wheel_centre_frame_[l] = model.frameId(leg + "_WHEEL_CENTER");
    model::frameJacobian(model, data, wheel_centre_frame_[l], model::ReferenceFrame::kWorldAligned,
                         J);
    steer_q_[l] = steer.q_index;
    const double rate = J(5, steer.u_index);
    steer_per_heading_[l] = std::abs(rate) > 0.1 ? 1.0 / rate : 0.0;
  }
}

const interface::ReferencePoint& Controller::compensated(const interface::ReferencePoint& ref) {
  if (!steering_.enabled()) return ref;
  compensated_ = ref;
  for (int l = 0; l < interface::kLegs; ++l)
    if (ref.stance[l]) compensated_.q[steer_q_[l]] += steer_per_heading_[l] * steering_.angle();
  return compensated_;
}

void Controller::assembleState(const interface::Measurement& m, const interface::EstimatedState& s,
                               const interface::ReferencePoint& ref) {
  q_.head<3>() = s.position;
  q_.segment<4>(3) = s.orientation.normalized().coeffs();
  u_.head<3>() = s.linear_velocity;
  u_.segment<3>(3) = s.angular_velocity;
  ground_slip_ = s.ground_slip;
  for (const model::Joint& j : model_.joints()) {
    const int i = j.index;
    // No encoder (wheels) or a dropped sensor: the reference's position (irrelevant for the
    // wheels: their frames do not spin) and, for a wheel, the speed last commanded.
    const bool read =
        j.has_encoder && std::isfinite(m.joint_position[i]) && std::isfinite(m.joint_velocity[i]);
    q_[j.q_index] = read ? m.joint_position[i] : ref.q[j.q_index];
    u_[j.u_index] = read ? m.joint_velocity[i] : ref.u[j.u_index];
  }
  for (int l = 0; l < interface::kLegs; ++l) {
    const model::Joint& w = model_.joint(mixer_.wheelJoint(l));
    u_[w.u_index] = wheel_speed_[l];
  }
}

void Controller::finish(const interface::ReferencePoint& ref, const model::Data& data,
                        const ContactKinematics& contacts, const Eigen::VectorXd& swing_damping,
                        double dt, interface::Command& out) {
  if (ik_.update(data, contacts, q_, u_, ref)) {
    velocities_ = ik_.jointVelocities();
  } else {  // joint space, should the IK's top level ever fail
    for (const model::Joint& j : model_.joints())
      velocities_[j.index] =
          ref.u[j.u_index] + config_.ik.gain * jointError(j, ref.q[j.q_index], q_[j.q_index]);
  }
  for (const model::Joint& j : model_.joints()) {
    const int i = j.index;
    const int leg = leg_of_[i];
    if (leg >= 0 && !ref.stance[leg] && mixer_.isTorqueJoint(i))
      torques_[i] += swing_damping[i] * (velocities_[i] - u_[j.u_index]);
  }
  for (int l = 0; l < interface::kLegs; ++l) {
    const WheelContactKinematics& w = contacts.wheel(l);
    hub_velocity_[l] = w.velocity;
    const bool sliding = slidesAcross(w.e_x, ground_slip_, config_.wheel_speed.slide_mps);
    wheel_speed_[l] = wheel_.update(l, w.point, w.e_x, ref.wheel_position[l], ref.wheel_velocity[l],
                                    ref.stance[l], dt, ref.pace, w.e_x.dot(w.velocity), sliding);
  }
  steering_.update(q_.head<3>(), ref, dt);
  for (const model::Joint& j : model_.joints()) {
    const int i = j.index;
    if (mixer_.isTorqueJoint(i))
      torques_[i] = flowCompensated(torques_[i], ref.u[j.u_index], j.limits.velocity,
                                    config_.flow_compensation.max_gain);
  }
  mixer_.mix(torques_, velocities_, wheel_speed_, out);
}

// ---------------------------------------------------------------------------------------------

WbcController::WbcController(const model::Model& model, const ControllerConfig& config)
    : Controller(model, config),
      wbc_(model, config),
      ground_(GroundNormalOptions{config.contact.normal_from_stance, config.contact.normal_filter_s,
                                  config.contact.max_normal_tilt_deg * M_PI / 180.0}) {
  const Eigen::VectorXd I = model::lightestJointInertias(model);
  stiffness_ = config.impedance.kp() * I;
  damping_ = config.impedance.kd() * I;
  viscous_ = Eigen::VectorXd::Zero(model.nJoints());
  for (const model::Joint& j : model.joints())
    for (const auto& [suffix, b] : config.friction_feedforward.viscous)
      if (endsWith(j.name, suffix)) viscous_[j.index] = b;
  for (const model::Joint& j : model.joints()) {
    const int i = j.index;
    double floor = 0.0;
    for (const auto& [suffix, per_effort] : config.impedance.stiffness_per_effort)
      if (endsWith(j.name, suffix)) floor = per_effort * j.limits.effort;
    if (floor > stiffness_[i]) {
      stiffness_[i] = floor;
      damping_[i] = std::max(damping_[i], floor * config.impedance.damping_time_s);
    }
  }
}

void WbcController::tick(const interface::Measurement& m, const interface::EstimatedState& state,
                         const interface::ReferencePoint& planned, double t,
                         interface::Command& out) {
  const double t0 = now_us();
  const interface::ReferencePoint& ref = compensated(planned);
  const double dt = last_t_ < 0.0 ? 0.0 : t - last_t_;
  last_t_ = t;
  assembleState(m, state, ref);
  // The wheel centres of the last tick's kinematics (none yet on the first: +z kept). The
  // pyramids stand on the ground's normal; the contact kinematics keep +z (normals_).
  if (dt > 0.0) {
    std::array<Eigen::Vector3d, interface::kLegs> centres;
    for (int l = 0; l < interface::kLegs; ++l)
      centres[l] = wbc_.data().p_frame[wheel_centre_frame_[l]];
    wbc_.setFrictionConeNormal(ground_.update(centres, ref.stance, dt));
  }
  const double w0 = now_us();
  if (wbc_.update(q_, u_, ref, normals_)) torques_ = wbc_.jointTorques();
  timing_.wbc_us = now_us() - w0;
  // Impedance on stance legs; seal friction fed forward along the planned joint velocities.
  for (const model::Joint& j : model_.joints()) {
    const int i = j.index;
    if (!mixer_.isTorqueJoint(i)) continue;
    const int leg = leg_of_[i];
    torques_[i] +=
        (leg < 0 ? config_.friction_feedforward.arm : config_.friction_feedforward.legs) *
            std::tanh(ref.u[j.u_index] / config_.friction_feedforward.velocity) +
        viscous_[i] * ref.u[j.u_index];
    if (leg >= 0 && ref.stance[leg])
      torques_[i] += stiffness_[i] * jointError(j, ref.q[j.q_index], q_[j.q_index]) +
                     damping_[i] * (ref.u[j.u_index] - u_[j.u_index]);
  }
  finish(ref, wbc_.data(), wbc_.contacts(), damping_, dt, out);
  timing_.total_us = now_us() - t0;
}

// ---------------------------------------------------------------------------------------------

JointPdController::JointPdController(const model::Model& model, const ControllerConfig& config)
    : Controller(model, config), data_(model), contacts_(model, model.wheelRadius()) {
  model::Data d(model);
  model::forwardKinematics(model, d, model.nominalConfiguration());
  model::massMatrix(model, d);
  kp_ = kd_ = ki_ = integral_ = no_damping_ = Eigen::VectorXd::Zero(model.nJoints());
  for (const model::Joint& j : model.joints()) {
    const int i = j.index;
    const double I = d.M(j.u_index, j.u_index);
    const SecondOrder& gain =
        legOf(j) >= 0 ? static_cast<const SecondOrder&>(config.joint_pd.legs) : config.joint_pd;
    kp_[i] = gain.kp() * I;
    kd_[i] = gain.kd() * I;
    ki_[i] = config.joint_pd.integral_omega * kp_[i];
  }
}

void JointPdController::tick(const interface::Measurement& m,
                             const interface::EstimatedState& state,
                             const interface::ReferencePoint& planned, double t,
                             interface::Command& out) {
  const double t0 = now_us();
  const interface::ReferencePoint& ref = compensated(planned);
  const bool first = last_t_ < 0.0;
  const double dt = first ? 0.0 : t - last_t_;
  last_t_ = t;
  assembleState(m, state, ref);
  for (const model::Joint& j : model_.joints()) {
    const int i = j.index;
    if (!mixer_.isTorqueJoint(i)) continue;
    const double e = jointError(j, ref.q[j.q_index], q_[j.q_index]);
    // Bumpless start: the integral begins at what the cylinders already hold (pressure sensors).
    if (first && std::isfinite(m.joint_effort[i]) && ki_[i] > 0.0)
      integral_[i] = (m.joint_effort[i] - kp_[i] * e) / ki_[i];
    integral_[i] += e * dt;
    torques_[i] = kp_[i] * e + kd_[i] * (ref.u[j.u_index] - u_[j.u_index]) + ki_[i] * integral_[i];
  }
  model::forwardKinematics(model_, data_, q_, u_);
  contacts_.update(data_, normals_);
  timing_.wbc_us = 0.0;
  finish(ref, data_, contacts_, no_damping_, dt, out);
  timing_.total_us = now_us() - t0;
}

std::unique_ptr<Controller> makeController(const std::string& name, const model::Model& model,
                                           const ControllerConfig& config) {
  if (name == "wbc") return std::make_unique<WbcController>(model, config);
  if (name == "joint-pd") return std::make_unique<JointPdController>(model, config);
  throw std::invalid_argument("--controller: expected 'wbc' or 'joint-pd', got '" + name + "'");
}

}  // namespace walkex::control
