// The residuals of the two-state information filter (Bloesch et al., "Two-State Implicit
// Filter", 2017), each with its Jacobians with respect to the error states of the previous and
// the current state. Error state (20): δr (3, in I), δφ (3, right perturbation R ⊞ δφ = R Exp(δφ)),
// δv (3, in I), δb_g (3), δb_a (3) of the chassis IMU, δb_c (3) of the cabin IMU's gyro, δs (2, in
// I's x-y) of the ground slip: how fast the stance wheels' contact points slide sideways together
// (a machine sliding down a slope in clay), a slow error of their rolling constraint.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace walkex::control::estimation {

constexpr int kErrorDim = 20;
using ErrorJacobian = Eigen::Matrix<double, Eigen::Dynamic, kErrorDim>;

struct BaseState {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();      ///< base position in I
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< base orientation in I
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      ///< base velocity in I
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();     ///< chassis gyro bias
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();     ///< chassis accelerometer bias
  Eigen::Vector3d bc = Eigen::Vector3d::Zero();     ///< cabin gyro bias
  Eigen::Vector2d slip = Eigen::Vector2d::Zero();   ///< ground slip velocity, in I's x-y
};

/// x ⊞ δ: r + δr, R Exp(δφ), v + δv, biases + δb, slip + δs.
BaseState boxPlus(const BaseState& x, const Eigen::Matrix<double, kErrorDim, 1>& delta);

/// IMU propagation between x0 (at t) and x1 (at t + dt) with the chassis IMU's gyro ω and specific
/// force f (both in B) over the step (20 rows):
///   e_r = r1 − r0 − v0 dt − ½ (R0 (f − b_a0) + g) dt²
///   e_φ = Log(R0ᵀ R1) − (ω − b_g0) dt
///   e_v = v1 − v0 − (R0 (f − b_a0) + g) dt
///   e_bg = b_g1 − b_g0,  e_ba = b_a1 − b_a0,  e_bc = b_c1 − b_c0 (the biases' random walks)
///   e_s = s1 − a s0 (the slip's Gauss–Markov process, a = exp(−dt/τ): it fades on firm ground)
///
/// With the cabin gyro (`cabin`), the rate in e_φ is the mean of the two gyros, each corrected by
/// its own bias: ω̄ = ½ (ω − b_g0 + R_BC (ω_C − b_c0) − θ̇ a_B). Its noise is then independent of
/// the two gyros' difference (CabinGyro), so the two residuals do not count a sample twice.
struct ImuPropagation {
  Eigen::Vector3d gyro, specific_force, gravity{0.0, 0.0, -9.81};
  double dt = 0.01;
  double slip_decay = 1.0;  ///< a = exp(−dt/τ) of the slip; TwoStateFilter sets it from its noise
  struct Cabin {
    Eigen::Matrix3d R_BC = Eigen::Matrix3d::Identity();  ///< the cabin frame in B
    Eigen::Vector3d gyro = Eigen::Vector3d::Zero();      ///< cabin gyro, in the cabin frame
    Eigen::Vector3d slew_B = Eigen::Vector3d::Zero();  ///< θ̇ a_B: TURN's rate about its axis, in B
  };
  bool with_cabin = false;
  Cabin cabin;
  /// The bias-corrected rate of the base (B) over the step at the biases of x0.
  Eigen::Vector3d rate(const BaseState& x0) const;
  using Residual = Eigen::Matrix<double, kErrorDim, 1>;
  using Jacobian = Eigen::Matrix<double, kErrorDim, kErrorDim>;
  void evaluate(const BaseState& x0, const BaseState& x1, Residual& e, Jacobian& J0,
                Jacobian& J1) const;
};

/// The cabin IMU's gyro, turned by TURN (R_BC, the cabin in the base frame, and the TURN axis
/// a_C and rate from the encoder) sees the chassis rate plus the slew:
///   ω_C = R_BCᵀ ω_B + θ̇ a_C + b_c,  with ω_B = ω_chassis − b_g,
/// so e = ω_C − b_c − R_BCᵀ (ω_chassis − b_g) − θ̇ a_C (3 rows, current state): the difference of
/// the two gyros, which ties their biases together; their mean drives ImuPropagation.
struct CabinGyro {
  Eigen::Matrix3d R_BC = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis_C = Eigen::Vector3d::UnitZ();
  double turn_rate = 0.0;
  Eigen::Vector3d chassis_gyro = Eigen::Vector3d::Zero(), cabin_gyro = Eigen::Vector3d::Zero();
  void evaluate(const BaseState& x, Eigen::Vector3d& e,
                Eigen::Matrix<double, 3, kErrorDim>& J) const;
};

/// An RTK-GNSS antenna at `lever_B` in the base frame (the cabin lever arm through TURN, from the
/// model's kinematics): e = r + R lever_B − z (3 rows, current state only).
struct GnssPosition {
  Eigen::Vector3d lever_B = Eigen::Vector3d::Zero(), measured = Eigen::Vector3d::Zero();
  void evaluate(const BaseState& x, Eigen::Vector3d& e,
                Eigen::Matrix<double, 3, kErrorDim>& J) const;
};

/// A stance wheel's contact point slides sideways only with the ground slip s and does not sink:
/// its velocity
///   v_c = v + R (ω_B × p_B + v_rel_B)
/// (p_B the point in the base frame, v_rel_B its velocity relative to the base from the joint
/// encoders, ω_B the bias-corrected gyro) has no component along the terrain normal, and along
/// the wheel's lateral axis only the slip's: e = [e_yᵀ (v_c − [s; 0]); nᵀ v_c] (2 rows, current
/// state; e_y, n in I). Sliding along the ground, the slip is not into it: the normal row has none.
/// `with_slip` false: the ground's own slip of 0 instead of the state's (TwoStateFilter holds the
/// slip in a GNSS outage), and no Jacobian on it.
struct WheelKinematics {
  Eigen::Vector3d point_B = Eigen::Vector3d::Zero(), velocity_rel_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d lateral_I = Eigen::Vector3d::UnitY(), normal_I = Eigen::Vector3d::UnitZ();
  void evaluate(const BaseState& x, Eigen::Vector2d& e, Eigen::Matrix<double, 2, kErrorDim>& J,
                bool with_slip = true) const;
};

}  // namespace walkex::control::estimation
