#include "walkex/twin/wheel_soil_contact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include <Eigen/Geometry>
#include <string>

#include "walkex/common/check.hpp"

namespace walkex::twin {
namespace {

double bekkerLoad(const WheelGeometry& w, const terrain::SoilParameters& s, double z) {
  return (3.0 - s.n) / 3.0 * (s.k_c + w.width * s.k_phi) * std::sqrt(2.0 * w.radius) *
         std::pow(z, (2.0 * s.n + 1.0) / 2.0);
}

// Every 5°: a corner between two rays of a 0.63 m rim is inside it by at most r(1 − cos 2.5°) =
// 0.6 mm before a ray finds it.
constexpr int kRays = 72;
constexpr double kRaySpacing = 2.0 * std::numbers::pi / kRays;

/// cos and sin of the rays' angles from `down`, mirrored so that rays ±θ are exactly symmetric
/// (on a plane the deepest ray is then exactly the one along −n).
const std::array<Eigen::Vector2d, kRays>& rayAngles() {
  static const std::array<Eigen::Vector2d, kRays> table = [] {
    std::array<Eigen::Vector2d, kRays> t{};
    for (int k = 0; k <= kRays / 2; ++k) {
      t[k] = {std::cos(k * kRaySpacing), std::sin(k * kRaySpacing)};
      if (k > 0 && k < kRays / 2) t[kRays - k] = {t[k].x(), -t[k].y()};
    }
    return t;
  }();
  return table;
}

/// Distance from `c` (at `clearance` > 0 above the ground) along the unit ray `u` to where it
/// meets the ground, if within `r`: regula falsi (Illinois), exact in one step on a plane and
/// smooth in the wheel's pose. Rays pointing more than 30° above the horizon are not cast: they
/// meet only a wall higher than 1.5 wheel radii.
std::optional<double> rayHit(const terrain::HeightField& g, const Eigen::Vector3d& c,
                             double clearance, const Eigen::Vector3d& u, double r) {
  if (u.z() > 0.5) return std::nullopt;
  const Eigen::Vector3d tip = c + r * u;
  if (!g.contains(tip.x(), tip.y())) return std::nullopt;
  const auto above = [&](double t) {
    const Eigen::Vector3d p = c + t * u;
    return p.z() - g.height(p.x(), p.y());
  };
  double lo = 0.0, hi = r, f_lo = clearance, f_hi = above(r);
  if (!(f_hi < 0.0)) return std::nullopt;
  int side = 0;  // which end stayed last step (Illinois halves its value when it stays twice)
  double t = hi;
  for (int it = 0; it < 30 && hi - lo > 1e-9; ++it) {
    t = lo + (hi - lo) * f_lo / (f_lo - f_hi);
    const double f = above(t);
    if (std::abs(f) < 1e-10) break;
    if (f > 0.0) {
      lo = t, f_lo = f;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = t, f_hi = f;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return t;
}

struct Fan {
  Eigen::Vector3d down, forward;  // orthonormal, in the wheel plane
  Eigen::Vector3d ray(double c, double s) const { return c * down + s * forward; }
};

/// The deepest direction of the run of penetrating rays [first, first + count) (indices mod
/// kRays), with the run's mean ground normal.
PatchGeometry deepestOfRun(const std::array<double, kRays>& depth, int first, int count,
                           const Fan& fan, const terrain::HeightField& g, const Eigen::Vector3d& c,
                           double clearance, double r) {
  int k = first % kRays;
  for (int i = 1; i < count; ++i)
    if (depth[(first + i) % kRays] > depth[k]) k = (first + i) % kRays;
  const auto& angle = rayAngles();
  PatchGeometry best{fan.ray(angle[k].x(), angle[k].y()), depth[k]};
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i) {
    const int j = (first + i) % kRays;
    const Eigen::Vector3d hit = c + (r - depth[j]) * fan.ray(angle[j].x(), angle[j].y());
    normal += depth[j] * g.normal(hit.x(), hit.y());
  }
  best.normal = normal.norm() > 0.0 ? normal.normalized() : g.normal(c.x(), c.y());
  // Between the neighbouring rays, a golden-section search for the deepest direction: a corner
  // is a kink in the depth, where interpolating between rays would cut the peak off.
  const auto deepAt = [&](double theta) {
    const std::optional<double> t =
        rayHit(g, c, clearance, fan.ray(std::cos(theta), std::sin(theta)), r);
    return t ? r - *t : -1.0;
  };
  const double centre = std::atan2(angle[k].y(), angle[k].x());
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = centre - kRaySpacing, hi = centre + kRaySpacing;
  double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
  double d1 = deepAt(x1), d2 = deepAt(x2);
  for (int it = 0; it < 16; ++it) {
    if (d1 > d2) {
      hi = x2, x2 = x1, d2 = d1, x1 = hi - golden * (hi - lo), d1 = deepAt(x1);
    } else {
      lo = x1, x1 = x2, d1 = d2, x2 = lo + golden * (hi - lo), d2 = deepAt(x2);
    }
  }
  const double theta = d1 > d2 ? x1 : x2;
  if (std::max(d1, d2) > best.penetration)
    best.direction = fan.ray(std::cos(theta), std::sin(theta)), best.penetration = std::max(d1, d2);
  return best;
}

}  // namespace

double bekkerStaticSinkage(const WheelGeometry& w, const terrain::SoilParameters& s, double load) {
  WALKEX_THROW_UNLESS(w.radius > 0.0 && w.width > 0.0,
                      "wheel " + std::to_string(w.radius) + " × " + std::to_string(w.width) + " m");
  const double k = (3.0 - s.n) / 3.0 * (s.k_c + w.width * s.k_phi) * std::sqrt(2.0 * w.radius);
  return std::pow(load / k, 2.0 / (2.0 * s.n + 1.0));
}

void Patches::offer(const PatchGeometry& p) {
  if (count < 2) {
    at[static_cast<std::size_t>(count++)] = p;
  } else if (p.penetration > at[1].penetration) {
    at[1] = p;
  } else {
    return;
  }
  if (count == 2 && at[1].penetration > at[0].penetration) std::swap(at[0], at[1]);
}

Patches findPatches(const WheelGeometry& wheel, const WheelState& st,
                    const terrain::HeightField& ground) {
  const Eigen::Vector3d& c = st.center;
  if (!ground.contains(c.x(), c.y())) return {};
  const Eigen::Vector3d n = ground.normal(c.x(), c.y());
  const Eigen::Vector3d a = st.axis.normalized();
  Fan fan;
  fan.down = -(n - n.dot(a) * a);
  if (fan.down.norm() < 1e-9) return {};  // wheel lying flat: not a rolling contact
  fan.down.normalize();
  fan.forward = fan.down.cross(a);
  const double r = wheel.radius;
  const double clearance = c.z() - ground.height(c.x(), c.y());
  if (!(clearance > 0.0)) {  // buried centre: no ray starts above ground; the local plane
    const Eigen::Vector3d rim = c + r * fan.down;
    if (!ground.contains(rim.x(), rim.y())) return {};
    const double z =
        (Eigen::Vector3d(rim.x(), rim.y(), ground.height(rim.x(), rim.y())) - rim).dot(n);
    Patches one;
    if (z > 0.0) one.offer({fan.down, z / std::max(-fan.down.dot(n), 1e-6), n});
    return one;
  }
  std::array<double, kRays> depth{};
  const auto& angle = rayAngles();
  int clear_ray = -1;
  for (int k = 0; k < kRays; ++k) {
    const std::optional<double> t =
        rayHit(ground, c, clearance, fan.ray(angle[k].x(), angle[k].y()), r);
    depth[k] = t ? r - *t : -1.0;
    if (!t) clear_ray = k;
  }
  // A clear ray always exists: rays above 30° are not cast (rayHit). Runs of penetrating rays,
  // starting after it.
  Patches patches;
  for (int i = 1; i <= kRays;) {
    const int first = clear_ray + i;
    int count = 0;
    while (i + count <= kRays && depth[(first + count) % kRays] >= 0.0) ++count;
    if (count > 0) patches.offer(deepestOfRun(depth, first, count, fan, ground, c, clearance, r));
    i += count + 1;
  }
  return patches;
}

namespace {

/// One patch's forces, advancing its shear state.
WheelContact patchContact(const WheelGeometry& wheel, const WheelState& st,
                          const PatchGeometry& patch, const terrain::SoilParameters& soil,
                          const ContactOptions& opt, double dt, Eigen::Vector2d& shear) {
  WheelContact c;
  const Eigen::Vector3d a = st.axis.normalized();
  const Eigen::Vector3d rim = st.center + wheel.radius * patch.direction;
  const Eigen::Vector3d& n = patch.normal;
  const double z = patch.penetration * std::max(-patch.direction.dot(n), 0.0);
  if (!(z > 0.0)) return c;
  c.in_contact = true;
  c.patches = 1;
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
  const Eigen::Vector2d previous = shear;
  shear = (shear + dt * s) / (1.0 + dt * relax);
  const double K = soil.shear_modulus;
  if (shear.norm() > 20.0 * K) shear *= 20.0 * K / shear.norm();  // sliding: e^(−20) ≈ 0
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  if (shear.norm() > 0.0)
    f = -c.shear_limit * (1.0 - std::exp(-shear.norm() / K)) * shear.normalized();
  // Damping of the shear mode (stiffness limit/K) on dj/dt: along e_x at the wheel's rim mass,
  // along e_y at the corner mass; it damps a standing patch's oscillation and vanishes in steady
  // rolling. Then the shear limit.
  const double k_shear = c.shear_limit / K;
  const Eigen::Vector2d dj = (shear - previous) / dt;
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
  c.moment = (rim - st.center).cross(c.force);
  return c;
}

}  // namespace

WheelContact WheelSoilContact::update(const WheelGeometry& wheel, const WheelState& st,
                                      const terrain::HeightField& ground,
                                      const terrain::SoilParameters& soil,
                                      const ContactOptions& opt, double dt) {
  const Patches found = findPatches(wheel, st, ground);
  // Each patch keeps the shear state of last step's patch along nearly the same ray (within 30°);
  // a new patch starts unsheared.
  std::array<PatchState, 2> next{};
  std::array<bool, 2> taken{};
  for (size_t i = 0; i < found.size(); ++i) {
    next[i].direction = found[i].direction;
    for (int j = 0; j < 2; ++j)
      if (!taken[j] &&
          patches_[j].direction.dot(found[i].direction) > std::cos(std::numbers::pi / 6)) {
        next[i].shear = patches_[j].shear;
        taken[j] = true;
        break;
      }
  }
  WheelContact total;
  for (size_t i = 0; i < found.size(); ++i) {
    const WheelContact c = patchContact(wheel, st, found[i], soil, opt, dt, next[i].shear);
    if (!c.in_contact) {
      next[i] = {};
      continue;
    }
    if (!total.in_contact) {
      total = c;
    } else {
      total.patches += 1;
      total.force += c.force;
      total.moment += c.moment;
    }
  }
  patches_ = next;
  return total;
}

}  // namespace walkex::twin
