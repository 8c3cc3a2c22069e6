#include "walkex/can/message_set.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "walkex/can/frame.hpp"

namespace walkex::can {
namespace {

constexpr double kFull16 = 32767.0;

/// The legs' joints on bus 0, the rest (cabin, arm) on bus 1: by the model's leg membership.
bool onArmBus(const model::Joint& j) { return j.leg < 0; }

Signal int16Signal(std::string name, Quantity q, int index, int axis, int start, double full_scale,
                   std::string unit) {
  return {std::move(name), q, index, axis, start, 2, full_scale / kFull16, 0.0, std::move(unit)};
}

/// A signal of no joint, antenna or axis.
Signal plainSignal(std::string name, Quantity q, int start, int bytes, std::string unit) {
  return {std::move(name), q, -1, -1, start, bytes, 1.0, 0.0, std::move(unit)};
}

const char* unitOf(const model::Joint& j, const char* rotary, const char* linear) {
  return j.type == model::JointType::kPrismatic ? linear : rotary;
}

}  // namespace

MessageSet::MessageSet(const model::Model& model) {
  for (const model::Joint& j : model.joints()) joint_bus_.push_back(onArmBus(j) ? 1 : 0);
  for (int bus = 0; bus < 2; ++bus) {
    std::vector<const model::Joint*> all, encoded, pressured;
    for (const model::Joint& j : model.joints()) {
      if (joint_bus_[j.index] != bus) continue;
      all.push_back(&j);
      if (j.has_encoder) encoded.push_back(&j);
      if (j.mode == model::ActuationMode::kTorque) pressured.push_back(&j);
    }
    // Commands: three joints, 16 bit each, in the joint's mode; counter and CRC.
    for (size_t k = 0; k * kJointsPerCommand < all.size(); ++k) {
      Message m{"command_" + std::to_string(bus) + "_" + std::to_string(k),
                kCommandBase + 8 * bus + static_cast<std::uint32_t>(k),
                bus,
                0.01,
                Direction::kToMachine,
                8,
                true,
                true,
                {}};
      m.kind = MessageKind::kCommand;
      for (size_t i = 0; i < kJointsPerCommand && k * kJointsPerCommand + i < all.size(); ++i) {
        const model::Joint& j = *all[k * kJointsPerCommand + i];
        const bool torque = j.mode == model::ActuationMode::kTorque;
        m.signals.push_back(int16Signal(
            j.name + (torque ? ".torque" : ".velocity"), Quantity::kJointCommand, j.index, -1,
            static_cast<int>(2 * i), torque ? j.limits.effort : j.limits.velocity,
            torque ? unitOf(j, "N·m", "N") : unitOf(j, "rad/s", "m/s")));
      }
      messages_.push_back(m);
    }
    // Feedback: position and velocity of two encoded joints (the wheels have none).
    for (size_t k = 0; k * kJointsPerFeedback < encoded.size(); ++k) {
      Message m{"feedback_" + std::to_string(bus) + "_" + std::to_string(k),
                kFeedbackBase + 16 * bus + static_cast<std::uint32_t>(k),
                bus,
                0.01,
                Direction::kFromMachine,
                8,
                false,
                true,
                {}};
      m.kind = MessageKind::kJointFeedback;
      for (size_t i = 0; i < kJointsPerFeedback && k * kJointsPerFeedback + i < encoded.size();
           ++i) {
        const model::Joint& j = *encoded[k * kJointsPerFeedback + i];
        const double range =
            j.continuous ? M_PI
                         : std::max(std::abs(j.limits.lower), std::abs(j.limits.upper)) * 1.05;
        m.signals.push_back(int16Signal(j.name + ".position", Quantity::kJointPosition, j.index, -1,
                                        static_cast<int>(4 * i), range, unitOf(j, "rad", "m")));
        m.signals.push_back(int16Signal(j.name + ".velocity", Quantity::kJointVelocity, j.index, -1,
                                        static_cast<int>(4 * i + 2), 1.5 * j.limits.velocity,
                                        unitOf(j, "rad/s", "m/s")));
      }
      m.length = static_cast<int>(4 * m.signals.size() / 2);
      messages_.push_back(m);
    }
    // Efforts from the cylinder pressures, four joints to a frame.
    for (size_t k = 0; k * kJointsPerEffort < pressured.size(); ++k) {
      Message m{"effort_" + std::to_string(bus) + "_" + std::to_string(k),
                kEffortBase + 8 * bus + static_cast<std::uint32_t>(k),
                bus,
                0.01,
                Direction::kFromMachine,
                8,
                false,
                true,
                {}};
      m.kind = MessageKind::kJointEffort;
      for (size_t i = 0; i < kJointsPerEffort && k * kJointsPerEffort + i < pressured.size(); ++i) {
        const model::Joint& j = *pressured[k * kJointsPerEffort + i];
        m.signals.push_back(int16Signal(j.name + ".effort", Quantity::kJointEffort, j.index, -1,
                                        static_cast<int>(2 * i), 1.5 * j.limits.effort,
                                        unitOf(j, "N·m", "N")));
      }
      m.length = static_cast<int>(2 * m.signals.size());
      messages_.push_back(m);
    }
    // The IMU on this bus: the chassis one on the legs' bus, the cabin one on the arm's.
    const std::string imu = bus == 0 ? "chassis" : "cabin";
    for (int kind = 0; kind < 2; ++kind) {
      Message m{imu + (kind == 0 ? "_gyro" : "_accel"),
                kImuBase + 2 * bus + static_cast<std::uint32_t>(kind),
                bus,
                0.01,
                Direction::kFromMachine,
                6,
                false,
                true,
                {}};
      const char* axes[3] = {"x", "y", "z"};
      const Quantity quantity = bus == 0
                                    ? (kind == 0 ? Quantity::kChassisGyro : Quantity::kChassisAccel)
                                    : (kind == 0 ? Quantity::kCabinGyro : Quantity::kCabinAccel);
      m.kind = MessageKind::kImu;
      for (int a = 0; a < 3; ++a)
        m.signals.push_back(int16Signal(m.name + "." + axes[a], quantity, -1, a, 2 * a,
                                        kind == 0 ? 2.0 : 40.0, kind == 0 ? "rad/s" : "m/s²"));
      messages_.push_back(m);
    }
    // Controller sync (the tick), machine state and the ECU heartbeat, per bus.
    messages_.push_back({"sync_" + std::to_string(bus),
                         kSyncId,
                         bus,
                         0.01,
                         Direction::kToMachine,
                         2,
                         false,
                         true,
                         {plainSignal("sync.tick", Quantity::kSyncTick, 0, 2, "count")},
                         MessageKind::kSync});
    messages_.push_back(
        {"machine_state_" + std::to_string(bus),
         kStateBase + static_cast<std::uint32_t>(bus),
         bus,
         0.1,
         Direction::kFromMachine,
         2,
         false,
         false,
         {plainSignal("state", Quantity::kMachineState, 0, 1, "0 ok, 1 degraded, 2 safe stop"),
          plainSignal("faults", Quantity::kFaultBits, 1, 1, "bits")},
         MessageKind::kMachineState});
    messages_.push_back({"heartbeat_ecu_" + std::to_string(bus),
                         kHeartbeatBase + 0x10 + static_cast<std::uint32_t>(bus),
                         bus,
                         0.1,
                         Direction::kFromMachine,
                         1,
                         false,
                         false,
                         {plainSignal("nmt_state", Quantity::kNmtState, 0, 1, "CiA 301")},
                         MessageKind::kEcuHeartbeat});
    messages_.push_back({"heartbeat_controller_" + std::to_string(bus),
                         kHeartbeatBase + 0x01,
                         bus,
                         0.1,
                         Direction::kToMachine,
                         1,
                         false,
                         false,
                         {plainSignal("nmt_state", Quantity::kNmtState, 0, 1, "CiA 301")},
                         MessageKind::kControllerHeartbeat});
  }
  // RTK-GNSS, per antenna: x, y in one frame, z and the fix status in the next (mm, 32 bit).
  for (int a = 0; a < 2; ++a) {
    const std::string n = "gnss" + std::to_string(a);
    messages_.push_back({n + "_xy",
                         kGnssBase + 2 * static_cast<std::uint32_t>(a),
                         1,
                         0.1,
                         Direction::kFromMachine,
                         8,
                         false,
                         false,
                         {{n + ".x", Quantity::kGnssPosition, a, 0, 0, 4, 1e-3, 0.0, "m"},
                          {n + ".y", Quantity::kGnssPosition, a, 1, 4, 4, 1e-3, 0.0, "m"}},
                         MessageKind::kGnss,
                         a});
    messages_.push_back({n + "_z",
                         kGnssBase + 2 * static_cast<std::uint32_t>(a) + 1,
                         1,
                         0.1,
                         Direction::kFromMachine,
                         5,
                         false,
                         false,
                         {{n + ".z", Quantity::kGnssPosition, a, 2, 0, 4, 1e-3, 0.0, "m"},
                          {n + ".fix", Quantity::kGnssFix, a, -1, 4, 1, 1.0, 0.0, "0 none, 1 RTK"}},
                         MessageKind::kGnss,
                         a});
  }
  // The operator's e-stop (on both buses), protected like a command.
  for (int bus = 0; bus < 2; ++bus)
    messages_.push_back({"estop_" + std::to_string(bus),
                         kEstopId,
                         bus,
                         0.02,
                         Direction::kFromMachine,
                         8,
                         true,
                         false,
                         {plainSignal("estop.pressed", Quantity::kEstopPressed, 0, 1, "0/1")},
                         MessageKind::kEstop});
}

const Message* MessageSet::find(std::uint32_t id) const {
  for (const Message& m : messages_)
    if (m.id == id) return &m;
  return nullptr;
}

std::string MessageSet::markdownTable() const {
  std::ostringstream os;
  os << "| id | message | bus | period | direction | bytes | layout (little-endian, signed; value "
        "= raw · scale) |\n";
  os << "|---|---|---|---|---|---|---|\n";
  for (const Message& m : messages_) {
    char id[16];
    std::snprintf(id, sizeof id, "0x%03X", m.id);
    os << "| " << id << " | " << m.name << " | " << m.bus << " | "
       << (m.rate_scaled ? "every tick"
                         : std::to_string(static_cast<int>(std::lround(m.period_s * 1000))) + " ms")
       << " | "
       << (m.direction == Direction::kToMachine ? "controller → machine" : "machine → controller")
       << " | " << m.length << " | ";
    for (size_t i = 0; i < m.signals.size(); ++i) {
      const Signal& s = m.signals[i];
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s[%d:%d] %s × %.4g %s", i ? "; " : "", s.start_byte,
                    s.start_byte + s.bytes, s.name.c_str(), s.scale, s.unit.c_str());
      os << buf;
    }
    if (m.protected_frame)
      os << "; [6] alive counter (low nibble); [7] CRC-8 (SAE J1850) of id and bytes 0–6";
    os << " |\n";
  }
  return os.str();
}

std::vector<double> busLoad(const MessageSet& set, double control_rate_hz, double bitrate) {
  std::vector<double> load(2, 0.0);
  for (const Message& m : set.messages()) {
    const double rate = m.rate_scaled ? control_rate_hz : 1.0 / m.period_s;
    load[m.bus] += worstCaseBits(m.length, false) * rate / bitrate;
  }
  return load;
}

}  // namespace walkex::can
