#include "walkex/plan/constraints/body_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "walkex/plan/plan_kinematics.hpp"

namespace walkex::plan {

BodyClearance::BodyClearance(const Grid& grid, PlanKinematics& kin, const terrain::HeightField& map,
                             std::vector<BodyPoint> points, double min_clearance, double softness)
    : SampleConstraint("body_clearance", grid, kin),
      map_(map),
      points_(std::move(points)),
      min_clearance_(min_clearance),
      k_(1.0 / softness),
      p_(points_.size()),
      J_(points_.size(), Eigen::Matrix3Xd(3, kin.nx())),
      d_(points_.size()),
      w_(points_.size()),
      on_map_(points_.size()) {}

void BodyClearance::rowBounds(const Sample&, Eigen::Ref<Eigen::VectorXd> lo,
                              Eigen::Ref<Eigen::VectorXd> hi) const {
  lo.setConstant(min_clearance_);
  hi.setConstant(nlp::kInfinity);
}

double BodyClearance::smoothClearance(Eigen::RowVectorXd* gradient) const {
  double m = std::numeric_limits<double>::infinity();
  const model::Data& data = kin_.data();
  for (size_t i = 0; i < points_.size(); ++i) {
    // The Jacobians only for the gradient: a value alone (Ipopt's line search) needs none.
    if (gradient)
      kin_.point(points_[i].body, points_[i].local, p_[i], J_[i]);
    else
      p_[i] = data.p_world[points_[i].body] + data.R_world[points_[i].body] * points_[i].local;
    const std::optional<double> h = map_.tryHeight(p_[i].x(), p_[i].y());
    on_map_[i] = h.has_value();
    if (!on_map_[i]) continue;
    d_[i] = p_[i].z() - *h;
    m = std::min(m, d_[i]);
  }
  if (!std::isfinite(m))
    throw std::out_of_range("body_clearance: no corner of the body, cabin or arm is over the map");
  double sum = 0.0;
  for (size_t i = 0; i < points_.size(); ++i)
    sum += w_[i] = on_map_[i] ? std::exp(-k_ * (d_[i] - m)) : 0.0;
  for (double& w : w_) w /= sum;
  if (gradient) {
    // ∂d_i/∂x = (−∂h/∂x, −∂h/∂y, 1) ∂p/∂x, and −∇h = (n_x, n_y)/n_z.
    gradient->setZero();
    for (size_t i = 0; i < points_.size(); ++i) {
      if (w_[i] == 0.0) continue;
      const Eigen::Vector3d n = map_.normal(p_[i].x(), p_[i].y());
      gradient->noalias() +=
          w_[i] * Eigen::Vector3d(n.x() / n.z(), n.y() / n.z(), 1.0).transpose() * J_[i];
    }
  }
  return m - std::log(sum) / k_;
}

void BodyClearance::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                   const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                   Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  kin_.setState(x);
  if (!Gx) {
    g[0] = smoothClearance(nullptr);
    return;
  }
  Eigen::RowVectorXd grad(kin_.nx());
  g[0] = smoothClearance(&grad);
  Gx->row(0) = grad;
}

bool BodyClearance::sampleHessian(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd&,
                                  const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                  Eigen::MatrixXd& Hxx, Eigen::MatrixXd&, Eigen::MatrixXd&) const {
  if (lambda[0] == 0.0) return true;
  kin_.setState(x);
  Eigen::RowVectorXd grad(kin_.nx());
  smoothClearance(&grad);
  Eigen::MatrixXd S = -grad.transpose() * grad;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (w_[i] == 0.0) continue;
    const Eigen::Vector3d n = map_.normal(p_[i].x(), p_[i].y());
    const Eigen::Vector3d gp(n.x() / n.z(), n.y() / n.z(), 1.0);
    const Eigen::RowVectorXd di = gp.transpose() * J_[i];
    S.noalias() += w_[i] * di.transpose() * di;
    kin_.pointCurvature(points_[i].body, points_[i].local, lambda[0] * w_[i] * gp, Hxx);
    const double twist = lambda[0] * w_[i] * map_.twist(p_[i].x(), p_[i].y());
    if (twist != 0.0)
      Hxx -= twist *
             (J_[i].row(0).transpose() * J_[i].row(1) + J_[i].row(1).transpose() * J_[i].row(0));
  }
  Hxx -= lambda[0] * k_ * S;
  return true;
}

}  // namespace walkex::plan
