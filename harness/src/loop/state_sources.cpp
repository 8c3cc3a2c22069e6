#include "walkex/harness/state_sources.hpp"

#include <chrono>
#include <cmath>

namespace walkex::harness {
namespace {

double microsecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

double positionSigma(const interface::EstimatedState& est) {
  return std::sqrt(est.covariance.block<3, 3>(0, 0).diagonal().maxCoeff());
}

const interface::EstimatedState& TwinStateSource::update(
    const interface::Measurement& m, const std::array<bool, interface::kLegs>& stance, double t) {
  const interface::EstimatedState& truth = truth_.update(m);
  filtered_ = false;
  if (!filter_) return truth;
  const auto t0 = std::chrono::steady_clock::now();
  const interface::EstimatedState& e = filter_->update(m, stance, t);
  us_ = microsecondsSince(t0);
  filtered_ = filter_->initialised();
  return filtered_ ? e : truth;
}

const interface::EstimatedState& FilterStateSource::update(
    const interface::Measurement& m, const std::array<bool, interface::kLegs>& stance, double t) {
  const auto t0 = std::chrono::steady_clock::now();
  const interface::EstimatedState& e = filter_.update(m, stance, t);
  us_ = microsecondsSince(t0);
  sigma_ = harness::positionSigma(e);
  usable_ = e.valid && e.position.allFinite() && e.linear_velocity.allFinite() &&
            std::isfinite(sigma_) && sigma_ <= max_sigma_;
  return e;
}

}  // namespace walkex::harness
