#include "walkex/control/estimation/truth_estimator.hpp"

#include <stdexcept>

#include "walkex/model/so3.hpp"

namespace walkex::control {

TruthEstimator::TruthEstimator(TruthEstimatorOptions options)
    : o_(options),
      ring_(static_cast<size_t>(std::max(0, options.delay_ticks)) + 1),
      rng_(options.seed) {}

void TruthEstimator::reset() {
  head_ = filled_ = 0;
  rng_.seed(o_.seed);
}

const interface::EstimatedState& TruthEstimator::update(const interface::Measurement& m) {
  if (m.true_q.size() < 7 || m.true_u.size() < 6)
    throw std::runtime_error(
        "TruthEstimator: the measurement has no truth channel (only the twin has one)");
  const auto noise = [&](double sigma) {
    return Eigen::Vector3d(sigma * normal_(rng_), sigma * normal_(rng_), sigma * normal_(rng_));
  };
  interface::EstimatedState& s = ring_[head_];
  s.stamp = m.stamp;
  s.position = m.true_q.head<3>() + noise(o_.position_noise);
  const Eigen::Quaterniond q = model::baseQuaternion(m.true_q);
  s.orientation = model::boxPlus(q.normalized(), noise(o_.orientation_noise));
  s.linear_velocity = m.true_u.head<3>() + noise(o_.linear_velocity_noise);
  s.angular_velocity = m.true_u.segment<3>(3) + noise(o_.angular_velocity_noise);
  s.covariance.setZero();
  s.covariance.diagonal() << Eigen::Vector3d::Constant(o_.position_noise * o_.position_noise),
      Eigen::Vector3d::Constant(o_.orientation_noise * o_.orientation_noise),
      Eigen::Vector3d::Constant(o_.linear_velocity_noise * o_.linear_velocity_noise),
      Eigen::Vector3d::Constant(o_.angular_velocity_noise * o_.angular_velocity_noise);
  s.valid = true;
  const size_t n = ring_.size();
  filled_ = std::min(filled_ + 1, n);
  // The oldest entry (delay_ticks behind), or the first one while the ring fills.
  const size_t back = filled_ - 1;
  out_ = ring_[(head_ + n - back) % n];
  head_ = (head_ + 1) % n;
  return out_;
}

}  // namespace walkex::control
