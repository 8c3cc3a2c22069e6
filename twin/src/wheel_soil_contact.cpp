#include "walkex/twin/wheel_soil_contact.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <string>

#include "walkex/common/check.hpp"

namespace walkex::twin {
namespace {

double bekkerLoad(const WheelGeometry& w, const terrain::SoilParameters& s, double z) {
  return (3.0 - s.n) / 3.0 * (s.k_c + w.width * s.k_phi) * std::sqrt(2.0 * w.radius) *
         std::pow(z, (2.0 * s.n + 1.0) / 2.0);
}

}  // namespace

double bekkerStaticSinkage(const WheelGeometry& w, const terrain::SoilParameters& s, double load) {
  WALKEX_THROW_UNLESS(w.radius > 0.0 && w.width > 0.0,
                      "wheel " + std::to_string(w.radius) + " × " + std::to_string(w.width) + " m");
  const double k = (3.0 - s.n) / 3.0 * (s.k_c + w.width * s.k_phi) * std::sqrt(2.0 * w.radius);
  return std::pow(load / k, 2.0 / (2.0 * s.n + 1.0));
}

WheelContact WheelSoilContact::update(const WheelGeometry& wheel, const WheelState& st,
                                      const terrain::HeightField& ground,
                                      const terrain::SoilParameters& soil,
                                      const ContactOptions& opt, double dt) {
  WheelContact c;
  const auto& center = st.center;
  if (!ground.contains(center.x(), center.y())) {
    reset();
    return c;
  }
  const Eigen::Vector3d n = ground.normal(center.x(), center.y());
  const Eigen::Vector3d a = st.axis.normalized();
  // Lowest rim point: from the centre along −n projected into the wheel plane.
  Eigen::Vector3d down = -(n - n.dot(a) * a);
  if (down.norm() < 1e-9) {  // wheel lying flat: not a rolling contact
    reset();
    return c;
  }
  down.normalize();
  const Eigen::Vector3d rim = center + wheel.radius * down;
  if (!ground.contains(rim.x(), rim.y())) {
    reset();
    return c;
  }
  // Penetration along the normal below the rim point, with the ground locally a plane.
  const Eigen::Vector3d g(rim.x(), rim.y(), ground.height(rim.x(), rim.y()));
  const double z = (g - rim).dot(n);
  if (z <= 0.0) {  // lifted: the patch's shear is gone
    reset();
    return c;
  }

  c.in_contact = true;
  c.point = rim;
  c.normal = n;
  c.sinkage = z;
  c.rolling = a.cross(n).normalized();
  const Eigen::Vector3d lateral = n.cross(c.rolling);

  // Normal force: Bekker, plus damping of the sinkage rate; soil never pulls.
  const double W = bekkerLoad(wheel, soil, z);
  const double stiffness = (2.0 * soil.n + 1.0) / 2.0 * W / z;
  const double damping = 2.0 * opt.damping_ratio * std::sqrt(stiffness * opt.corner_mass);
  const double sink_rate = -st.velocity.dot(n);
  c.normal_force = std::max(0.0, W + damping * sink_rate);

  // The patch: its length, the shear it can carry, the rim's slip against the ground.
  const double vx = st.velocity.dot(c.rolling), vy = st.velocity.dot(lateral);
  const double v_roll = wheel.radius * st.spin;  // +spin about a rolls towards +e_x
  const double ref = std::max({std::abs(v_roll), std::abs(vx), opt.slip_velocity});
  c.slip = std::clamp((v_roll - vx) / ref, -1.0, 1.0);
  const double theta = std::acos(std::max(-1.0, 1.0 - z / wheel.radius));
  const double L = std::max(wheel.radius * theta, 1e-4);
  c.shear_limit = wheel.width * L * soil.cohesion + c.normal_force * std::tan(soil.friction_angle);

  // Shear displacement: driven by the slip velocity, relaxed as soil passes through the patch
  // (implicit in the relaxation, so any rolling speed is stable), bounded once fully sliding.
  const Eigen::Vector2d s(vx - v_roll, vy);
  const double relax = std::abs(v_roll) / (0.5 * L);
  const Eigen::Vector2d previous = shear_;
  shear_ = (shear_ + dt * s) / (1.0 + dt * relax);
  const double K = soil.shear_modulus;
  if (shear_.norm() > 20.0 * K) shear_ *= 20.0 * K / shear_.norm();  // sliding: e^(−20) ≈ 0
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  if (shear_.norm() > 0.0)
    f = -c.shear_limit * (1.0 - std::exp(-shear_.norm() / K)) * shear_.normalized();
  // Damping of the shear mode (stiffness limit/K) on dj/dt: along e_x at the wheel's rim mass,
  // along e_y at the corner mass; it damps a standing patch's oscillation and vanishes in steady
  // rolling. Then the shear limit.
  const double k_shear = c.shear_limit / K;
  const Eigen::Vector2d dj = (shear_ - previous) / dt;
  f.x() -= 2.0 * opt.damping_ratio * std::sqrt(k_shear * opt.rim_mass) * dj.x();
  f.y() -= 2.0 * opt.damping_ratio * std::sqrt(k_shear * opt.corner_mass) * dj.y();
  if (f.norm() > c.shear_limit) f *= c.shear_limit / f.norm();
  c.traction = f.x();
  c.lateral_force = f.y();

  // Compaction resistance opposes the centre's motion along e_x (smoothly through standstill).
  c.rolling_resistance =
      (soil.k_c + wheel.width * soil.k_phi) * std::pow(z, soil.n + 1.0) / (soil.n + 1.0);
  const double resist = -c.rolling_resistance * std::tanh(vx / opt.slip_velocity);

  c.force = c.normal_force * n + (c.traction + resist) * c.rolling + c.lateral_force * lateral;
  return c;
}

}  // namespace walkex::twin
