#include "walkex/control/wbc/whole_body_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "walkex/model/crba.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/rnea.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

void sizeTask(WholeBodyController::Task& t, int rows, int n) {
  t.A = Eigen::MatrixXd::Zero(rows, n);
  t.b = Eigen::VectorXd::Zero(rows);
}

}  // namespace

WholeBodyController::WholeBodyController(const model::Model& model, const ControllerConfig& config, double wheel_radius)
    : model_(model), config_(config), nu_(model.nu()), nj_(model.nJoints()), n_(model.nu() + kForces),
      force_scale_(model.totalMass() * model.gravity().norm()), data_(model), ref_data_(model), contacts_(model, wheel_radius), base_frame_(model.frameId("BASE")),
      shovel_frame_(model.frameId("SHOVEL")), J6_(6, model.nu()),
      hqp_(model.nu() + kForces, config.priorities.deepest(),
           /*equality rows*/ 6 + 2 * interface::kLegs + kForces + 3 + 3 + interface::kLegs + 2 * interface::kLegs + 6 +
               3 * interface::kLegs + model.nu() + kForces,
           /*inequality rows*/ model.nJoints() + 5 * interface::kLegs + model.nJoints()),
      udot_(Eigen::VectorXd::Zero(model.nu())), lambda_(Eigen::VectorXd::Zero(kForces)),
      tau_(Eigen::VectorXd::Zero(model.nJoints())) {
  for (const model::Joint& j : model.joints())
    if (j.mode == model::ActuationMode::kTorque) torque_joints_.push_back(j.u_index - 6);
  sizeTask(eom_, 6, n_);
  sizeTask(rolling_, 2 * interface::kLegs, n_);
  sizeTask(swing_forces_, kForces, n_);
  sizeTask(base_rph_, 3, n_);
  sizeTask(base_yxy_, 3, n_);
  sizeTask(wheel_yaw_, interface::kLegs, n_);
  sizeTask(wheel_xy_, 2 * interface::kLegs, n_);
  sizeTask(shovel_, 6, n_);
  sizeTask(swing_wheels_, 3 * interface::kLegs, n_);
  sizeTask(regularization_, n_, n_);
  regularization_.A.topLeftCorner(nu_, nu_).diagonal().setConstant(config.acceleration_weight);
  regularization_.A.bottomRightCorner(kForces, kForces).diagonal().setConstant(config.force_weight);
  regularization_.rows = n_;
  const int nt = static_cast<int>(torque_joints_.size());
  D_torque_ = Eigen::MatrixXd::Zero(nt, n_);
  lo_torque_ = hi_torque_ = Eigen::VectorXd::Zero(nt);
  D_friction_ = Eigen::MatrixXd::Zero(5 * interface::kLegs, n_);
  lo_friction_ = Eigen::VectorXd::Constant(5 * interface::kLegs, -kInf);
  hi_friction_ = Eigen::VectorXd::Zero(5 * interface::kLegs);
  D_limits_ = Eigen::MatrixXd::Zero(nj_, n_);
  D_limits_.middleCols(6, nj_).setIdentity();
  lo_limits_ = hi_limits_ = Eigen::VectorXd::Zero(nj_);
}

void WholeBodyController::buildTasks(const interface::ReferencePoint& ref) {
  const ControllerConfig& c = config_;
  const Eigen::MatrixXd& M = data_.M;
  const Eigen::VectorXd& h = data_.h;

  // --- physics: EoM base rows  M_b u̇ − Σ J_c,bᵀ λ = −h_b, divided by the total mass so that
  // they read in m/s² like the kinematic rows of the same level (with λ = W λ̃: see kForceScale).
  const double m = model_.totalMass();
  eom_.A.leftCols(nu_) = M.topRows(6) / m;
  for (int l = 0; l < interface::kLegs; ++l)
    eom_.A.block(0, nu_ + 3 * l, 6, 3) = -(force_scale_ / m) * contacts_.wheel(l).J.leftCols(6).transpose();
  eom_.b = -h.head(6) / m;
  eom_.rows = 6;

  // Rolling: the contact point keeps no lateral velocity (d/dt(e_y·v) = 0 keeps the term that
  // lets a wheel on a curve turn: e_y·a = −ė_y·v with ė_y = ω × e_y) and no normal acceleration
  // (with a damping of the normal velocity against drift). Swing wheels carry no force.
  int r = 0, s = 0;
  swing_forces_.A.setZero();
  for (int l = 0; l < interface::kLegs; ++l) {
    const WheelContactKinematics& w = contacts_.wheel(l);
    if (!stance_[l]) {
      swing_forces_.A.block<3, 3>(s, nu_ + 3 * l).setIdentity();
      swing_forces_.b.segment<3>(s).setZero();
      s += 3;
      continue;
    }
    rolling_.A.row(r).setZero();
    rolling_.A.row(r).head(nu_).noalias() = w.e_y.transpose() * w.J;
    rolling_.b[r] = -w.e_y.dot(w.bias) - w.omega.cross(w.e_y).dot(w.velocity);
    ++r;
    rolling_.A.row(r).setZero();
    rolling_.A.row(r).head(nu_).noalias() = w.normal.transpose() * w.J;
    rolling_.b[r] = -w.normal.dot(w.bias) - c.wheel_normal_damping * w.normal.dot(w.velocity);
    ++r;
  }
  rolling_.rows = r;
  swing_forces_.rows = s;

  // Torque limits through the EoM: τ_j = M_j u̇ + h_j − J_cjᵀ λ.
  for (size_t k = 0; k < torque_joints_.size(); ++k) {
    const int i = torque_joints_[k];
    const int row = 6 + i;
    D_torque_.row(static_cast<int>(k)).head(nu_) = M.row(row);
    for (int l = 0; l < interface::kLegs; ++l)
      D_torque_.block<1, 3>(static_cast<int>(k), nu_ + 3 * l) = -force_scale_ * contacts_.wheel(l).J.col(row).transpose();
    const double limit = model_.joints()[i].limits.effort;
    lo_torque_[static_cast<int>(k)] = -limit - h[row];
    hi_torque_[static_cast<int>(k)] = limit - h[row];
  }

  // Friction: inner pyramid |t·λ| ≤ μ/√2 n·λ in the terrain-normal frame, n·λ ≥ f_min.
  const double mu = c.friction_coefficient / std::sqrt(2.0);
  friction_rows_ = 0;
  for (int l = 0; l < interface::kLegs; ++l) {
    if (!stance_[l]) continue;
    const WheelContactKinematics& w = contacts_.wheel(l);
    const Eigen::Vector3d t[2] = {w.e_x, w.e_y};
    for (const Eigen::Vector3d& ti : t) {
      for (double sign : {1.0, -1.0}) {
        D_friction_.row(friction_rows_).setZero();
        D_friction_.block<1, 3>(friction_rows_, nu_ + 3 * l) = (sign * ti - mu * w.normal).transpose();
        hi_friction_[friction_rows_] = 0.0;
        ++friction_rows_;
      }
    }
    D_friction_.row(friction_rows_).setZero();
    D_friction_.block<1, 3>(friction_rows_, nu_ + 3 * l) = -w.normal.transpose();
    hi_friction_[friction_rows_] = -c.min_normal_force / force_scale_;
    ++friction_rows_;
  }

  // --- base roll, pitch, height ---
  const Eigen::Matrix3d& R = data_.R_frame[base_frame_];
  const Eigen::Matrix3d& R_ref = ref_data_.R_frame[base_frame_];
  model::frameJacobian(model_, data_, base_frame_, model::ReferenceFrame::kWorldAligned, J6_);
  const model::Vector6d bias = model::frameBiasAcceleration(model_, data_, base_frame_, model::ReferenceFrame::kWorldAligned);
  const model::Vector6d twist = model::frameVelocity(model_, data_, base_frame_, model::ReferenceFrame::kWorldAligned);
  const model::Vector6d twist_ref = model::frameVelocity(model_, ref_data_, base_frame_, model::ReferenceFrame::kWorldAligned);
  const Eigen::Vector3d e_rot = model::rotationLog(R_ref * R.transpose());  // in I
  Eigen::Vector3d e_pos = ref_data_.p_frame[base_frame_] - data_.p_frame[base_frame_];
  if (c.base_min_clearance > 0.0) {
    double ground = 0.0;
    int n = 0;
    for (int l = 0; l < interface::kLegs; ++l)
      if (stance_[l]) ground += contacts_.wheel(l).point.z(), ++n;
    if (n > 0) e_pos.z() = std::max(e_pos.z(), ground / n + c.base_min_clearance - data_.p_frame[base_frame_].z());
  }
  // Integral of the roll/pitch and height errors (clamped against windup at 0.1 rad·s and 0.1 m·s).
  if (dt_ > 0.0) {
    integral_rp_ = (integral_rp_ + dt_ * e_rot.head<2>()).cwiseMax(-0.1).cwiseMin(0.1);
    integral_z_ = std::clamp(integral_z_ + dt_ * e_pos.z(), -0.1, 0.1);
  }
  Eigen::Vector3d a_rot = c.base_roll_pitch.kp() * e_rot + c.base_roll_pitch.kd() * (twist_ref.tail<3>() - twist.tail<3>());
  a_rot.head<2>() += c.base_roll_pitch.kp() * c.base_roll_pitch.integral * integral_rp_;
  base_rph_.A.setZero();
  base_rph_.A.block(0, 0, 2, nu_) = J6_.block(3, 0, 2, nu_);
  base_rph_.b.head<2>() = a_rot.head<2>() - bias.segment<2>(3);
  base_rph_.A.block(2, 0, 1, nu_) = J6_.block(2, 0, 1, nu_);
  base_rph_.b[2] = c.base_height.kp() * (e_pos.z() + c.base_height.integral * integral_z_) +
                   c.base_height.kd() * (twist_ref[2] - twist[2]) - bias[2];
  base_rph_.rows = 3;

  // --- base yaw, x, y ---
  base_yxy_.A.setZero();
  base_yxy_.A.block(0, 0, 1, nu_) = J6_.block(5, 0, 1, nu_);
  base_yxy_.b[0] = c.base_yaw.kp() * e_rot.z() + c.base_yaw.kd() * (twist_ref[5] - twist[5]) - bias[5];
  base_yxy_.A.block(1, 0, 2, nu_) = J6_.block(0, 0, 2, nu_);
  base_yxy_.b.segment<2>(1) = c.base_xy.kp() * e_pos.head<2>() + c.base_xy.kd() * (twist_ref.head<2>() - twist.head<2>()) -
                              bias.head<2>();
  base_yxy_.rows = 3;

  // --- stance wheels: heading and contact point along e_x, e_y ---
  int ry = 0, rx = 0;
  for (int l = 0; l < interface::kLegs; ++l) {
    if (!stance_[l]) continue;
    const WheelContactKinematics& w = contacts_.wheel(l);
    const int f = contacts_.frame(l);
    const Eigen::Matrix3d& Rw_ref = ref_data_.R_frame[f];
    // The planned heading defined as the measured one is: the rolling direction from the axle.
    const Eigen::Vector3d axle_ref = Rw_ref.col(1) - Rw_ref.col(1).dot(w.normal) * w.normal;
    const Eigen::Vector3d ex_ref = axle_ref.normalized().cross(w.normal);
    const double yaw_ref = std::atan2(ex_ref.y(), ex_ref.x());
    const double rate_ref = model::frameVelocity(model_, ref_data_, f, model::ReferenceFrame::kWorldAligned)[5];
    wheel_yaw_.A.row(ry).setZero();
    wheel_yaw_.A.row(ry).head(nu_).noalias() = w.normal.transpose() * w.J_frame.bottomRows<3>();
    // Eq. 12–14: besides the planned heading, steer towards the planned wheel position while
    // rolling (a pure-pursuit term): δ is the angle from the direction of travel (e_x, or −e_x
    // reversing) to the target, its gain K_pe grows with the planned wheel speed, 0 at standstill.
    const double spin_ref = w.e_x.dot(ref.wheel_velocity[l]) / contacts_.radius();
    const Eigen::Vector3d to_target = ref.wheel_position[l] - w.point;
    const double sgn = spin_ref >= 0.0 ? 1.0 : -1.0;
    const double along = sgn * w.e_x.dot(to_target), across = sgn * w.e_y.dot(to_target);
    const double delta = std::hypot(along, across) > 1e-3 ? std::atan2(across, along) : 0.0;
    const double k_pe = c.wheel_pursuit_gain * std::min(1.0, std::abs(spin_ref) / c.wheel_pursuit_full_speed);
    wheel_yaw_.b[ry] = c.wheel_yaw.kp() * wrapAngle(yaw_ref - w.yaw) + c.wheel_yaw.kd() * (rate_ref - w.normal.dot(w.omega)) +
                       k_pe * delta - w.normal.dot(w.frame_bias.tail<3>());
    ++ry;
    const Eigen::Vector3d a = c.wheel_xy.kp() * (ref.wheel_position[l] - w.point) +
                              c.wheel_xy.kd() * (ref.wheel_velocity[l] - w.velocity) - w.bias;
    for (const Eigen::Vector3d* e : {&w.e_x, &w.e_y}) {
      wheel_xy_.A.row(rx).setZero();
      wheel_xy_.A.row(rx).head(nu_).noalias() = e->transpose() * w.J;
      wheel_xy_.b[rx] = e->dot(a);
      ++rx;
    }
  }
  wheel_yaw_.rows = ry;
  wheel_xy_.rows = rx;

  // --- the shovel (a swing limb: the arm is never in contact here) ---
  model::frameJacobian(model_, data_, shovel_frame_, model::ReferenceFrame::kWorldAligned, J6_);
  const model::Vector6d sb = model::frameBiasAcceleration(model_, data_, shovel_frame_, model::ReferenceFrame::kWorldAligned);
  const model::Vector6d sv = model::frameVelocity(model_, data_, shovel_frame_, model::ReferenceFrame::kWorldAligned);
  const Eigen::Matrix3d Rs_ref = ref.shovel_orientation.toRotationMatrix();
  const Eigen::Vector3d es_rot = model::rotationLog(Rs_ref * data_.R_frame[shovel_frame_].transpose());
  const Eigen::Vector3d es_pos = ref.shovel_position - data_.p_frame[shovel_frame_];
  shovel_.A.leftCols(nu_) = J6_;
  shovel_.b.head<3>() = c.shovel_position.kp() * es_pos + c.shovel_position.kd() * (ref.shovel_twist.head<3>() - sv.head<3>()) -
                        sb.head<3>();
  shovel_.b.tail<3>() = c.shovel_orientation.kp() * es_rot +
                        c.shovel_orientation.kd() * (ref.shovel_twist.tail<3>() - sv.tail<3>()) - sb.tail<3>();
  shovel_.rows = 6;

  // --- lifted wheels: the hub follows the reference (its contact point lifted by r) ---
  int rs = 0;
  for (int l = 0; l < interface::kLegs; ++l) {
    if (stance_[l]) continue;
    const WheelContactKinematics& w = contacts_.wheel(l);
    const int f = contacts_.frame(l);
    const model::Vector6d v = model::frameVelocity(model_, data_, f, model::ReferenceFrame::kWorldAligned);
    const Eigen::Vector3d hub_ref = ref.wheel_position[l] + contacts_.radius() * w.normal;
    const Eigen::Vector3d a = c.shovel_position.kp() * (hub_ref - data_.p_frame[f]) +
                              c.shovel_position.kd() * (ref.wheel_velocity[l] - v.head<3>()) - w.frame_bias.head<3>();
    swing_wheels_.A.middleRows(rs, 3).setZero();
    swing_wheels_.A.block(rs, 0, 3, nu_) = w.J_frame.topRows<3>();
    swing_wheels_.b.segment<3>(rs) = a;
    rs += 3;
  }
  swing_wheels_.rows = rs;
}

void WholeBodyController::addLevel(int level) {
  const auto& p = config_.priorities;
  const auto eq = [&](const Task& t) {
    if (t.rows > 0) hqp_.addEquality(t.A.topRows(t.rows), t.b.head(t.rows));
  };
  if (p.physics == level) {
    eq(eom_);
    eq(rolling_);
    eq(swing_forces_);
    if (!torque_joints_.empty()) hqp_.addInequality(D_torque_, lo_torque_, hi_torque_);
    if (friction_rows_ > 0)
      hqp_.addInequality(D_friction_.topRows(friction_rows_), lo_friction_.head(friction_rows_),
                         hi_friction_.head(friction_rows_));
    hqp_.addInequality(D_limits_, lo_limits_, hi_limits_);
  }
  if (p.base_roll_pitch_height == level) eq(base_rph_);
  if (p.base_yaw_xy == level) eq(base_yxy_);
  if (p.wheel_yaw == level) eq(wheel_yaw_);
  if (p.wheel_xy == level) eq(wheel_xy_);
  if (p.swing == level) {
    eq(shovel_);
    eq(swing_wheels_);
  }
  if (p.regularization == level) eq(regularization_);
}

bool WholeBodyController::update(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const interface::ReferencePoint& ref,
                                 const std::array<Eigen::Vector3d, interface::kLegs>& normals) {
  stance_ = ref.stance;
  dt_ = last_ref_t_ < 0.0 ? 0.0 : std::clamp(ref.t - last_ref_t_, 0.0, 0.1);
  last_ref_t_ = ref.t;
  model::forwardKinematics(model_, data_, q, u);
  model::massMatrix(model_, data_);
  model::nonlinearEffects(model_, data_);
  model::forwardKinematics(model_, ref_data_, ref.q, ref.u);
  contacts_.update(data_, normals);

  // Joint limits as acceleration bounds: stop within the horizon T at the velocity limit and
  // at the position limits (from q + q̇T + ½q̈T² within [lower, upper]).
  const double T = config_.limit_horizon_s;
  for (const model::Joint& j : model_.joints()) {
    const int i = j.u_index - 6;
    const double v = u[j.u_index];
    double lo = (-j.limits.velocity - v) / T, hi = (j.limits.velocity - v) / T;
    if (!j.continuous && std::isfinite(j.limits.lower)) {
      const double x = q[j.q_index];
      hi = std::min(hi, 2.0 * (j.limits.upper - x - v * T) / (T * T));
      lo = std::max(lo, 2.0 * (j.limits.lower - x - v * T) / (T * T));
      if (lo > hi) lo = hi = 0.5 * (lo + hi);  // outside already: head back at the boundary's pace
    }
    lo_limits_[i] = lo;
    hi_limits_[i] = hi;
  }
  buildTasks(ref);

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
    tau_.noalias() -= contacts_.wheel(l).J.rightCols(nj_).transpose() * lambda_.segment<3>(3 * l);
  return true;
}

}  // namespace walkex::control
