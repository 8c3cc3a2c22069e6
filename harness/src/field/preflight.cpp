#include "walkex/harness/preflight.hpp"

#include "../output.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "walkex/can/ecu_emulator.hpp"
#include "walkex/can/frame.hpp"

namespace walkex::harness {
namespace {

constexpr double kDeg = 180.0 / M_PI;

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char s[160];
  std::snprintf(s, sizeof s, f, a, b, c);
  return s;
}

PreflightCheck heartbeats(const PreflightInput& in, const PreflightLimits& lim) {
  PreflightCheck c{"ECU heartbeats", true, ""};
  const auto& msgs = in.bus->messageSet().messages();
  for (size_t k = 0; k < msgs.size(); ++k) {
    if (msgs[k].kind != can::MessageKind::kEcuHeartbeat) continue;
    const double age = in.bus->age(k);
    char node[16];
    std::snprintf(node, sizeof node, "0x%02X", msgs[k].id - can::MessageSet::kHeartbeatBase);
    if (!(age <= lim.heartbeat_age_s)) {
      c.go = false;
      c.detail += std::string(c.detail.empty() ? "" : "; ") + "ECU node " + node + " (" +
                  msgs[k].name + ") silent" +
                  (std::isfinite(age) ? fmt(" for %.2f s", age) : std::string(": never heard"));
    } else if (c.go) {
      c.detail += std::string(c.detail.empty() ? "" : ", ") + "node " + node +
                  fmt(" %.0f ms ago", 1e3 * age);
    }
  }
  return c;
}

PreflightCheck freshness(const PreflightInput& in, const PreflightLimits& lim) {
  PreflightCheck c{"signals fresh", true, ""};
  const auto& msgs = in.bus->messageSet().messages();
  int checked = 0;
  double oldest = 0.0;
  std::vector<std::string> stale;
  double stale_age = 0.0, stale_limit = 0.0;
  for (size_t k = 0; k < msgs.size(); ++k) {
    const can::Message& m = msgs[k];
    // What the ECUs send (the operator's e-stop panel is not theirs; heartbeats have their row).
    if (m.direction != can::Direction::kFromMachine || m.kind == can::MessageKind::kEstop ||
        m.kind == can::MessageKind::kEcuHeartbeat)
      continue;
    if (m.kind == can::MessageKind::kGnss &&
        m.antenna >= static_cast<int>(in.sensors->gnss.antennas.size()))
      continue;
    const double limit =
        m.rate_scaled ? lim.signal_age_periods * in.control_period_s : lim.slow_signal_age_s;
    const double age = in.bus->age(k);
    ++checked;
    if (std::isfinite(age)) oldest = std::max(oldest, m.rate_scaled ? age : 0.0);
    if (!(age <= limit)) {
      stale.push_back(m.name);
      if (!(age <= stale_age))
        stale_age = age, stale_limit = limit;  // the stalest (∞: never received)
    }
  }
  if (stale.empty()) {
    c.detail = std::to_string(checked) + " messages, per-tick ones at most " +
               fmt("%.1f ms old", 1e3 * oldest);
    return c;
  }
  c.go = false;
  c.detail = std::to_string(stale.size()) + " of " + std::to_string(checked) + " messages stale (" +
             stale[0];
  for (size_t i = 1; i < std::min<size_t>(stale.size(), 3); ++i) c.detail += ", " + stale[i];
  if (stale.size() > 3) c.detail += ", …";
  c.detail += std::string("), the stalest ") +
              (std::isfinite(stale_age) ? fmt("%.3f s old (limit %.3f s)", stale_age, stale_limit)
                                        : std::string("never received"));
  return c;
}

PreflightCheck ranges(const PreflightInput& in, const PreflightLimits& lim) {
  PreflightCheck c{"signals in range", true, ""};
  const interface::Measurement& m = *in.measurement;
  const auto bad = [&](const std::string& what) {
    c.go = false;
    c.detail += std::string(c.detail.empty() ? "" : "; ") + what;
  };
  for (const model::Joint& j : in.model->joints()) {
    if (!j.has_encoder) continue;
    const int i = j.index;
    const double q = m.joint_position[i], v = m.joint_velocity[i];
    if (!std::isfinite(q) || !std::isfinite(v)) {
      bad(j.name + " encoder has no value");
      continue;
    }
    if (!j.continuous && (q < j.limits.lower - lim.joint_limit_margin ||
                          q > j.limits.upper + lim.joint_limit_margin))
      bad(j.name + fmt(" at %.3f, outside [%.3f, %.3f]", q, j.limits.lower, j.limits.upper));
    if (std::abs(v) > j.limits.velocity)
      bad(j.name + fmt(" velocity %.3f beyond its limit %.3f", v, j.limits.velocity));
  }
  const struct {
    const char* name;
    const interface::ImuSample* s;
  } imus[] = {{"chassis IMU", &m.chassis_imu}, {"cabin IMU", &m.cabin_imu}};
  for (const auto& imu : imus) {
    if (!imu.s->valid || !imu.s->specific_force.allFinite() ||
        !imu.s->angular_velocity.allFinite()) {
      bad(std::string(imu.name) + " has no valid sample");
      continue;
    }
    const double f = imu.s->specific_force.norm();
    if (std::abs(f - 9.81) > lim.gravity_tolerance * 9.81)
      bad(std::string(imu.name) + fmt(" reads %.2f m/s² standing (g = 9.81)", f));
    if (imu.s->angular_velocity.norm() > lim.max_rate_standing)
      bad(std::string(imu.name) +
          fmt(" turns at %.3f rad/s standing", imu.s->angular_velocity.norm()));
  }
  const auto& ant = in.sensors->gnss.antennas;
  if (!m.gnss.valid || m.gnss.antennas < static_cast<int>(ant.size())) {
    bad("GNSS: no RTK fix");
  } else if (ant.size() == 2 && ant[0].frame == ant[1].frame) {
    const double expected = (ant[0].position - ant[1].position).norm();
    const double measured = (m.gnss.position[0] - m.gnss.position[1]).norm();
    if (std::abs(measured - expected) > lim.antenna_baseline_tolerance_m)
      bad(fmt("GNSS antennas %.3f m apart, their baseline is %.3f m", measured, expected));
  }
  if (c.go) c.detail = "encoders within limits, IMUs read g and rest, GNSS baseline as mounted";
  return c;
}

PreflightCheck estimator(const PreflightInput& in, const PreflightLimits& lim) {
  PreflightCheck c{"estimator converged", false, ""};
  if (!in.estimate || !in.estimate->valid) {
    c.detail = "no estimate yet (start-up alignment needs the machine standing with RTK fixes)";
    return c;
  }
  const auto& P = in.estimate->covariance;
  const double s_pos = std::sqrt(P.block<3, 3>(0, 0).diagonal().maxCoeff());
  const double s_tilt = std::sqrt(std::max(P(3, 3), P(4, 4))) * kDeg,
               s_yaw = std::sqrt(P(5, 5)) * kDeg;
  c.go = s_pos <= lim.max_position_sigma_m && s_tilt <= lim.max_tilt_sigma_deg &&
         s_yaw <= lim.max_yaw_sigma_deg;
  c.detail = fmt("σ position %.3f m, tilt %.3f°, yaw %.3f°", s_pos, s_tilt, s_yaw) +
             (c.go ? ""
                   : fmt(" (limits %.3f m, %.2f°, %.2f°)", lim.max_position_sigma_m,
                         lim.max_tilt_sigma_deg, lim.max_yaw_sigma_deg));
  return c;
}

PreflightCheck planValid(const PreflightInput& in) {
  PreflightCheck c{"plan valid", true, in.plan_summary};
  if (in.plan_error) {
    c.go = false;
    c.detail = *in.plan_error;
  }
  return c;
}

PreflightCheck planStart(const PreflightInput& in, const PreflightLimits& lim) {
  PreflightCheck c{"plan start matches", false, ""};
  if (in.plan_error) {
    c.detail = "no valid plan to compare with";
    return c;
  }
  if (!in.estimate || !in.estimate->valid) {
    c.detail = "no estimate to compare with";
    return c;
  }
  interface::ReferencePoint p(*in.model);
  in.reference->sample(in.reference->startTime(), p);
  const double dxy = (p.q.head<2>() - in.estimate->position.head<2>()).norm();
  const double yaw_est = rollPitchYaw(in.estimate->orientation.toRotationMatrix()).z();
  const double dyaw =
      std::abs(std::remainder(baseRollPitchYaw(p.q).z() - yaw_est, 2 * M_PI)) * kDeg;
  double djoint = 0.0;
  std::string worst;
  for (const model::Joint& j : in.model->joints()) {
    const double q = in.measurement->joint_position[j.index];
    if (!j.has_encoder || !std::isfinite(q)) continue;
    const double d = j.continuous ? std::abs(std::remainder(p.q[j.q_index] - q, 2 * M_PI))
                                  : std::abs(p.q[j.q_index] - q);
    if (d > djoint) djoint = d, worst = j.name;
  }
  c.go = dxy <= lim.start_xy_m && dyaw <= lim.start_yaw_deg && djoint <= lim.start_joint;
  c.detail = fmt("base %.3f m and %.2f° from the plan's start, ", dxy, dyaw) +
             fmt("joints within %.3f", djoint) + (worst.empty() ? "" : " (" + worst + ")") +
             (c.go ? ""
                   : fmt("; tolerances %.2f m, %.1f°, %.2f", lim.start_xy_m, lim.start_yaw_deg,
                         lim.start_joint));
  return c;
}

PreflightCheck busLoad(const PreflightInput& in, const PreflightLimits& lim) {
  PreflightCheck c{"bus load", true, ""};
  double load[2];
  for (int b = 0; b < 2; ++b)
    load[b] =
        (in.bus->receivedBits(b) - in.bits_before[b]) / std::max(1e-3, in.window_s) / lim.bitrate;
  c.go = load[0] <= lim.max_bus_load && load[1] <= lim.max_bus_load;
  c.detail = fmt("received: bus 0 %.1f %%, bus 1 %.1f %% of 1 Mbit/s (worst-case frame bits)",
                 100 * load[0], 100 * load[1]) +
             (c.go ? "" : fmt("; limit %.0f %%", 100 * lim.max_bus_load));
  return c;
}

PreflightCheck machineState(const PreflightInput& in) {
  PreflightCheck c{"machine state", true, ""};
  for (int b = 0; b < 2; ++b) {
    const int s = in.bus->machineState(b);
    const char* name = s == 0   ? "operational"
                       : s == 1 ? "degraded"
                       : s == 2 ? "safe state, awaiting arming"
                                : "not reported";
    if (s < 0) c.go = false;
    c.detail += std::string(b ? ", " : "") + "ECU " + std::to_string(b) + " " + name;
  }
  return c;
}

}  // namespace

std::vector<PreflightCheck> preflightChecks(const PreflightInput& in,
                                            const PreflightLimits& limits) {
  return {heartbeats(in, limits), freshness(in, limits), ranges(in, limits),
          machineState(in),       estimator(in, limits), planValid(in),
          planStart(in, limits),  busLoad(in, limits)};
}

bool allGo(const std::vector<PreflightCheck>& checks) {
  for (const auto& c : checks)
    if (!c.go) return false;
  return true;
}

std::string preflightTable(const std::vector<PreflightCheck>& checks) {
  std::ostringstream os;
  os << "  pre-flight\n";
  for (const auto& c : checks) {
    char line[96];
    std::snprintf(line, sizeof line, "  %-6s %-22s ", c.go ? "GO" : "NO-GO", c.name.c_str());
    os << line << c.detail << "\n";
  }
  os << "  → " << (allGo(checks) ? "GO" : "NO-GO") << "\n";
  return os.str();
}

std::string firstNoGo(const std::vector<PreflightCheck>& checks) {
  for (const auto& c : checks)
    if (!c.go) return c.name + ": " + c.detail;
  return "";
}

}  // namespace walkex::harness
