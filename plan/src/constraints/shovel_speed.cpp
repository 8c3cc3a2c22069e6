#include "walkex/plan/constraints/shovel_speed.hpp"

#include "walkex/plan/constraints/leg_frames.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "walkex/interface/reference.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::plan {

ShovelSpeed::ShovelSpeed(const Grid& grid, PlanKinematics& kin, double v_max)
    : SampleConstraint("shovel_speed", grid, kin), v_max_(v_max) {
  const model::Frame& f = kin.model().frame(kin.model().frameId("SHOVEL"));
  body_ = f.body;
  offset_ = f.p_body_frame;
  columns_ = supportColumns(kin.model(), body_);
}

void ShovelSpeed::rowBounds(const Sample&, Eigen::Ref<Eigen::VectorXd> lo,
                            Eigen::Ref<Eigen::VectorXd> hi) const {
  lo.setConstant(-nlp::kInfinity);
  hi.setConstant(v_max_ * v_max_);
}

void ShovelSpeed::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& xd, Eigen::Ref<Eigen::VectorXd> g,
                                 Eigen::MatrixXd* Gx, Eigen::MatrixXd* Gxd) const {
  kin_.setState(x);
  Eigen::Matrix3Xd J(3, kin_.nx()), dv(3, kin_.nx());
  Eigen::Vector3d p, v;
  kin_.point(body_, offset_, p, J);
  kin_.pointVelocity(body_, offset_, xd, v, dv);
  g[0] = v.squaredNorm();
  if (!Gx) return;
  Gx->row(0) = 2.0 * v.transpose() * dv;
  Gxd->row(0) = 2.0 * v.transpose() * J;
}

bool ShovelSpeed::sampleHessian(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& xd,
                                const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                Eigen::MatrixXd& Hxx, Eigen::MatrixXd& Hxv,
                                Eigen::MatrixXd& Hvv) const {
  // g = vᵀv: 2λ (∂vᵀ∂v + Σ v_c ∂²v_c), 2λ (∂vᵀ J + ∂²(vᵀp)/∂x²) and 2λ JᵀJ.
  const double w = 2.0 * lambda[0];
  if (w == 0.0) return true;
  kin_.setState(x);
  Eigen::Matrix3Xd J(3, kin_.nx()), dv(3, kin_.nx());
  Eigen::Vector3d p, v;
  kin_.point(body_, offset_, p, J);
  kin_.pointVelocity(body_, offset_, xd, v, dv);
  // The products on the shovel's own columns (base and arm): the others are zero.
  const int nc = static_cast<int>(columns_.size());
  Eigen::Matrix3Xd dvc(3, nc), Jc(3, nc);
  for (int c = 0; c < nc; ++c) {
    dvc.col(c) = dv.col(columns_[c]);
    Jc.col(c) = J.col(columns_[c]);
  }
  const Eigen::MatrixXd xx = w * dvc.transpose() * dvc, xv = w * dvc.transpose() * Jc,
                        vv = w * Jc.transpose() * Jc;
  for (int b = 0; b < nc; ++b)
    for (int a = 0; a < nc; ++a) {
      Hxx(columns_[a], columns_[b]) += xx(a, b);
      Hxv(columns_[a], columns_[b]) += xv(a, b);
      Hvv(columns_[a], columns_[b]) += vv(a, b);
    }
  kin_.pointVelocityCurvature(body_, offset_, xd, w * v, Hxx);
  kin_.pointCurvature(body_, offset_, w * v, Hxv);
  return true;
}

}  // namespace walkex::plan
