#include "walkex/plan/constraints/wheel_contact.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "walkex/interface/reference.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::plan {

WheelContact::WheelContact(const Grid& grid, PlanKinematics& kin, const LegFrames& legs,
                           const terrain::HeightField& map, double radius,
                           std::array<double, 4> offset, const Gait& gait, double clearance,
                           double inset)
    : SampleConstraint("wheel_contact", grid, kin),
      legs_(legs),
      map_(map),
      radius_(radius),
      offset_(offset),
      gait_(gait),
      clearance_(clearance),
      inset_(inset) {}

void WheelContact::rowBounds(const Sample& s, Eigen::Ref<Eigen::VectorXd> lo,
                             Eigen::Ref<Eigen::VectorXd> hi) const {
  for (int l = 0; l < 4; ++l) {
    if (gait_.inSwing(l, s.t)) {
      lo[l] = offset_[l] + (gait_.inSwing(l, s.t, inset_) ? clearance_ : 0.0);
      hi[l] = nlp::kInfinity;
    } else {
      lo[l] = hi[l] = offset_[l];
    }
  }
}

void WheelContact::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                  Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  kin_.setState(x);
  Eigen::Matrix3Xd J(3, kin_.nx());
  Eigen::Vector3d p;
  for (int l = 0; l < 4; ++l) {
    kin_.point(legs_.hub_body[l], legs_.hub_offset[l], p, J);
    const Eigen::Vector3d n = map_.normal(p.x(), p.y());
    g[l] = p.z() - radius_ - map_.height(p.x(), p.y());
    if (Gx)
      Gx->row(l) =
          J.row(2) + (n.x() / n.z()) * J.row(0) + (n.y() / n.z()) * J.row(1);  // ∇h = −n_xy / n_z
  }
}

bool WheelContact::sampleHessian(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd&,
                                 const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                 Eigen::MatrixXd& Hxx, Eigen::MatrixXd&, Eigen::MatrixXd&) const {
  kin_.setState(x);
  Eigen::Matrix3Xd J(3, kin_.nx());
  Eigen::Vector3d p;
  for (int l = 0; l < 4; ++l) {
    if (lambda[l] == 0.0) continue;
    kin_.point(legs_.hub_body[l], legs_.hub_offset[l], p, J);
    const Eigen::Vector3d n = map_.normal(p.x(), p.y());
    // g = p_z − h(p_x, p_y): the point's curvature along (−∇h, 1), and the map's own, h_xy.
    kin_.pointCurvature(legs_.hub_body[l], legs_.hub_offset[l],
                        lambda[l] * Eigen::Vector3d(n.x() / n.z(), n.y() / n.z(), 1.0), Hxx);
    const double twist = lambda[l] * map_.twist(p.x(), p.y());
    if (twist != 0.0)
      Hxx -= twist * (J.row(0).transpose() * J.row(1) + J.row(1).transpose() * J.row(0));
  }
  return true;
}

}  // namespace walkex::plan
