// The planner's kinematics in its own coordinates x = [r_IB (3); roll, pitch, yaw (3); q_j] (the
// joints at their u index, n_x = n_u): positions, Jacobians and — for the rolling constraint —
// the configuration derivative of a point's velocity ∂(J(x) ẋ)/∂x, all in closed form.
//
// The base is the serial chain x, y, z (prismatic), yaw, pitch, roll (revolute, R = Rz Ry Rx),
// then each body's support. For chain elements e, f with world axes a and origins o, a point p's
// column is J_e = a_e × (p − o_e) (revolute) or a_e (prismatic), and rotating joint f moves it by
//   ∂J_e/∂θ_f = a_f × J_e  (f revolute, at or before e)     a_e × J_f  (f after e)
// and 0 where f is a translation before e. A mimic body is one more element on its master's
// coordinate (its axis carries the mimic factor), so the sums run over elements, not coordinates.
//
// Second derivatives follow the same rule once more. With elements sorted i ≤ j ≤ k,
//   ∂²p/∂θ_i∂θ_j = a_i × J_j,   ∂³p/∂θ_i∂θ_j∂θ_k = a_i × (a_j × J_k),   ∂²d/∂θ_i∂θ_j = a_i × (a_j ×
//   d)
// for a point p and a direction d (zero unless the elements before the last are revolute), so a
// point velocity's ∂(J ẋ)/∂ẋ∂x is its position's ∂²p/∂x², and its ∂²(J ẋ)/∂x² sums the third
// derivatives over ẋ: with the partial angular velocities Ω_i = Σ_{e≤i} ẋ_e a_e and the outer
// velocities U_j = Σ_{e>j} ẋ_e J_e that is O(n²) per point, not O(n³).
#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"

namespace walkex::plan {

class PlanKinematics {
 public:
  explicit PlanKinematics(const model::Model& model);
  int nx() const { return nx_; }
  const model::Model& model() const { return model_; }

  /// Model configuration (quaternion) from planner coordinates, and back.
  Eigen::VectorXd modelConfiguration(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::VectorXd planCoordinates(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// The model's u = [v (I); ω (B); q̇_j] from x and ẋ (rpy rates to the body rate).
  Eigen::VectorXd modelVelocity(const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& xd) const;

  /// Forward kinematics at x; the queries below use it. Every constraint set visits the same
  /// samples, so the kinematics of the last `kCachedStates` states are kept and a state seen
  /// before (bit for bit) is not computed again: the same numbers, once per sample.
  void setState(const Eigen::Ref<const Eigen::VectorXd>& x);
  const model::Data& data() const { return *data_; }
  /// The state set last, and a hash of its bits: a key for results computed at it.
  const Eigen::VectorXd& state() const { return x_; }
  std::uint64_t stateHash() const { return hash_; }
  /// Forward kinematics computed / states served from the cache since construction.
  std::int64_t kinematicsComputed() const { return computed_; }
  std::int64_t kinematicsReused() const { return reused_; }
  static constexpr int kCachedStates = 256;

  /// A point fixed on `body` (p_body in its frame): where it is and ∂p/∂x (3 × n_x).
  void point(int body, const Eigen::Vector3d& p_body, Eigen::Vector3d& p,
             Eigen::Ref<Eigen::Matrix3Xd> J);
  /// That point's velocity J ẋ and ∂(J ẋ)/∂x at fixed ẋ (3 × n_x).
  void pointVelocity(int body, const Eigen::Vector3d& p_body,
                     const Eigen::Ref<const Eigen::VectorXd>& xd, Eigen::Vector3d& v,
                     Eigen::Ref<Eigen::Matrix3Xd> dv_dx);
  /// A direction fixed on `body` (d_body in its frame): in I, and ∂d/∂x (3 × n_x).
  void direction(int body, const Eigen::Vector3d& d_body, Eigen::Vector3d& d,
                 Eigen::Ref<Eigen::Matrix3Xd> dd_dx);
  /// The body's origin velocity and angular velocity per unit ẋ: v = Jv ẋ, ω = Jw ẋ (3 × n_x each).
  void bodyJacobian(int body, Eigen::Ref<Eigen::Matrix3Xd> Jv, Eigen::Ref<Eigen::Matrix3Xd> Jw);
  /// Second derivatives contracted with a vector w, added into n_x × n_x matrices:
  /// Pxx += ∂²(wᵀp)/∂x² for a point fixed on `body` (which is also ∂²(wᵀ J ẋ)/∂x∂ẋ) …
  void pointCurvature(int body, const Eigen::Vector3d& p_body, const Eigen::Vector3d& w,
                      Eigen::Ref<Eigen::MatrixXd> Pxx);
  /// … Vxx += ∂²(wᵀ J(x) ẋ)/∂x² of its velocity at fixed ẋ …
  void pointVelocityCurvature(int body, const Eigen::Vector3d& p_body,
                              const Eigen::Ref<const Eigen::VectorXd>& xd, const Eigen::Vector3d& w,
                              Eigen::Ref<Eigen::MatrixXd> Vxx);
  /// … and Dxx += ∂²(wᵀd)/∂x² for a direction fixed on `body`.
  void directionCurvature(int body, const Eigen::Vector3d& d_body, const Eigen::Vector3d& w,
                          Eigen::Ref<Eigen::MatrixXd> Dxx);
  /// The centre of mass and its Jacobian ∂c/∂x (3 × n_x).
  void centerOfMass(Eigen::Vector3d& c, Eigen::Ref<Eigen::Matrix3Xd> J);

 private:
  struct Element {
    int index;  ///< into x
    bool revolute;
    Eigen::Vector3d a, o;  ///< world axis (mimic factor in it), origin
  };
  void chain(int body);  // fills chain_ for body
  // A state's kinematics: the model's, and the base's yaw, pitch and roll axes.
  struct State {
    explicit State(const model::Model& model) : data(model) {}
    Eigen::VectorXd x;
    model::Data data;
    Eigen::Vector3d yaw_axis, pitch_axis, roll_axis;
  };

  const model::Model& model_;
  int nx_;
  std::vector<std::unique_ptr<State>>
      states_;  // the first used_ hold states seen, the rest are spare
  int used_ = 0;
  std::unordered_multimap<std::uint64_t, int> by_hash_;  // a state's bits → its index in states_
  const State* state_ = nullptr;
  const model::Data* data_ = nullptr;
  std::int64_t computed_ = 0, reused_ = 0;
  Eigen::VectorXd x_;
  std::uint64_t hash_ = 0;
  std::vector<Element> chain_;
  static constexpr int kNoChain = -2;  // chain_ is no body's (a body index, or ≤ 0 for the base)
  int chain_body_ = kNoChain;
  Eigen::Matrix3Xd columns_;  // J_e per element
  Eigen::Matrix3Xd partial_omega_,
      outer_velocity_;               // pointVelocityCurvature's Ω_i and U_j per element
  Eigen::VectorXd subtree_mass_;     // centerOfMass's scratch: per body, its subtree's mass
  Eigen::Matrix3Xd subtree_moment_;  // … and Σ m p over it
};

}  // namespace walkex::plan
