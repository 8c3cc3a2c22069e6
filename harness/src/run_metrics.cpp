#include "run_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "output.hpp"
#include "walkex/model/center_of_mass.hpp"
#include "walkex/model/kinematics.hpp"

namespace walkex::harness {
namespace {

constexpr double kDeg = 180.0 / M_PI;

/// Signed distance of point p inside the convex polygon (counter-clockwise after sorting);
/// negative outside.
double marginInside(const Eigen::Vector2d& p, std::vector<Eigen::Vector2d>& poly) {  // sorts poly
  if (poly.size() < 3) return -1.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& v : poly) c += v;
  c /= static_cast<double>(poly.size());
  std::sort(poly.begin(), poly.end(), [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::atan2(a.y() - c.y(), a.x() - c.x()) < std::atan2(b.y() - c.y(), b.x() - c.x());
  });
  double m = 1e9;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = (b - a).normalized();
    m = std::min(m, e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x()));  // left of the edge: inside
  }
  return m;
}

}  // namespace

const std::vector<std::string>& RunMetrics::names() {
  static const std::vector<std::string> n = {"base_roll_max_deg",
                                             "base_pitch_max_deg",
                                             "base_roll_rms_deg",
                                             "base_pitch_rms_deg",
                                             "base_roll_err_rms_deg",
                                             "base_pitch_err_rms_deg",
                                             "base_attitude_err_max_deg",
                                             "base_height_err_rms_m",
                                             "base_xy_err_rms_m",
                                             "base_xy_err_final_m",
                                             "base_yaw_err_rms_deg",
                                             "base_yaw_err_max_deg",
                                             "base_across_err_max_m",
                                             "base_drift_m",
                                             "wheel_xy_err_rms_m",
                                             "lateral_slip_ratio_max",
                                             "stability_margin_min_m",
                                             "lf_hfe_range_rad",
                                             "fell",
                                             "body_contact",
                                             "tipped",
                                             "body_clearance_min_m",
                                             "slide_m",
                                             "controller_tick_ms_median",
                                             "controller_tick_ms_p99",
                                             "controller_tick_ms_max",
                                             "realtime_factor"};
  return n;
}

RunMetrics::RunMetrics(const model::Model& model, const terrain::HeightField* truth)
    : model_(model),
      truth_(truth),
      radius_(model.wheelRadius()),
      data_(model),
      lf_hfe_(model.joint(model.jointId("LF_HFE")).q_index),
      lateral_(interface::kLegs, 0.0),
      longitudinal_(interface::kLegs, 0.0) {
  for (const char* l : interface::kLegNames)
    wheel_frames_.push_back(model.frameId(std::string(l) + "_WHEEL_CENTER"));
}

void RunMetrics::add(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                     const interface::ReferencePoint& ref, double dt, double tick_us,
                     bool tracking) {
  if (n_ == 0) start_xy_ = q.head<2>();
  ++n_;
  if (tracking) ++nt_;
  const Eigen::Vector3d rpy = baseRollPitchYaw(q), rpy_ref = baseRollPitchYaw(ref.q);
  roll_max_ = std::max(roll_max_, std::abs(rpy.x()) * kDeg);
  pitch_max_ = std::max(pitch_max_, std::abs(rpy.y()) * kDeg);
  roll_sq_ += std::pow(rpy.x() * kDeg, 2);
  pitch_sq_ += std::pow(rpy.y() * kDeg, 2);
  const double er = (rpy.x() - rpy_ref.x()) * kDeg, ep = (rpy.y() - rpy_ref.y()) * kDeg;
  const double exy = (q.head<2>() - ref.q.head<2>()).norm();
  xy_err_final_ = exy;
  if (tracking) {
    roll_err_sq_ += er * er;
    pitch_err_sq_ += ep * ep;
    attitude_err_max_ = std::max({attitude_err_max_, std::abs(er), std::abs(ep)});
    height_err_sq_ += std::pow(q[2] - ref.q[2], 2);
    xy_err_sq_ += exy * exy;
    const double yaw_err = std::remainder(rpy.z() - rpy_ref.z(), 2 * M_PI) * kDeg;
    yaw_err_sq_ += yaw_err * yaw_err;
    yaw_err_max_ = std::max(yaw_err_max_, std::abs(yaw_err));
  }
  // Off the planned track: across the plan's direction of motion while it moves (> 1 cm/s).
  const Eigen::Vector2d v_ref = ref.u.head<2>();
  if (v_ref.norm() > 0.01) {
    const Eigen::Vector2d e = q.head<2>() - ref.q.head<2>();
    across_max_ =
        std::max(across_max_, std::abs(e.x() * v_ref.y() - e.y() * v_ref.x()) / v_ref.norm());
  }
  drift_max_ = std::max(drift_max_, (q.head<2>() - start_xy_).norm());
  if (truth_ && truth_->contains(q[0], q[1])) {
    // What the reference did not command, along the ground's fall line (none on the level).
    const Eigen::Vector3d n = truth_->normal(q[0], q[1]);
    const Eigen::Vector2d downhill = n.head<2>();
    if (downhill.norm() > kLevel)
      slide_max_ = std::max(slide_max_, (q.head<2>() - ref.q.head<2>()).dot(downhill.normalized()));
  }
  lf_hfe_min_ = std::min(lf_hfe_min_, q[lf_hfe_]);
  lf_hfe_max_ = std::max(lf_hfe_max_, q[lf_hfe_]);

  model::forwardKinematics(model_, data_, q, u);
  model::centerOfMass(model_, data_);
  std::vector<Eigen::Vector2d>& support = support_;
  support.clear();
  double wheel_sq = 0.0;
  for (int l = 0; l < interface::kLegs; ++l) {
    const int f = wheel_frames_[l];
    const Eigen::Vector3d p = data_.p_frame[f] - Eigen::Vector3d(0, 0, radius_);
    if (ref.stance[l]) support.push_back(p.head<2>());
    wheel_sq += (p.head<2>() - ref.wheel_position[l].head<2>()).squaredNorm();
    // Slip of the wheel over the ground: the hub's velocity across vs. along its heading.
    const Eigen::Vector3d v =
        data_.V[model_.frame(f).body].head<3>() +
        data_.V[model_.frame(f).body].tail<3>().cross(data_.p_frame[f] - data_.p_world[0]);
    const Eigen::Vector3d ex = data_.R_frame[f].col(0);
    const Eigen::Vector3d ey = data_.R_frame[f].col(1);
    // Only while the wheel rolls (> 5 cm/s along e_x): steering in place scrubs the patch
    // sideways by design, and a ratio to no travel says nothing about rolling.
    if (std::abs(v.dot(ex)) > 0.05) {
      lateral_[l] += std::abs(v.dot(ey)) * dt;
      longitudinal_[l] += std::abs(v.dot(ex)) * dt;
    }
  }
  if (tracking) wheel_xy_sq_ += wheel_sq / interface::kLegs;
  margin_min_ = std::min(margin_min_, marginInside(data_.com.head<2>(), support));
  ticks_.add(tick_us);
}

nlohmann::json RunMetrics::finish(bool crashed, double simulated_s, double wall_s) const {
  const double n = std::max(1, n_), nt = std::max(1, nt_);
  nlohmann::json m;
  m["base_roll_max_deg"] = roll_max_;
  m["base_pitch_max_deg"] = pitch_max_;
  m["base_roll_rms_deg"] = std::sqrt(roll_sq_ / n);
  m["base_pitch_rms_deg"] = std::sqrt(pitch_sq_ / n);
  m["base_roll_err_rms_deg"] = std::sqrt(roll_err_sq_ / nt);
  m["base_pitch_err_rms_deg"] = std::sqrt(pitch_err_sq_ / nt);
  m["base_attitude_err_max_deg"] = attitude_err_max_;
  m["base_height_err_rms_m"] = std::sqrt(height_err_sq_ / nt);
  m["base_xy_err_rms_m"] = std::sqrt(xy_err_sq_ / nt);
  m["base_xy_err_final_m"] = xy_err_final_;
  m["base_yaw_err_rms_deg"] = std::sqrt(yaw_err_sq_ / nt);
  m["base_yaw_err_max_deg"] = yaw_err_max_;
  m["base_across_err_max_m"] = across_max_;
  m["base_drift_m"] = drift_max_;
  m["wheel_xy_err_rms_m"] = std::sqrt(wheel_xy_sq_ / nt);
  double slip = 0.0;
  for (int l = 0; l < interface::kLegs; ++l)
    if (longitudinal_[l] > 0.1)
      slip = std::max(slip, lateral_[l] / longitudinal_[l]);  // only once it drove
  m["lateral_slip_ratio_max"] = slip;
  m["stability_margin_min_m"] = margin_min_;
  m["lf_hfe_range_rad"] = lf_hfe_max_ - lf_hfe_min_;
  const bool tipped = roll_max_ > kTippedDeg || pitch_max_ > kTippedDeg;
  m["body_contact"] = crashed;
  m["tipped"] = tipped;
  m["fell"] = crashed || tipped;
  // Measured only where the run has them (a rehearsal's ECU log has no terrain).
  if (std::isfinite(clearance_min_)) m["body_clearance_min_m"] = clearance_min_;
  if (truth_) m["slide_m"] = slide_max_;
  m["controller_tick_ms_median"] = ticks_.percentile(0.5) * 1e-3;
  m["controller_tick_ms_p99"] = ticks_.percentile(0.99) * 1e-3;
  m["controller_tick_ms_max"] = ticks_.max() * 1e-3;
  m["realtime_factor"] = simulated_s / std::max(wall_s, 1e-9);
  return m;
}

}  // namespace walkex::harness
