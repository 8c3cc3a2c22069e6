#include "walkex/harness/fault_schedule.hpp"

namespace walkex::harness {

FaultSchedule::FaultSchedule(const model::Model& model, const std::vector<TimedFault>& faults,
                             const std::string& source) {
  for (size_t i = 0; i < faults.size(); ++i) {
    const TimedFault& f = faults[i];
    const std::string at = "faults[" + std::to_string(i) + "].";
    Entry e{f};
    if (f.onJoint()) {
      if (!model.hasJoint(f.on_joint.joint))
        throw ConfigError(
            source, f.line, at + "joint",
            "expected a joint of the machine (walkex model-info), got '" + f.on_joint.joint + "'");
      e.joint = model.jointId(f.on_joint.joint);
      if (f.type == TimedFault::Type::kEncoderOffset && !model.joint(e.joint).has_encoder)
        throw ConfigError(source, f.line, at + "joint", f.on_joint.joint + " has no encoder");
    }
    if (f.type == TimedFault::Type::kSensorDropout) {
      const std::string& s = f.dropout.sensor;
      if (s == "chassis_imu") {
        e.sensor = Sensor::kChassisImu;
      } else if (s == "cabin_imu") {
        e.sensor = Sensor::kCabinImu;
      } else if (s == "gnss") {
        e.sensor = Sensor::kGnss;
      } else if (model.hasJoint(s)) {
        e.joint = model.jointId(s);
      } else {
        throw ConfigError(source, f.line, at + "sensor",
                          "expected a joint, chassis_imu, cabin_imu or gnss, got '" + s + "'");
      }
    }
    entries_.push_back(e);
  }
}

void FaultSchedule::set(const Entry& e, bool on, twin::TwinInterface& twin) {
  const TimedFault& f = e.fault;
  switch (f.type) {
    case TimedFault::Type::kWeakActuator:
      twin.setActuatorStrength(e.joint, on ? f.weak.scale : 1.0);
      break;
    case TimedFault::Type::kStuckActuator:
      twin.setActuatorStuck(e.joint, on);
      break;
    case TimedFault::Type::kExtraLatency:
      twin.setExtraLatency(on ? f.latency.latency_s : 0.0);
      break;
    case TimedFault::Type::kEncoderOffset:
      twin.setEncoderOffset(e.joint, on ? f.encoder.offset : 0.0);
      break;
    case TimedFault::Type::kSensorDropout:
      switch (e.sensor) {
        case Sensor::kJoint:
          twin.setSensorDropout(e.joint, on);
          break;
        case Sensor::kChassisImu:
        case Sensor::kCabinImu:
          twin.setImuDropout(e.sensor == Sensor::kCabinImu, on);
          break;
        case Sensor::kGnss:
          twin.setGnssOutage(on);
          break;
      }
      break;
  }
}

void FaultSchedule::apply(double t, twin::TwinInterface& twin) {
  for (Entry& e : entries_) {
    const TimedFault& f = e.fault;
    // The clock is summed tick by tick: a fault at 3 s starts at the tick meant for 3 s.
    constexpr double kEps = 1e-9;
    const bool on =
        t + kEps >= f.start_s && (!f.duration_s || t + kEps < f.start_s + *f.duration_s);
    if (on == e.active) continue;
    set(e, on, twin);
    e.active = on;
  }
}

}  // namespace walkex::harness
