#include "walkex/plan/plan_kinematics.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "walkex/model/kinematics.hpp"

namespace walkex::plan {

PlanKinematics::PlanKinematics(const model::Model& model)
    : model_(model), nx_(model.nu()), x_(Eigen::VectorXd::Zero(model.nu())) {
  for (std::size_t b = 1; b < model.bodies().size(); ++b)
    if (model.bodies()[b].parent < 0 || model.bodies()[b].parent >= static_cast<int>(b))
      throw std::logic_error("plan: kinematics: body " + model.bodies()[b].name +
                             " comes before its parent");
  chain_.reserve(32);
  columns_.resize(3, 32);
  setState(planCoordinates(model.nominalConfiguration()));
}

Eigen::VectorXd PlanKinematics::modelConfiguration(
    const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd q = model_.nominalConfiguration();
  q.head<3>() = x.head<3>();
  const Eigen::Quaterniond Q = Eigen::AngleAxisd(x[5], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(x[4], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(x[3], Eigen::Vector3d::UnitX());
  q.segment<4>(3) << Q.x(), Q.y(), Q.z(), Q.w();
  for (const model::Joint& j : model_.joints()) q[j.q_index] = x[j.u_index];
  return q;
}

Eigen::VectorXd PlanKinematics::planCoordinates(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Eigen::VectorXd x(nx_);
  x.head<3>() = q.head<3>();
  const Eigen::Matrix3d R = model::baseQuaternion(q).normalized().toRotationMatrix();
  x[4] = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  x[3] = std::atan2(R(2, 1), R(2, 2));
  x[5] = std::atan2(R(1, 0), R(0, 0));
  for (const model::Joint& j : model_.joints()) x[j.u_index] = q[j.q_index];
  return x;
}

Eigen::VectorXd PlanKinematics::modelVelocity(const Eigen::Ref<const Eigen::VectorXd>& x,
                                              const Eigen::Ref<const Eigen::VectorXd>& xd) const {
  Eigen::VectorXd u = xd;
  const double cr = std::cos(x[3]), sr = std::sin(x[3]), cp = std::cos(x[4]), sp = std::sin(x[4]);
  // ω_B for R = Rz(ψ) Ry(θ) Rx(φ): [φ̇ − sθ ψ̇; cφ θ̇ + sφ cθ ψ̇; −sφ θ̇ + cφ cθ ψ̇].
  u[3] = xd[3] - sp * xd[5];
  u[4] = cr * xd[4] + sr * cp * xd[5];
  u[5] = -sr * xd[4] + cr * cp * xd[5];
  return u;
}

void PlanKinematics::setState(const Eigen::Ref<const Eigen::VectorXd>& x) {
  x_ = x;
  chain_body_ = kNoChain;  // the chain is the last state's
  const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(x_.size());
  const std::uint64_t hash = std::hash<std::string_view>{}(
      std::string_view(reinterpret_cast<const char*>(x_.data()), bytes));
  hash_ = hash;
  const auto [first, last] = by_hash_.equal_range(hash);
  for (auto it = first; it != last; ++it) {
    const State& s = *states_[it->second];
    if (std::memcmp(s.x.data(), x_.data(), bytes) == 0) {
      state_ = &s;
      data_ = &s.data;
      ++reused_;
      return;
    }
  }
  if (used_ == kCachedStates) {  // full: start again (the entries' storage is kept)
    used_ = 0;
    by_hash_.clear();
  }
  if (used_ == static_cast<int>(states_.size())) states_.push_back(std::make_unique<State>(model_));
  State& s = *states_[used_];
  s.x = x_;
  model::forwardKinematics(model_, s.data, modelConfiguration(x_));
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(x_[5], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(x_[4], Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.yaw_axis = Eigen::Vector3d::UnitZ();
  s.pitch_axis = Rz * Eigen::Vector3d::UnitY();
  s.roll_axis = Rz * Ry * Eigen::Vector3d::UnitX();
  by_hash_.emplace(hash, used_++);
  state_ = &s;
  data_ = &s.data;
  ++computed_;
}

void PlanKinematics::chain(int body) {
  if (body == chain_body_)
    return;  // a row's queries ask for a body's chain several times at one state
  chain_body_ = body;
  chain_.clear();
  const Eigen::Vector3d r = x_.head<3>();
  for (int i = 0; i < 3; ++i) chain_.push_back({i, false, Eigen::Vector3d::Unit(i), r});
  chain_.push_back({5, true, state_->yaw_axis, r});
  chain_.push_back({4, true, state_->pitch_axis, r});
  chain_.push_back({3, true, state_->roll_axis, r});
  if (body <= 0) return;
  for (int j : model_.bodies()[body].support) {
    const model::Body& b = model_.bodies()[j];
    const Eigen::Vector3d a = data_->R_world[j] * b.axis * b.scale;
    chain_.push_back(
        {b.u_index, b.joint_type == model::JointType::kRevolute, a, data_->p_world[j]});
  }
}

void PlanKinematics::point(int body, const Eigen::Vector3d& p_body, Eigen::Vector3d& p,
                           Eigen::Ref<Eigen::Matrix3Xd> J) {
  chain(body);
  p = data_->p_world[body] + data_->R_world[body] * p_body;
  J.setZero();
  for (const Element& e : chain_)
    J.col(e.index) += e.revolute ? Eigen::Vector3d(e.a.cross(p - e.o)) : e.a;
}

void PlanKinematics::pointVelocity(int body, const Eigen::Vector3d& p_body,
                                   const Eigen::Ref<const Eigen::VectorXd>& xd, Eigen::Vector3d& v,
                                   Eigen::Ref<Eigen::Matrix3Xd> dv_dx) {
  chain(body);
  const Eigen::Vector3d p = data_->p_world[body] + data_->R_world[body] * p_body;
  const int n = static_cast<int>(chain_.size());
  for (int e = 0; e < n; ++e)
    columns_.col(e) =
        chain_[e].revolute ? Eigen::Vector3d(chain_[e].a.cross(p - chain_[e].o)) : chain_[e].a;
  // ∂(J ẋ)/∂θ_f = Σ_e ẋ_e ∂J_e/∂θ_f = a_f × Σ_{e≥f} ẋ_e J_e (f revolute) + (Σ_{e<f} ẋ_e a_e) × J_f,
  // the second sum over revolute e: the outer velocity from f on, the partial angular velocity
  // before it. Two sweeps instead of the pairs.
  Eigen::Vector3d outer = Eigen::Vector3d::Zero();
  for (int e = 0; e < n; ++e) outer += columns_.col(e) * xd[chain_[e].index];
  v = outer;
  dv_dx.setZero();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  for (int f = 0; f < n; ++f) {
    Eigen::Vector3d d = omega.cross(columns_.col(f));
    if (chain_[f].revolute) d += chain_[f].a.cross(outer);
    dv_dx.col(chain_[f].index) += d;
    const double rate = xd[chain_[f].index];
    outer -= columns_.col(f) * rate;
    if (chain_[f].revolute) omega += chain_[f].a * rate;
  }
}

void PlanKinematics::direction(int body, const Eigen::Vector3d& d_body, Eigen::Vector3d& d,
                               Eigen::Ref<Eigen::Matrix3Xd> dd_dx) {
  chain(body);
  d = data_->R_world[body] * d_body;
  dd_dx.setZero();
  for (const Element& e : chain_)
    if (e.revolute) dd_dx.col(e.index) += e.a.cross(d);
}

void PlanKinematics::bodyJacobian(int body, Eigen::Ref<Eigen::Matrix3Xd> Jv,
                                  Eigen::Ref<Eigen::Matrix3Xd> Jw) {
  chain(body);
  const Eigen::Vector3d& p = data_->p_world[body];
  Jv.setZero();
  Jw.setZero();
  for (const Element& e : chain_) {
    if (e.revolute) {
      Jv.col(e.index) += e.a.cross(p - e.o);
      Jw.col(e.index) += e.a;
    } else {
      Jv.col(e.index) += e.a;
    }
  }
}

void PlanKinematics::pointCurvature(int body, const Eigen::Vector3d& p_body,
                                    const Eigen::Vector3d& w, Eigen::Ref<Eigen::MatrixXd> Pxx) {
  chain(body);
  const Eigen::Vector3d p = data_->p_world[body] + data_->R_world[body] * p_body;
  const int n = static_cast<int>(chain_.size());
  for (int e = 0; e < n; ++e)
    columns_.col(e) =
        chain_[e].revolute ? Eigen::Vector3d(chain_[e].a.cross(p - chain_[e].o)) : chain_[e].a;
  for (int i = 0; i < n; ++i) {
    if (!chain_[i].revolute) continue;
    const Eigen::Vector3d wa = w.cross(chain_[i].a);  // w·(a_i × J_j) = (w × a_i)·J_j
    for (int j = i; j < n; ++j) {
      const double value = wa.dot(columns_.col(j));
      Pxx(chain_[i].index, chain_[j].index) += value;
      if (j != i) Pxx(chain_[j].index, chain_[i].index) += value;
    }
  }
}

void PlanKinematics::pointVelocityCurvature(int body, const Eigen::Vector3d& p_body,
                                            const Eigen::Ref<const Eigen::VectorXd>& xd,
                                            const Eigen::Vector3d& w,
                                            Eigen::Ref<Eigen::MatrixXd> Vxx) {
  chain(body);
  const Eigen::Vector3d p = data_->p_world[body] + data_->R_world[body] * p_body;
  const int n = static_cast<int>(chain_.size());
  // Ω_i (inclusive prefix over revolute elements) and U_j (exclusive suffix over all).
  Eigen::Matrix3Xd& omega = partial_omega_;
  Eigen::Matrix3Xd& outer = outer_velocity_;
  omega.resize(3, n);
  outer.resize(3, n);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int e = 0; e < n; ++e) {
    columns_.col(e) =
        chain_[e].revolute ? Eigen::Vector3d(chain_[e].a.cross(p - chain_[e].o)) : chain_[e].a;
    if (chain_[e].revolute) sum += xd[chain_[e].index] * chain_[e].a;
    omega.col(e) = sum;
  }
  sum.setZero();
  for (int e = n - 1; e >= 0; --e) {
    outer.col(e) = sum;
    sum += xd[chain_[e].index] * columns_.col(e);
  }
  for (int f = 0; f < n; ++f) {
    if (!chain_[f].revolute) continue;
    const Eigen::Vector3d& af = chain_[f].a;
    for (int g = f; g < n; ++g) {
      const Eigen::Vector3d Jg = columns_.col(g);
      // Σ_e ẋ_e ∂³p/∂θ_e∂θ_f∂θ_g over e ≤ f, f < e ≤ g and e > g.
      Eigen::Vector3d t =
          omega.col(f).cross(af.cross(Jg)) + af.cross((omega.col(g) - omega.col(f)).cross(Jg));
      if (chain_[g].revolute) t += af.cross(chain_[g].a.cross(outer.col(g)));
      const double value = w.dot(t);
      Vxx(chain_[f].index, chain_[g].index) += value;
      if (g != f) Vxx(chain_[g].index, chain_[f].index) += value;
    }
  }
}

void PlanKinematics::directionCurvature(int body, const Eigen::Vector3d& d_body,
                                        const Eigen::Vector3d& w, Eigen::Ref<Eigen::MatrixXd> Dxx) {
  chain(body);
  const Eigen::Vector3d d = data_->R_world[body] * d_body;
  const int n = static_cast<int>(chain_.size());
  for (int j = 0; j < n; ++j) {
    if (!chain_[j].revolute) continue;
    const Eigen::Vector3d ad = chain_[j].a.cross(d);
    for (int i = 0; i <= j; ++i) {
      if (!chain_[i].revolute) continue;
      const double value = w.dot(chain_[i].a.cross(ad));
      Dxx(chain_[i].index, chain_[j].index) += value;
      if (i != j) Dxx(chain_[j].index, chain_[i].index) += value;
    }
  }
}

void PlanKinematics::centerOfMass(Eigen::Vector3d& c, Eigen::Ref<Eigen::Matrix3Xd> J) {
  // Each joint moves its subtree: with the subtree's mass m_b and first moment s_b = Σ m p (in I),
  // the CoM's column is a_b × (s_b − m_b o_b) / M (revolute) or a_b m_b / M (prismatic). Bodies
  // come after their parents, so one pass from the leaves sums the subtrees.
  const std::vector<model::Body>& bodies = model_.bodies();
  const int nb = static_cast<int>(bodies.size());
  subtree_mass_.resize(nb);
  subtree_moment_.resize(3, nb);
  for (int b = 0; b < nb; ++b) {
    subtree_mass_[b] = bodies[b].mass;
    subtree_moment_.col(b) =
        bodies[b].mass * (data_->p_world[b] + data_->R_world[b] * bodies[b].com);
  }
  for (int b = nb - 1; b > 0; --b) {
    subtree_mass_[bodies[b].parent] += subtree_mass_[b];
    subtree_moment_.col(bodies[b].parent) += subtree_moment_.col(b);
  }
  const double mass = subtree_mass_[0];
  c = subtree_moment_.col(0) / mass;
  J.setZero();
  chain(0);  // the base's six elements
  for (const Element& e : chain_)
    J.col(e.index) += e.revolute ? Eigen::Vector3d(e.a.cross(c - e.o)) : e.a;
  for (int b = 1; b < nb; ++b) {
    const model::Body& body = bodies[b];
    if (subtree_mass_[b] <= 0.0) continue;
    const Eigen::Vector3d a = data_->R_world[b] * body.axis * body.scale;
    if (body.joint_type == model::JointType::kRevolute) {
      J.col(body.u_index) +=
          a.cross(subtree_moment_.col(b) - subtree_mass_[b] * data_->p_world[b]) / mass;
    } else {
      J.col(body.u_index) += a * (subtree_mass_[b] / mass);
    }
  }
}

}  // namespace walkex::plan
