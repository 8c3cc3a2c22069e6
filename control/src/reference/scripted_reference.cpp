#include "walkex/control/reference/scripted_reference.hpp"

#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "walkex/model/configuration.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/jacobians.hpp"
#include "walkex/model/kinematics.hpp"

namespace walkex::control {
namespace {

std::array<int, interface::kLegs> wheelFrames(const model::Model& model) {
  std::array<int, interface::kLegs> f{};
  for (int l = 0; l < interface::kLegs; ++l)
    f[l] = model.frameId(std::string(interface::kLegNames[l]) + "_WHEEL_CENTER");
  return f;
}

double heading(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// u from consecutive configurations (central differences inside; at the ends one-sided, or
/// across the wrap with a period), then the contact points, their velocities and the shovel from
/// the kinematics. The reference lasts to `end_index` (held or, with `period`, repeated).
interface::Reference finish(const model::Model& model, std::vector<interface::ReferencePoint> pts,
                            double dt, double radius, long end_index, long period = 0) {
  const int n = static_cast<int>(pts.size());
  Eigen::VectorXd du(model.nu());
  for (int k = 0; k < n; ++k) {
    int a = std::max(0, k - 1), b = std::min(n - 1, k + 1), steps = b - a;
    if (period > 0 && (k == 0 || k == n - 1))  // point `period` is point 0: across the wrap
      a = static_cast<int>(period) - 1, b = 1, steps = 2;
    if (steps == 0) {
      pts[k].u.setZero();
      continue;
    }
    model::difference(model, pts[a].q, pts[b].q, du);
    pts[k].u = du / (dt * steps);
  }
  model::Data data(model);
  const auto frames = wheelFrames(model);
  const int shovel = model.frameId("SHOVEL");
  for (auto& p : pts) {
    model::forwardKinematics(model, data, p.q, p.u);
    for (int l = 0; l < interface::kLegs; ++l) {
      const int f = frames[l];
      const model::Vector6d v =
          model::frameVelocity(model, data, f, model::ReferenceFrame::kWorldAligned);
      const Eigen::Vector3d d(0.0, 0.0, -radius);  // flat-ground plan: straight below the centre
      p.wheel_position[l] = data.p_frame[f] + d;
      p.wheel_velocity[l] = v.head<3>() + v.tail<3>().cross(d);
    }
    p.shovel_position = data.p_frame[shovel];
    p.shovel_orientation = Eigen::Quaterniond(data.R_frame[shovel]);
    p.shovel_twist =
        model::frameVelocity(model, data, shovel, model::ReferenceFrame::kWorldAligned);
  }
  return interface::Reference(0.0, dt, std::move(pts), end_index, period);
}

/// The largest attitude step a standing reference asks for at its start, rad.
constexpr double kStandLevelStep = 0.5 * M_PI / 180.0;

int samples(double duration, double dt) { return static_cast<int>(std::lround(duration / dt)) + 1; }

/// A stopped drive's configuration stays put only once its leg IK (warm-started sample to
/// sample) has settled and the trapezoid's roundoff at its end is past: a second of samples.
constexpr double kStoppedSampled = 1.0;

/// Where the wheel hubs are and which way each heads, at q.
std::pair<std::array<Eigen::Vector3d, interface::kLegs>, Eigen::Vector4d> wheelPlacement(
    const model::Model& model, const Eigen::VectorXd& q) {
  model::Data data(model);
  model::forwardKinematics(model, data, q);
  const auto frames = wheelFrames(model);
  std::array<Eigen::Vector3d, interface::kLegs> centers;
  Eigen::Vector4d headings;
  for (int l = 0; l < interface::kLegs; ++l) {
    centers[l] = data.p_frame[frames[l]];
    headings[l] = heading(data.R_frame[frames[l]]);
  }
  return {centers, headings};
}

/// The legs' HAA, HFE and STEER within their limits (by `margin` rad).
bool legsWithinLimits(const model::Model& model, const Eigen::VectorXd& q, double margin) {
  for (const model::Joint& j : model.joints()) {
    if (j.leg < 0 || j.continuous || j.mode != model::ActuationMode::kTorque) continue;
    const double x = q[j.q_index];
    if (x < j.limits.lower + margin || x > j.limits.upper - margin) return false;
  }
  return true;
}

}  // namespace

Eigen::VectorXd levelledConfiguration(const model::Model& model, const Eigen::VectorXd& q_start,
                                      double yaw, double max_level) {
  auto [centers, headings] = wheelPlacement(model, q_start);
  const Eigen::Quaterniond q0 = model::baseQuaternion(q_start);
  const double yaw0 = heading(q0.toRotationMatrix());
  const double target_yaw = std::isfinite(yaw) ? yaw : yaw0;
  headings.array() += std::remainder(target_yaw - yaw0, 2.0 * M_PI);
  // The base's tilt removed as far as the legs reach: level where they can, otherwise the
  // largest fraction of the way (bisection) that keeps every wheel where it stands within 5 mm
  // and every leg joint 0.02 rad inside its limits. On a slope steeper than the legs make up
  // for, the base keeps the rest of the slope's tilt instead of a leg pressed to its stop.
  const Eigen::Quaterniond tilted =
      Eigen::AngleAxisd(target_yaw - yaw0, Eigen::Vector3d::UnitZ()) * q0;
  const Eigen::Quaterniond level(Eigen::AngleAxisd(target_yaw, Eigen::Vector3d::UnitZ()));
  constexpr double kResidual = 0.005, kMargin = 0.02;
  const auto attempt = [&](double fraction, Eigen::VectorXd& q) {
    q = q_start;
    q.segment<4>(3) = tilted.slerp(fraction, level).normalized().coeffs();
    return solveLegIk(model, q, centers, headings) <= kResidual &&
           legsWithinLimits(model, q, kMargin);
  };
  Eigen::VectorXd q, best;
  const double most = std::clamp(max_level, 0.0, 1.0);
  if (attempt(most, q)) return q;
  double lo = 0.0, hi = most;
  if (most == 0.0 || !attempt(0.0, best)) return q;  // not even as it stands: least squares
  for (int it = 0; it < 8; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (attempt(mid, q)) {
      lo = mid;
      best = q;
    } else {
      hi = mid;
    }
  }
  return best;
}

double solveLegIk(const model::Model& model, Eigen::VectorXd& q,
                  const std::array<Eigen::Vector3d, interface::kLegs>& centers,
                  const Eigen::Vector4d& headings, double heading_weight) {
  model::Data data(model);
  model::Matrix6Xd J(6, model.nu());
  const auto frames = wheelFrames(model);
  double worst = 0.0;
  for (int l = 0; l < interface::kLegs; ++l) {
    const std::string leg = interface::kLegNames[l];
    const int cols[3] = {model.joint(model.jointId(leg + "_HAA")).u_index,
                         model.joint(model.jointId(leg + "_HFE")).u_index,
                         model.joint(model.jointId(leg + "_STEER")).u_index};
    const int qi[3] = {model.joint(model.jointId(leg + "_HAA")).q_index,
                       model.joint(model.jointId(leg + "_HFE")).q_index,
                       model.joint(model.jointId(leg + "_STEER")).q_index};
    double residual = 0.0;
    for (int it = 0; it < 30; ++it) {
      model::forwardKinematics(model, data, q);
      const Eigen::Vector3d e_p = centers[l] - data.p_frame[frames[l]];
      const double e_y = std::remainder(headings[l] - heading(data.R_frame[frames[l]]), 2.0 * M_PI);
      Eigen::Vector4d e;
      e << e_p, heading_weight * e_y;
      residual = e_p.norm();
      if (e.norm() < 1e-10) break;
      model::frameJacobian(model, data, frames[l], model::ReferenceFrame::kWorldAligned, J);
      Eigen::Matrix<double, 4, 3> A;
      for (int c = 0; c < 3; ++c) {
        A.block<3, 1>(0, c) = J.block<3, 1>(0, cols[c]);
        A(3, c) = heading_weight * J(5, cols[c]);
      }
      const Eigen::Matrix3d H = A.transpose() * A + 1e-8 * Eigen::Matrix3d::Identity();
      const Eigen::Vector3d dq = H.lu().solve(A.transpose() * e);
      for (int c = 0; c < 3; ++c) q[qi[c]] += dq[c];
    }
    worst = std::max(worst, residual);
  }
  return worst;
}

interface::Reference standReference(const model::Model& model, const Eigen::VectorXd& q_start,
                                    double duration, double dt, double yaw) {
  const double wheel_radius = model.wheelRadius();
  // Two points of the one configuration, held for the duration.
  const int n = samples(duration, dt);
  std::vector<interface::ReferencePoint> pts(std::min(n, 2), interface::ReferencePoint(model));
  // Levelled from where the machine settled by at most kStandLevelStep: on flat ground that is
  // all the tilt the wheels' unequal sinkage left (0.1–0.3°); on a slope the rest is the legs'
  // give under the load (2° of pitch on 15°), and asking for it from a standstill, a step the
  // attitude task meets with 0.9 rad/s², made the legs' seals break free in a lurch and the base
  // slide (docs/wbc.md, "Standing on a slope"). The heading is the one asked for.
  const Eigen::Vector3d up = model::baseQuaternion(q_start) * Eigen::Vector3d::UnitZ();
  const double tilt = std::acos(std::clamp(up.z(), -1.0, 1.0));
  const double most = tilt > kStandLevelStep ? kStandLevelStep / tilt : 1.0;
  const Eigen::VectorXd q_hold = levelledConfiguration(model, q_start, yaw, most);
  for (auto& p : pts) p.q = q_hold;
  return finish(model, std::move(pts), dt, wheel_radius, n - 1);
}

interface::Reference postureSineReference(const model::Model& model,
                                          const Eigen::VectorXd& q_measured, const PostureSine& s,
                                          double duration, double dt, double yaw) {
  const double wheel_radius = model.wheelRadius();
  const Eigen::VectorXd q_start = levelledConfiguration(model, q_measured, yaw);
  const auto [centers, headings] = wheelPlacement(model, q_start);
  const Eigen::Quaterniond q0 = model::baseQuaternion(q_start);
  // One period sampled when it is a whole number of samples; otherwise the whole duration.
  const int n = samples(duration, dt);
  const double per_period = 1.0 / (s.frequency * dt);
  const long period = std::abs(per_period - std::round(per_period)) < 1e-9 * per_period &&
                              std::round(per_period) + 1 < n
                          ? std::lround(per_period)
                          : 0;
  std::vector<interface::ReferencePoint> pts(period > 0 ? period + 1 : n,
                                             interface::ReferencePoint(model));
  Eigen::VectorXd q = q_start;
  const size_t solved = period > 0 ? pts.size() - 1 : pts.size();  // the last repeats the first
  for (size_t k = 0; k < solved; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double w = std::sin(2.0 * M_PI * s.frequency * t);
    q[2] = q_start[2] + s.height_amplitude * w;
    const Eigen::Quaterniond tilt =
        Eigen::AngleAxisd(s.roll_amplitude * w, Eigen::Vector3d::UnitX()) *
        Eigen::AngleAxisd(s.pitch_amplitude * w, Eigen::Vector3d::UnitY()) * q0;
    q.segment<4>(3) = tilt.coeffs();
    solveLegIk(model, q, centers, headings);  // warm-started from the previous sample
    pts[k].q = q;
  }
  if (period > 0) pts[period].q = pts[0].q;
  return finish(model, std::move(pts), dt, wheel_radius, n - 1, period);
}

double straightDriveEndTime(const StraightDrive& d) {
  const double v = std::abs(d.speed), a = d.acceleration;
  if (!(v > 0.0) || !(d.distance > 0.0)) return d.start_delay;
  // The same trapezoid (or triangle) as straightDriveReference's.
  const double t_ramp = std::min(v / a, std::sqrt(d.distance / a));
  const double v_peak = a * t_ramp;
  const double t_cruise = std::max(0.0, (d.distance - a * t_ramp * t_ramp) / v_peak);
  return d.start_delay + 2.0 * t_ramp + t_cruise;
}

interface::Reference straightDriveReference(const model::Model& model,
                                            const Eigen::VectorXd& q_measured,
                                            const StraightDrive& d, double duration, double dt) {
  const double wheel_radius = model.wheelRadius();
  const Eigen::VectorXd q_start = levelledConfiguration(model, q_measured, d.heading);
  const Eigen::Quaterniond q0 = model::baseQuaternion(q_start);
  const Eigen::Vector3d ahead = q0.toRotationMatrix().col(0);
  const Eigen::Vector3d forward =
      Eigen::Vector3d(ahead.x(), ahead.y(), 0.0).normalized() * (d.speed >= 0 ? 1.0 : -1.0);
  const double v = std::abs(d.speed), a = d.acceleration;
  // Trapezoid (or triangle when the distance is short).
  const double t_ramp = std::min(v / a, std::sqrt(d.distance / a));
  const double v_peak = a * t_ramp;
  const double t_cruise = std::max(0.0, (d.distance - a * t_ramp * t_ramp) / v_peak);
  const auto travelled = [&](double t) {
    t -= d.start_delay;
    if (t <= 0) return 0.0;
    if (t < t_ramp) return 0.5 * a * t * t;
    const double s1 = 0.5 * a * t_ramp * t_ramp;
    if (t < t_ramp + t_cruise) return s1 + v_peak * (t - t_ramp);
    const double tb = std::min(t - t_ramp - t_cruise, t_ramp);
    return s1 + v_peak * t_cruise + v_peak * tb - 0.5 * a * tb * tb;
  };
  // Sampled until a while after it stops, then held: the stopped configuration to the end.
  const int n = samples(duration, dt);
  std::vector<interface::ReferencePoint> pts(
      std::min(n, samples(straightDriveEndTime(d) + kStoppedSampled, dt)),
      interface::ReferencePoint(model));
  const double sign = d.speed >= 0 ? 1.0 : -1.0;
  const double yaw0 =
      std::atan2(forward.y(), forward.x()) - (sign < 0 ? M_PI : 0.0);  // the base's heading
  // The wheel hubs in the base's heading frame at the start, and their distance to the turning
  // centre (0, 1/κ) in that frame: the ratio of each wheel's ground speed to the base's.
  model::Data data(model);
  model::forwardKinematics(model, data, q_start);
  const auto frames = wheelFrames(model);
  const Eigen::Matrix2d Rh0 = Eigen::Rotation2Dd(yaw0).toRotationMatrix();
  std::array<Eigen::Vector2d, interface::kLegs> hub_local;
  std::array<double, interface::kLegs> hub_z{}, speed_ratio{};
  for (int l = 0; l < interface::kLegs; ++l) {
    hub_local[l] = Rh0.transpose() * (data.p_frame[frames[l]].head<2>() - q_start.head<2>());
    hub_z[l] = data.p_frame[frames[l]].z();
    speed_ratio[l] = d.curvature == 0.0
                         ? 1.0
                         : (Eigen::Vector2d(0.0, 1.0 / d.curvature) - hub_local[l]).norm() *
                               std::abs(d.curvature);
  }
  Eigen::VectorXd q = q_start;
  for (size_t k = 0; k < pts.size(); ++k) {
    const double s = travelled(static_cast<double>(k) * dt);  // along the base's path
    const double dpsi = d.curvature * sign * s;  // reversing along an arc turns the other way
    Eigen::Vector2d offset;                      // in the start's heading frame
    if (d.curvature == 0.0) {
      offset = Eigen::Vector2d(sign * s, 0.0);
    } else {
      const double R = 1.0 / d.curvature;
      offset = Eigen::Vector2d(R * std::sin(dpsi), R * (1.0 - std::cos(dpsi)));
    }
    q.head<2>() = q_start.head<2>() + Rh0 * offset;
    q.segment<4>(3) = (Eigen::AngleAxisd(dpsi, Eigen::Vector3d::UnitZ()) * q0).coeffs();
    if (d.curvature != 0.0) {  // steer every wheel about the centre; hubs ride along with the base
      const Eigen::Matrix2d Rh = Eigen::Rotation2Dd(yaw0 + dpsi).toRotationMatrix();
      std::array<Eigen::Vector3d, interface::kLegs> centers;
      Eigen::Vector4d headings;
      for (int l = 0; l < interface::kLegs; ++l) {
        centers[l] << q.head<2>() + Rh * hub_local[l], hub_z[l];
        const Eigen::Vector2d to_centre = Eigen::Vector2d(0.0, 1.0 / d.curvature) - hub_local[l];
        // Steered in place over the standing start, so the reference has no jump.
        const double ramp =
            d.start_delay > 0.0 ? std::min(1.0, static_cast<double>(k) * dt / d.start_delay) : 1.0;
        const double steer = std::remainder(
            std::atan2(to_centre.y(), to_centre.x()) - std::copysign(M_PI / 2, d.curvature),
            2 * M_PI);
        headings[l] = yaw0 + dpsi + ramp * steer;
      }
      // The heading decides the rolling direction: it must be met; the hub may move a little.
      solveLegIk(model, q, centers, headings, 30.0);
    }
    for (int l = 0; l < interface::kLegs; ++l) {  // rolling: spin = own ground distance / r
      const model::Joint& w =
          model.joint(model.jointId(std::string(interface::kLegNames[l]) + "_WHEEL"));
      q[w.q_index] = q_start[w.q_index] + sign * speed_ratio[l] * s / wheel_radius;
    }
    pts[k].q = q;
  }
  return finish(model, std::move(pts), dt, wheel_radius, n - 1);
}

}  // namespace walkex::control
