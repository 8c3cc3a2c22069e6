#include "walkex/plan/constraints/base_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "walkex/interface/reference.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::plan {

BaseClearance::BaseClearance(const Grid& grid, PlanKinematics& kin, const terrain::HeightField& map,
                             double min_height)
    : SampleConstraint("base_clearance", grid, kin), map_(map), min_height_(min_height) {}

void BaseClearance::rowBounds(const Sample&, Eigen::Ref<Eigen::VectorXd> lo,
                              Eigen::Ref<Eigen::VectorXd> hi) const {
  lo.setConstant(min_height_);
  hi.setConstant(nlp::kInfinity);
}

void BaseClearance::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                   const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                   Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  g[0] = x[2] - map_.height(x[0], x[1]);
  if (!Gx) return;
  const Eigen::Vector3d n = map_.normal(x[0], x[1]);  // ∇h = −n_xy / n_z
  (*Gx)(0, 0) = n.x() / n.z();
  (*Gx)(0, 1) = n.y() / n.z();
  (*Gx)(0, 2) = 1.0;
}

}  // namespace walkex::plan
