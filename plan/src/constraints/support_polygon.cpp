#include "walkex/plan/constraints/support_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "walkex/interface/reference.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::plan {

SupportPolygon::SupportPolygon(const Grid& grid, PlanKinematics& kin, const LegFrames& legs,
                               double margin, const Gait& gait, double guard)
    : SampleConstraint("support_polygon", grid, kin),
      legs_(legs),
      margin_(margin),
      gait_(gait),
      guard_(guard) {}

int SupportPolygon::edges(double t, int* order) const {
  static constexpr int kCyclic[4] = {0, 2, 3, 1};  // LF → LH → RH → RF (legs are LF, RF, LH, RH)
  int n = 0;
  for (int leg : kCyclic)
    if (!gait_.inSwing(leg, t, -guard_)) order[n++] = leg;
  return n >= 3 ? n : 0;
}

void SupportPolygon::rowBounds(const Sample& s, Eigen::Ref<Eigen::VectorXd> lo,
                               Eigen::Ref<Eigen::VectorXd> hi) const {
  int order[4];
  const int n = edges(s.t, order);
  for (int k = 0; k < 4; ++k) {
    lo[k] =
        k < n ? margin_ : -nlp::kInfinity;  // a triangle has three edges: the fourth row is free
    hi[k] = nlp::kInfinity;
  }
}

void SupportPolygon::evaluateSample(const Sample& sample, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                    Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  kin_.setState(x);
  const int nx = kin_.nx();
  std::array<Eigen::Vector3d, 4> p;
  std::array<Eigen::Matrix3Xd, 4> J;
  for (int l = 0; l < 4; ++l) {
    J[l].resize(3, nx);
    kin_.point(legs_.hub_body[l], legs_.hub_offset[l], p[l], J[l]);
  }
  Eigen::Vector3d c;
  Eigen::Matrix3Xd Jc(3, nx);
  kin_.centerOfMass(c, Jc);
  int order[4];
  const int n = edges(sample.t, order);
  for (int k = 0; k < 4; ++k) {
    if (k >= n) {
      g[k] = 0.0;  // unused row (free)
      continue;
    }
    const int ia = order[k], ib = order[(k + 1) % n];
    const Eigen::Vector2d A = p[ia].head<2>(), B = p[ib].head<2>(), C = c.head<2>(), D = B - A;
    const double cross = D.x() * (C.y() - A.y()) - D.y() * (C.x() - A.x()), L = D.norm();
    g[k] = cross / L;
    if (!Gx) continue;
    const Eigen::RowVector2d dA(B.y() - C.y(), C.x() - B.x()), dB(C.y() - A.y(), -(C.x() - A.x())),
        dC(-D.y(), D.x());
    const Eigen::RowVector2d dLdB = D.transpose() / L;
    const Eigen::RowVector2d gA = dA / L + cross / (L * L) * dLdB,
                             gB = dB / L - cross / (L * L) * dLdB, gC = dC / L;
    Gx->row(k) = gA * J[ia].topRows<2>() + gB * J[ib].topRows<2>() + gC * Jc.topRows<2>();
  }
}

}  // namespace walkex::plan
