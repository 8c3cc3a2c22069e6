#include "walkex/plan/constraints/joint_limits_along.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "walkex/interface/reference.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::plan {

std::pair<double, double> plannedJointRange(const model::Joint& joint, double margin,
                                            double nominal) {
  return {std::min(joint.limits.lower + margin, nominal),
          std::max(joint.limits.upper - margin, nominal)};
}

JointLimitsAlong::JointLimitsAlong(const Grid& grid, PlanKinematics& kin, double margin,
                                   const Eigen::VectorXd& x_start, bool at_nodes)
    : SampleConstraint("joint_limits", grid, kin) {
  if (!at_nodes) interiorOnly();
  const Eigen::VectorXd& nominal = kin.model().nominalConfiguration();
  for (const model::Joint& j : kin.model().joints()) {
    if (j.continuous) continue;
    index_.push_back(j.u_index);
    const auto [lower, upper] = plannedJointRange(j, margin, nominal[j.q_index]);
    lower_.push_back(lower);
    upper_.push_back(upper);
    start_.push_back(x_start[j.u_index]);
  }
}

void JointLimitsAlong::rowBounds(const Sample& s, Eigen::Ref<Eigen::VectorXd> lo,
                                 Eigen::Ref<Eigen::VectorXd> hi) const {
  const bool start = s.node && s.k == 0 && s.t == 0.0;  // where the machine stands: as it stands
  for (size_t i = 0; i < index_.size(); ++i) {
    lo[i] = start ? std::min(lower_[i], start_[i]) : lower_[i];
    hi[i] = start ? std::max(upper_[i], start_[i]) : upper_[i];
  }
}

void JointLimitsAlong::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                      const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                      Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  for (size_t i = 0; i < index_.size(); ++i) {
    g[i] = x[index_[i]];
    if (Gx) (*Gx)(i, index_[i]) = 1.0;
  }
}

}  // namespace walkex::plan
