#include "walkex/control/estimation/residuals.hpp"

#include "walkex/model/so3.hpp"

namespace walkex::control::estimation {
namespace {

/// Right Jacobian inverse of SO(3): d Log(R Exp(δ)) = J_r⁻¹(Log R) δ.
Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  const Eigen::Matrix3d W = model::skew(phi);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 12.0;
  return Eigen::Matrix3d::Identity() + 0.5 * W +
         (1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a))) * W * W;
}

}  // namespace

BaseState boxPlus(const BaseState& x, const Eigen::Matrix<double, kErrorDim, 1>& d) {
  BaseState y = x;
  y.r += d.segment<3>(0);
  y.R = x.R * model::quatExp(d.segment<3>(3)).toRotationMatrix();
  y.v += d.segment<3>(6);
  y.bg += d.segment<3>(9);
  y.ba += d.segment<3>(12);
  y.bc += d.segment<3>(15);
  y.slip += d.segment<2>(18);
  return y;
}

Eigen::Vector3d ImuPropagation::rate(const BaseState& x0) const {
  if (!with_cabin) return gyro - x0.bg;
  return 0.5 * (gyro - x0.bg + cabin.R_BC * (cabin.gyro - x0.bc) - cabin.slew_B);
}

void ImuPropagation::evaluate(const BaseState& x0, const BaseState& x1, Residual& e, Jacobian& J0,
                              Jacobian& J1) const {
  const Eigen::Vector3d f = specific_force - x0.ba;
  const Eigen::Vector3d a = x0.R * f + gravity;
  const Eigen::Vector3d phi = model::rotationLog(x0.R.transpose() * x1.R);
  e.segment<3>(0) = x1.r - x0.r - x0.v * dt - 0.5 * a * dt * dt;
  e.segment<3>(3) = phi - rate(x0) * dt;
  e.segment<3>(6) = x1.v - x0.v - a * dt;
  e.segment<3>(9) = x1.bg - x0.bg;
  e.segment<3>(12) = x1.ba - x0.ba;
  e.segment<3>(15) = x1.bc - x0.bc;
  e.segment<2>(18) = x1.slip - slip_decay * x0.slip;
  J0.setZero();
  J1.setZero();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Jr_inv = rightJacobianInverse(phi);
  // d(R0 f)/dδφ0 = −R0 [f]×; d(R0 f)/dδb_a = −R0.
  const Eigen::Matrix3d dA_dphi = -x0.R * model::skew(f), dA_dba = -x0.R;
  J0.block<3, 3>(0, 0) = -I;
  J0.block<3, 3>(0, 3) = -0.5 * dt * dt * dA_dphi;
  J0.block<3, 3>(0, 6) = -dt * I;
  J0.block<3, 3>(0, 12) = -0.5 * dt * dt * dA_dba;
  // Log(Exp(−δ) R0ᵀR1): −J_r⁻¹(φ) Ad(R1ᵀR0) δ = −J_l⁻¹(φ) δ, J_l⁻¹(φ) = J_r⁻¹(−φ).
  J0.block<3, 3>(3, 3) = -rightJacobianInverse(-phi);
  J0.block<3, 3>(3, 9) = (with_cabin ? 0.5 : 1.0) * dt * I;
  if (with_cabin) J0.block<3, 3>(3, 15) = 0.5 * dt * cabin.R_BC;
  J0.block<3, 3>(6, 3) = -dt * dA_dphi;
  J0.block<3, 3>(6, 6) = -I;
  J0.block<3, 3>(6, 12) = -dt * dA_dba;
  J0.block<3, 3>(9, 9) = -I;
  J0.block<3, 3>(12, 12) = -I;
  J0.block<3, 3>(15, 15) = -I;
  J0.block<2, 2>(18, 18) = -slip_decay * Eigen::Matrix2d::Identity();
  J1.block<3, 3>(0, 0) = I;
  J1.block<3, 3>(3, 3) = Jr_inv;
  J1.block<3, 3>(6, 6) = I;
  J1.block<3, 3>(9, 9) = I;
  J1.block<3, 3>(12, 12) = I;
  J1.block<3, 3>(15, 15) = I;
  J1.block<2, 2>(18, 18).setIdentity();
}

void CabinGyro::evaluate(const BaseState& x, Eigen::Vector3d& e,
                         Eigen::Matrix<double, 3, kErrorDim>& J) const {
  e = cabin_gyro - x.bc - R_BC.transpose() * (chassis_gyro - x.bg) - turn_rate * axis_C;
  J.setZero();
  J.block<3, 3>(0, 9) = R_BC.transpose();
  J.block<3, 3>(0, 15) = -Eigen::Matrix3d::Identity();
}

void GnssPosition::evaluate(const BaseState& x, Eigen::Vector3d& e,
                            Eigen::Matrix<double, 3, kErrorDim>& J) const {
  e = x.r + x.R * lever_B - measured;
  J.setZero();
  J.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity();
  J.block<3, 3>(0, 3) = -x.R * model::skew(lever_B);
}

void WheelKinematics::evaluate(const BaseState& x, Eigen::Vector2d& e,
                               Eigen::Matrix<double, 2, kErrorDim>& J, bool with_slip) const {
  const Eigen::Vector3d w = gyro - x.bg;
  const Eigen::Vector3d u_B = w.cross(point_B) + velocity_rel_B;
  const Eigen::Vector3d vc = x.v + x.R * u_B;
  const double slip = with_slip ? lateral_I.head<2>().dot(x.slip) : 0.0;
  e << lateral_I.dot(vc) - slip, normal_I.dot(vc);
  Eigen::Matrix<double, 3, kErrorDim> dv = Eigen::Matrix<double, 3, kErrorDim>::Zero();
  dv.block<3, 3>(0, 3) = -x.R * model::skew(u_B);  // R Exp(δφ) u ≈ R u + R (δφ × u)
  dv.block<3, 3>(0, 6) = Eigen::Matrix3d::Identity();
  dv.block<3, 3>(0, 9) = x.R * model::skew(point_B);  // d(−δb × p) = p × δb = [p]× δb
  J.row(0) = lateral_I.transpose() * dv;
  if (with_slip) J.block<1, 2>(0, 18) = -lateral_I.head<2>().transpose();
  J.row(1) = normal_I.transpose() * dv;
}

}  // namespace walkex::control::estimation
