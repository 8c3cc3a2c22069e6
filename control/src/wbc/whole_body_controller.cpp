#include "walkex/control/wbc/whole_body_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "walkex/common/check.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/rnea.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

constexpr int kLegs = interface::kLegs;
int nTorqueJoints(const model::Model& m) {
  int n = 0;
  for (const model::Joint& j : m.joints()) n += j.mode == model::ActuationMode::kTorque;
  return n;
}

}  // namespace

using Priorities = ControllerConfig::Priorities;
// Table I, in the order a level adds its tasks, each with the most rows it can have.
const std::array<WholeBodyController::EqualitySpec, WholeBodyController::kEqualityTaskCount>
    WholeBodyController::kEqualityTasks = {{
        {&Priorities::physics, [](const model::Model&) { return 6; },
         &WholeBodyController::formulateEomTask},
        {&Priorities::physics, [](const model::Model&) { return 2 * kLegs; },
         &WholeBodyController::formulateRollingTask},
        {&Priorities::physics, [](const model::Model&) { return kForces; },
         &WholeBodyController::formulateSwingForcesTask},
        {&Priorities::base_roll_pitch_height, [](const model::Model&) { return 3; },
         &WholeBodyController::formulateBaseRollPitchHeightTask},
        {&Priorities::base_yaw_xy, [](const model::Model&) { return 3; },
         &WholeBodyController::formulateBaseYawXyTask},
        {&Priorities::wheel_yaw, [](const model::Model&) { return kLegs; },
         &WholeBodyController::formulateWheelYawTask},
        {&Priorities::wheel_xy, [](const model::Model&) { return 2 * kLegs; },
         &WholeBodyController::formulateWheelXyTask},
        {&Priorities::swing, [](const model::Model&) { return 6; },
         &WholeBodyController::formulateShovelTask},
        {&Priorities::swing, [](const model::Model&) { return 3 * kLegs; },
         &WholeBodyController::formulateSwingWheelsTask},
        {&Priorities::regularization, [](const model::Model& m) { return m.nu() + kForces; },
         &WholeBodyController::formulateRegularizationTask},
    }};
const std::array<WholeBodyController::InequalitySpec, WholeBodyController::kInequalityTaskCount>
    WholeBodyController::kInequalityTasks = {{
        {&Priorities::physics, nTorqueJoints, &WholeBodyController::formulateTorqueLimits},
        {&Priorities::physics, [](const model::Model&) { return 5 * kLegs; },
         &WholeBodyController::formulateFrictionCone},
        {&Priorities::physics, [](const model::Model& m) { return m.nJoints(); },
         &WholeBodyController::formulateJointLimits},
    }};

int WholeBodyController::equalityCapacity(const model::Model& model) {
  int rows = 0;
  for (const EqualitySpec& t : kEqualityTasks) rows += t.max_rows(model);
  return rows;
}

int WholeBodyController::inequalityCapacity(const model::Model& model) {
  int rows = 0;
  for (const InequalitySpec& t : kInequalityTasks) rows += t.max_rows(model);
  return rows;
}

WholeBodyController::WholeBodyController(const model::Model& model, const ControllerConfig& config)
    : model_(model),
      config_(config),
      nu_(model.nu()),
      nj_(model.nJoints()),
      n_(model.nu() + kForces),
      force_scale_(model.totalMass() * model.gravity().norm()),
      data_(model),
      ref_data_(model),
      contacts_(model, model.wheelRadius()),
      load_contacts_(model, model.wheelRadius()),
      base_frame_(model.frameId("BASE")),
      shovel_frame_(model.frameId("SHOVEL")),
      J6_(6, model.nu()),
      hqp_(model.nu() + kForces, config.priorities.deepest(), equalityCapacity(model),
           inequalityCapacity(model)),
      udot_(Eigen::VectorXd::Zero(model.nu())),
      lambda_(Eigen::VectorXd::Zero(kForces)),
      tau_(Eigen::VectorXd::Zero(model.nJoints())) {
  for (const model::Joint& j : model.joints())
    if (j.mode == model::ActuationMode::kTorque) torque_joints_.push_back(j.index);
  for (int k = 0; k < kEqualityTaskCount; ++k) {
    const int rows = kEqualityTasks[k].max_rows(model);
    tasks_[k].A = Eigen::MatrixXd::Zero(rows, n_);
    tasks_[k].b = Eigen::VectorXd::Zero(rows);
  }
  for (int k = 0; k < kInequalityTaskCount; ++k) {
    const int rows = kInequalityTasks[k].max_rows(model);
    bounds_[k].D = Eigen::MatrixXd::Zero(rows, n_);
    bounds_[k].lower = bounds_[k].upper = Eigen::VectorXd::Zero(rows);
  }
  Task& reg = tasks_[kRegularization];
  reg.A.topLeftCorner(nu_, nu_).diagonal().setConstant(config.regularization.acceleration_weight);
  reg.A.bottomRightCorner(kForces, kForces)
      .diagonal()
      .setConstant(config.regularization.force_weight);
  reg.rows = n_;
  bounds_[kFriction].lower.setConstant(-kInf);
  bounds_[kJointLimits].D.middleCols(6, nj_).setIdentity();
  bounds_[kJointLimits].rows = nj_;
  bounds_[kTorqueLimits].rows = static_cast<int>(torque_joints_.size());
  base_.J.resize(6, model.nu());
}

// --- physics ---

void WholeBodyController::formulateEomTask(const interface::ReferencePoint&, Task& t) {
  // Base rows  M_b u̇ − Σ J_c,bᵀ λ = −h_b, divided by the total mass so that they read in m/s²
  // like the kinematic rows of the same level (with λ = W λ̃: see force_scale_).
  const double m = model_.totalMass();
  t.A.leftCols(nu_) = data_.M.topRows(6) / m;
  for (int l = 0; l < kLegs; ++l)
    t.A.block(0, nu_ + 3 * l, 6, 3) =
        -(force_scale_ / m) * load_contacts_.wheel(l).J.leftCols(6).transpose();
  t.b = -data_.h.head(6) / m;
  t.rows = 6;
}

void WholeBodyController::formulateRollingTask(const interface::ReferencePoint&, Task& t) {
  // The contact point keeps no lateral velocity (d/dt(e_y·v) = 0 keeps the term that lets a
  // wheel on a curve turn: e_y·a = −ė_y·v with ė_y = ω × e_y) and no normal acceleration (with a
  // damping of the normal velocity against drift).
  int r = 0;
  for (int l = 0; l < kLegs; ++l) {
    if (!stance_[l]) continue;
    const WheelContactKinematics& w = contacts_.wheel(l);
    t.A.row(r).setZero();
    t.A.row(r).head(nu_).noalias() = w.e_y.transpose() * w.J;
    t.b[r] = -w.e_y.dot(w.bias) - w.omega.cross(w.e_y).dot(w.velocity);
    ++r;
    t.A.row(r).setZero();
    t.A.row(r).head(nu_).noalias() = w.normal.transpose() * w.J;
    t.b[r] = -w.normal.dot(w.bias) - config_.wheels.normal_damping * w.normal.dot(w.velocity);
    ++r;
  }
  t.rows = r;
}

void WholeBodyController::formulateSwingForcesTask(const interface::ReferencePoint&, Task& t) {
  // A lifted wheel carries no force.
  int s = 0;
  t.A.setZero();
  for (int l = 0; l < kLegs; ++l) {
    if (stance_[l]) continue;
    t.A.block<3, 3>(s, nu_ + 3 * l).setIdentity();
    t.b.segment<3>(s).setZero();
    s += 3;
  }
  t.rows = s;
}

void WholeBodyController::formulateTorqueLimits(const interface::ReferencePoint&, Bounds& t) {
  // Through the EoM: τ_j = M_j u̇ + h_j − J_cjᵀ λ.
  for (size_t k = 0; k < torque_joints_.size(); ++k) {
    const int i = torque_joints_[k], row = 6 + i, kk = static_cast<int>(k);
    t.D.row(kk).head(nu_) = data_.M.row(row);
    for (int l = 0; l < kLegs; ++l)
      t.D.block<1, 3>(kk, nu_ + 3 * l) =
          -force_scale_ * load_contacts_.wheel(l).J.col(row).transpose();
    const double limit = model_.joints()[i].limits.effort;
    t.lower[kk] = -limit - data_.h[row];
    t.upper[kk] = limit - data_.h[row];
  }
}

void WholeBodyController::formulateFrictionCone(const interface::ReferencePoint&, Bounds& t) {
  // Inner pyramid |t·λ| ≤ μ/√2 n·λ about the ground's normal n (setFrictionConeNormal), its
  // edges along the wheel's rolling and axle directions projected onto the ground, n·λ ≥ f_min.
  const double mu = config_.contact.friction_coefficient / std::sqrt(2.0);
  const Eigen::Vector3d& n = cone_normal_;
  int r = 0;
  for (int l = 0; l < kLegs; ++l) {
    if (!stance_[l]) continue;
    const WheelContactKinematics& w = contacts_.wheel(l);
    Eigen::Vector3d tx = w.e_x - w.e_x.dot(n) * n;
    tx = tx.squaredNorm() > 1e-12 ? tx.normalized() : w.e_x;
    const Eigen::Vector3d ty = n.cross(tx);
    for (const Eigen::Vector3d* ti : {static_cast<const Eigen::Vector3d*>(&tx), &ty}) {
      for (double sign : {1.0, -1.0}) {
        t.D.row(r).setZero();
        t.D.block<1, 3>(r, nu_ + 3 * l) = (sign * *ti - mu * n).transpose();
        t.upper[r] = 0.0;
        ++r;
      }
    }
    t.D.row(r).setZero();
    t.D.block<1, 3>(r, nu_ + 3 * l) = -n.transpose();
    t.upper[r] = -config_.contact.min_normal_force / force_scale_;
    ++r;
  }
  t.rows = r;
}

void WholeBodyController::formulateJointLimits(const interface::ReferencePoint&, Bounds& t) {
  // As acceleration bounds: stop within the horizon T at the velocity limit and at the position
  // limits (from q + q̇T + ½q̈T² within [lower, upper]).
  const double T = config_.limits.horizon_s;
  for (const model::Joint& j : model_.joints()) {
    const int i = j.index;
    const double v = (*u_)[j.u_index];
    double lo = (-j.limits.velocity - v) / T, hi = (j.limits.velocity - v) / T;
    if (!j.continuous && std::isfinite(j.limits.lower)) {
      const double x = (*q_)[j.q_index];
      hi = std::min(hi, 2.0 * (j.limits.upper - x - v * T) / (T * T));
      lo = std::max(lo, 2.0 * (j.limits.lower - x - v * T) / (T * T));
      if (lo > hi) lo = hi = 0.5 * (lo + hi);  // outside already: back at the boundary's pace
    }
    t.lower[i] = lo;
    t.upper[i] = hi;
  }
}

// --- the base ---

void WholeBodyController::updateBaseErrors() {
  const ControllerConfig& c = config_;
  BaseErrors& e = base_;
  const Eigen::Matrix3d& R = data_.R_frame[base_frame_];
  const Eigen::Matrix3d& R_ref = ref_data_.R_frame[base_frame_];
  const auto world = model::ReferenceFrame::kWorldAligned;
  model::frameJacobian(model_, data_, base_frame_, world, e.J);
  e.bias = model::frameBiasAcceleration(model_, data_, base_frame_, world);
  e.twist = model::frameVelocity(model_, data_, base_frame_, world);
  e.twist_ref = model::frameVelocity(model_, ref_data_, base_frame_, world);
  e.e_rot = model::rotationLog(R_ref * R.transpose());  // in I
  e.e_pos = ref_data_.p_frame[base_frame_] - data_.p_frame[base_frame_];
  if (c.base.min_clearance_m > 0.0) {
    double ground = 0.0;
    int n = 0;
    for (int l = 0; l < kLegs; ++l)
      if (stance_[l]) ground += contacts_.wheel(l).point.z(), ++n;
    if (n > 0)
      e.e_pos.z() = std::max(e.e_pos.z(),
                             ground / n + c.base.min_clearance_m - data_.p_frame[base_frame_].z());
  }
  // Integral of the roll/pitch and height errors (clamped against windup at 0.1 rad·s, 0.1 m·s).
  if (dt_ > 0.0) {
    integral_rp_ = (integral_rp_ + dt_ * e.e_rot.head<2>()).cwiseMax(-0.1).cwiseMin(0.1);
    integral_z_ = std::clamp(integral_z_ + dt_ * e.e_pos.z(), -0.1, 0.1);
  }
}

void WholeBodyController::formulateBaseRollPitchHeightTask(const interface::ReferencePoint&,
                                                           Task& t) {
  const ControllerConfig& c = config_;
  const BaseErrors& e = base_;
  Eigen::Vector3d a_rot = c.base.roll_pitch.kp() * e.e_rot +
                          c.base.roll_pitch.kd() * (e.twist_ref.tail<3>() - e.twist.tail<3>());
  a_rot.head<2>() += c.base.roll_pitch.kp() * c.base.roll_pitch.integral * integral_rp_;
  t.A.setZero();
  t.A.block(0, 0, 2, nu_) = e.J.block(3, 0, 2, nu_);
  t.b.head<2>() = a_rot.head<2>() - e.bias.segment<2>(3);
  t.A.block(2, 0, 1, nu_) = e.J.block(2, 0, 1, nu_);
  t.b[2] = c.base.height.kp() * (e.e_pos.z() + c.base.height.integral * integral_z_) +
           c.base.height.kd() * (e.twist_ref[2] - e.twist[2]) - e.bias[2];
  t.rows = 3;
}

void WholeBodyController::formulateBaseYawXyTask(const interface::ReferencePoint&, Task& t) {
  const ControllerConfig& c = config_;
  const BaseErrors& e = base_;
  t.A.setZero();
  t.A.block(0, 0, 1, nu_) = e.J.block(5, 0, 1, nu_);
  t.b[0] =
      c.base.yaw.kp() * e.e_rot.z() + c.base.yaw.kd() * (e.twist_ref[5] - e.twist[5]) - e.bias[5];
  t.A.block(1, 0, 2, nu_) = e.J.block(0, 0, 2, nu_);
  t.b.segment<2>(1) = c.base.xy.kp() * e.e_pos.head<2>() +
                      c.base.xy.kd() * (e.twist_ref.head<2>() - e.twist.head<2>()) -
                      e.bias.head<2>();
  t.rows = 3;
}

// --- stance wheels: heading (eq. 12–14) and contact point along e_x, e_y ---

void WholeBodyController::formulateWheelYawTask(const interface::ReferencePoint& ref, Task& t) {
  const ControllerConfig& c = config_;
  int ry = 0;
  for (int l = 0; l < kLegs; ++l) {
    if (!stance_[l]) continue;
    const WheelContactKinematics& w = contacts_.wheel(l);
    const int f = contacts_.frame(l);
    const Eigen::Matrix3d& Rw_ref = ref_data_.R_frame[f];
    // The planned heading defined as the measured one is: the rolling direction from the axle.
    const Eigen::Vector3d axle_ref = Rw_ref.col(1) - Rw_ref.col(1).dot(w.normal) * w.normal;
    const Eigen::Vector3d ex_ref = axle_ref.normalized().cross(w.normal);
    const double yaw_ref = std::atan2(ex_ref.y(), ex_ref.x());
    const double rate_ref =
        model::frameVelocity(model_, ref_data_, f, model::ReferenceFrame::kWorldAligned)[5];
    t.A.row(ry).setZero();
    t.A.row(ry).head(nu_).noalias() = w.normal.transpose() * w.J_frame.bottomRows<3>();
    // Besides the planned heading, steer towards the planned wheel position while rolling (a
    // pure-pursuit term): δ is the angle from the direction of travel (e_x, or −e_x reversing)
    // to the target, its gain K_pe grows with the planned wheel speed, 0 at standstill.
    const double spin_ref = w.e_x.dot(ref.wheel_velocity[l]) / contacts_.radius();
    const Eigen::Vector3d to_target = ref.wheel_position[l] - w.point;
    const double sgn = spin_ref >= 0.0 ? 1.0 : -1.0;
    const double along = sgn * w.e_x.dot(to_target), across = sgn * w.e_y.dot(to_target);
    const double delta = std::hypot(along, across) > 1e-3 ? std::atan2(across, along) : 0.0;
    const double k_pe =
        c.wheels.pursuit.gain * std::min(1.0, std::abs(spin_ref) / c.wheels.pursuit.full_speed);
    t.b[ry] = c.wheels.yaw.kp() * wrapAngle(yaw_ref - w.yaw) +
              c.wheels.yaw.kd() * (rate_ref - w.normal.dot(w.omega)) + k_pe * delta -
              w.normal.dot(w.frame_bias.tail<3>());
    ++ry;
  }
  t.rows = ry;
}

void WholeBodyController::formulateWheelXyTask(const interface::ReferencePoint& ref, Task& t) {
  const ControllerConfig& c = config_;
  int rx = 0;
  for (int l = 0; l < kLegs; ++l) {
    if (!stance_[l]) continue;
    const WheelContactKinematics& w = contacts_.wheel(l);
    const Eigen::Vector3d a = c.wheels.xy.kp() * (ref.wheel_position[l] - w.point) +
                              c.wheels.xy.kd() * (ref.wheel_velocity[l] - w.velocity) - w.bias;
    for (const Eigen::Vector3d* e : {&w.e_x, &w.e_y}) {
      t.A.row(rx).setZero();
      t.A.row(rx).head(nu_).noalias() = e->transpose() * w.J;
      t.b[rx] = e->dot(a);
      ++rx;
    }
  }
  t.rows = rx;
}

// --- swing limbs ---

void WholeBodyController::formulateShovelTask(const interface::ReferencePoint& ref, Task& t) {
  // The arm is never in contact here: the shovel is a swing limb.
  const ControllerConfig& c = config_;
  const auto world = model::ReferenceFrame::kWorldAligned;
  model::frameJacobian(model_, data_, shovel_frame_, world, J6_);
  const model::Vector6d sb = model::frameBiasAcceleration(model_, data_, shovel_frame_, world);
  const model::Vector6d sv = model::frameVelocity(model_, data_, shovel_frame_, world);
  const Eigen::Matrix3d Rs_ref = ref.shovel_orientation.toRotationMatrix();
  const Eigen::Vector3d es_rot =
      model::rotationLog(Rs_ref * data_.R_frame[shovel_frame_].transpose());
  const Eigen::Vector3d es_pos = ref.shovel_position - data_.p_frame[shovel_frame_];
  t.A.leftCols(nu_) = J6_;
  t.b.head<3>() = c.shovel.position.kp() * es_pos +
                  c.shovel.position.kd() * (ref.shovel_twist.head<3>() - sv.head<3>()) -
                  sb.head<3>();
  t.b.tail<3>() = c.shovel.orientation.kp() * es_rot +
                  c.shovel.orientation.kd() * (ref.shovel_twist.tail<3>() - sv.tail<3>()) -
                  sb.tail<3>();
  t.rows = 6;
}

void WholeBodyController::formulateSwingWheelsTask(const interface::ReferencePoint& ref, Task& t) {
  // A lifted wheel's hub follows the reference (its contact point lifted by r).
  const ControllerConfig& c = config_;
  int rs = 0;
  for (int l = 0; l < kLegs; ++l) {
    if (stance_[l]) continue;
    const WheelContactKinematics& w = contacts_.wheel(l);
    const int f = contacts_.frame(l);
    const model::Vector6d v =
        model::frameVelocity(model_, data_, f, model::ReferenceFrame::kWorldAligned);
    const Eigen::Vector3d hub_ref = ref.wheel_position[l] + contacts_.radius() * w.normal;
    const Eigen::Vector3d a = c.shovel.position.kp() * (hub_ref - data_.p_frame[f]) +
                              c.shovel.position.kd() * (ref.wheel_velocity[l] - v.head<3>()) -
                              w.frame_bias.head<3>();
    t.A.middleRows(rs, 3).setZero();
    t.A.block(rs, 0, 3, nu_) = w.J_frame.topRows<3>();
    t.b.segment<3>(rs) = a;
    rs += 3;
  }
  t.rows = rs;
}

void WholeBodyController::formulateRegularizationTask(const interface::ReferencePoint&, Task&) {
  // ‖W x‖², W diagonal and constant: filled once by the constructor.
}

void WholeBodyController::addLevel(int level) {
  const Priorities& p = config_.priorities;
  for (int k = 0; k < kEqualityTaskCount; ++k) {
    const Task& t = tasks_[k];
    if (p.*kEqualityTasks[k].level == level && t.rows > 0)
      hqp_.addEquality(t.A.topRows(t.rows), t.b.head(t.rows));
  }
  for (int k = 0; k < kInequalityTaskCount; ++k) {
    const Bounds& t = bounds_[k];
    if (p.*kInequalityTasks[k].level == level && t.rows > 0)
      hqp_.addInequality(t.D.topRows(t.rows), t.lower.head(t.rows), t.upper.head(t.rows));
  }
}

bool WholeBodyController::update(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                 const interface::ReferencePoint& ref,
                                 const std::array<Eigen::Vector3d, interface::kLegs>& normals) {
  WALKEX_CHECK_SIZE(q.size(), model_.nq());
  WALKEX_CHECK_SIZE(u.size(), model_.nu());
  WALKEX_CHECK_SIZE(ref.q.size(), model_.nq());
  WALKEX_CHECK_SIZE(ref.u.size(), model_.nu());
  q_ = &q;
  u_ = &u;
  stance_ = ref.stance;
  dt_ = last_ref_t_ < 0.0 ? 0.0 : std::clamp(ref.t - last_ref_t_, 0.0, 0.1);
  last_ref_t_ = ref.t;
  model::forwardKinematics(model_, data_, q, u);
  model::massMatrix(model_, data_);
  model::nonlinearEffects(model_, data_);
  model::forwardKinematics(model_, ref_data_, ref.q, ref.u);
  contacts_.update(data_, normals);
  std::array<Eigen::Vector3d, interface::kLegs> ground;
  ground.fill(cone_normal_);
  load_contacts_.update(contacts_, data_, ground);

  updateBaseErrors();
  for (int k = 0; k < kEqualityTaskCount; ++k) (this->*kEqualityTasks[k].formulate)(ref, tasks_[k]);
  for (int k = 0; k < kInequalityTaskCount; ++k)
    (this->*kInequalityTasks[k].formulate)(ref, bounds_[k]);

  hqp_.reset();
  const int deepest = config_.priorities.deepest();
  for (int level = 1; level <= deepest; ++level) {
    hqp_.beginLevel();
    addLevel(level);
  }
  hqp_.solve();  // a failed lower level leaves the solution of those above it
  if (!hasSolution(hqp_.level(0).status)) return false;
  udot_ = hqp_.x().head(nu_);
  lambda_ = force_scale_ * hqp_.x().tail(kForces);
  // τ = M_j u̇ + h_j − Σ J_cjᵀ λ for every joint (velocity joints: what their drives will supply).
  tau_.noalias() = data_.M.bottomRows(nj_) * udot_;
  tau_ += data_.h.tail(nj_);
  for (int l = 0; l < interface::kLegs; ++l)
    tau_.noalias() -=
        load_contacts_.wheel(l).J.rightCols(nj_).transpose() * lambda_.segment<3>(3 * l);
  return true;
}

}  // namespace walkex::control
