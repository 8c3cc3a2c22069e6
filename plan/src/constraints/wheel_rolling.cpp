#include "walkex/plan/constraints/wheel_rolling.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "walkex/interface/reference.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::plan {

WheelRolling::WheelRolling(const Grid& grid, PlanKinematics& kin, const LegFrames& legs,
                           double radius, const Gait& gait, bool side_slip)
    : SampleConstraint("wheel_rolling", grid, kin),
      legs_(legs),
      radius_(radius),
      gait_(gait),
      side_slip_(side_slip) {}

void WheelRolling::rowBounds(const Sample& s, Eigen::Ref<Eigen::VectorXd> lo,
                             Eigen::Ref<Eigen::VectorXd> hi) const {
  for (int l = 0; l < 4; ++l) {
    const double b = gait_.inSwing(l, s.t) ? nlp::kInfinity : 0.0;  // a lifted wheel need not roll
    lo.segment<2>(2 * l).setConstant(-b);
    hi.segment<2>(2 * l).setConstant(b);
    if (!side_slip_) {
      lo[2 * l] = -nlp::kInfinity;
      hi[2 * l] = nlp::kInfinity;
    }
  }
}

void WheelRolling::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& xd, Eigen::Ref<Eigen::VectorXd> g,
                                  Eigen::MatrixXd* Gx, Eigen::MatrixXd* Gxd) const {
  kin_.setState(x);
  const int nx = kin_.nx();
  Eigen::Matrix3Xd J(3, nx), dv(3, nx), da(3, nx);
  Eigen::Vector3d p, v, a;
  const Eigen::Matrix3d Ph = Eigen::Vector3d(1, 1, 0).asDiagonal();
  for (int l = 0; l < 4; ++l) {
    kin_.point(legs_.hub_body[l], legs_.hub_offset[l], p, J);
    kin_.pointVelocity(legs_.hub_body[l], legs_.hub_offset[l], xd, v, dv);
    kin_.direction(legs_.wheel_body[l], legs_.wheel_axis[l], a, da);
    const Eigen::Vector3d ah = Ph * a;
    const double len = ah.norm();
    const Eigen::Vector3d e = ah / len;  // the axle, horizontal
    const Eigen::Vector3d f =
        e.cross(Eigen::Vector3d::UnitZ());  // rolling direction for a positive spin
    const double w = xd[legs_.wheel_index[l]];
    g[2 * l] = e.dot(v);
    g[2 * l + 1] = f.dot(v) - radius_ * w;
    if (!Gx) continue;
    const Eigen::Matrix3Xd de = (Eigen::Matrix3d::Identity() - e * e.transpose()) * Ph * da / len;
    const Eigen::Matrix3Xd df = -model::skew(Eigen::Vector3d::UnitZ()) * de;
    Gx->row(2 * l) = v.transpose() * de + e.transpose() * dv;
    Gx->row(2 * l + 1) = v.transpose() * df + f.transpose() * dv;
    Gxd->row(2 * l) = e.transpose() * J;
    Gxd->row(2 * l + 1) = f.transpose() * J;
    (*Gxd)(2 * l + 1, legs_.wheel_index[l]) -= radius_;
  }
}

bool WheelRolling::sampleHessian(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& xd,
                                 const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                 Eigen::MatrixXd& Hxx, Eigen::MatrixXd& Hxv,
                                 Eigen::MatrixXd&) const {
  // The two rows' weighted sum is (K e)ᵀ v with K = λ₀ I + λ₁ M and f = M e = e × z (the spin
  // term is linear): with e = N(u), u = P_h a, N(u) = u/|u|,
  //   ∂²/∂x² = Σ_c (Kᵀv)_c ∂²e_c + ∂eᵀ Kᵀ ∂v + ∂vᵀ K ∂e + Σ_c (K e)_c ∂²v_c,
  //   ∂²/∂x∂ẋ = ∂eᵀ Kᵀ J + ∂²((K e)ᵀ p)/∂x², and nothing in ẋ alone;
  // ∂²e is the normalisation's second derivative on ∂u = P_h ∂a plus ∂N on P_h ∂²a.
  kin_.setState(x);
  const int nx = kin_.nx();
  Eigen::Matrix3Xd J(3, nx), dv(3, nx), da(3, nx);
  Eigen::Vector3d p, v, a;
  const Eigen::Matrix3d Ph = Eigen::Vector3d(1, 1, 0).asDiagonal();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  for (int l = 0; l < 4; ++l) {
    const double l0 = lambda[2 * l], l1 = lambda[2 * l + 1];
    if (l0 == 0.0 && l1 == 0.0) continue;
    const int hub = legs_.hub_body[l];
    kin_.point(hub, legs_.hub_offset[l], p, J);
    kin_.pointVelocity(hub, legs_.hub_offset[l], xd, v, dv);
    kin_.direction(legs_.wheel_body[l], legs_.wheel_axis[l], a, da);
    const Eigen::Vector3d u = Ph * a;
    const double len = u.norm();
    const Eigen::Vector3d e = u / len, f = e.cross(z);
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - e * e.transpose();
    const Eigen::Vector3d ke = l0 * e + l1 * f;           // K e
    const Eigen::Vector3d kv = l0 * v + l1 * z.cross(v);  // Kᵀ v (Mᵀ = [z]×)
    // The products on the leg's own columns (base and leg): the others are zero.
    const std::vector<int>& cols = legs_.columns[l];
    const int nc = static_cast<int>(cols.size());
    Eigen::Matrix3Xd du(3, nc), dvc(3, nc), Jc(3, nc);
    for (int c = 0; c < nc; ++c) {
      du.col(c) = Ph * da.col(cols[c]);
      dvc.col(c) = dv.col(cols[c]);
      Jc.col(c) = J.col(cols[c]);
    }
    const Eigen::Matrix3Xd kde =
        (l0 * Eigen::Matrix3d::Identity() - l1 * model::skew(z)) * P * du / len;  // K ∂e
    const Eigen::RowVectorXd ue = e.transpose() * du, up = (P * kv).transpose() * du;
    const Eigen::MatrixXd xx =
        kde.transpose() * dvc + dvc.transpose() * kde -
        (ue.transpose() * up + up.transpose() * ue + kv.dot(e) * (du.transpose() * P * du)) /
            (len * len);
    const Eigen::MatrixXd xv = kde.transpose() * Jc;
    for (int cb = 0; cb < nc; ++cb)
      for (int ca = 0; ca < nc; ++ca) {
        Hxx(cols[ca], cols[cb]) += xx(ca, cb);
        Hxv(cols[ca], cols[cb]) += xv(ca, cb);
      }
    kin_.directionCurvature(legs_.wheel_body[l], legs_.wheel_axis[l], Ph * P * kv / len, Hxx);
    kin_.pointVelocityCurvature(hub, legs_.hub_offset[l], xd, ke, Hxx);
    kin_.pointCurvature(hub, legs_.hub_offset[l], ke, Hxv);
  }
  return true;
}

}  // namespace walkex::plan
