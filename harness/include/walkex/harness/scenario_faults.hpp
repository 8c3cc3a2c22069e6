// A scenario's `faults:` list: the twin's fault hooks (twin_interface.hpp) at given times. Each
// entry's `type` says which keys it takes; it starts at start_s and lasts duration_s (absent:
// to the end of the run), and is undone when it ends.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "walkex/common/config/field.hpp"

namespace walkex::harness {

struct TimedFault {
  enum class Type { kWeakActuator, kStuckActuator, kExtraLatency, kSensorDropout, kEncoderOffset };
  Type type = Type::kWeakActuator;
  double start_s = 0.0;
  std::optional<double> duration_s;  ///< absent: to the end of the run
  /// weak_actuator, stuck_actuator, encoder_offset: the joint.
  struct OnJoint {
    std::string joint;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(joint).doc("a joint of the machine (walkex model-info)"));
    }
  } on_joint;
  struct Weak {
    double scale = 0.5;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(scale).in(0.0, 1.0).doc("the share of its force it delivers"));
    }
  } weak;
  struct Latency {
    double latency_s = 0.05;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(latency_s).in(0.0, 0.2).doc("added to every sensor's"));
    }
  } latency;
  struct Dropout {
    std::string sensor;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(sensor).doc(
          "a joint (its encoder and pressures), chassis_imu, cabin_imu, gnss"));
    }
  } dropout;
  struct Offset {
    double offset = 0.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(offset).in(-1.0, 1.0).units("rad or m").doc("what the encoder reads more"));
    }
  } encoder;
  int line = 0;

  bool onJoint() const {
    return type == Type::kWeakActuator || type == Type::kStuckActuator ||
           type == Type::kEncoderOffset;
  }
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(type));
    a(WALKEX_FIELD(start_s).in(0.0, 1e6).optional().doc("when it begins (run time)"));
    a(WALKEX_FIELD(duration_s).above(0.0, 1e6).optional().doc("absent: to the end of the run"));
    a.inlined(onJoint(), "type: weak_actuator, stuck_actuator, encoder_offset", on_joint);
    a.inlined(type == Type::kWeakActuator, "type: weak_actuator", weak);
    a.inlined(type == Type::kExtraLatency, "type: extra_latency", latency);
    a.inlined(type == Type::kSensorDropout, "type: sensor_dropout", dropout);
    a.inlined(type == Type::kEncoderOffset, "type: encoder_offset", encoder);
  }
};

}  // namespace walkex::harness

namespace walkex::config {

template <>
struct EnumWords<harness::TimedFault::Type> {
  using T = harness::TimedFault::Type;
  static constexpr std::pair<T, const char*> kWords[] = {{T::kWeakActuator, "weak_actuator"},
                                                         {T::kStuckActuator, "stuck_actuator"},
                                                         {T::kExtraLatency, "extra_latency"},
                                                         {T::kSensorDropout, "sensor_dropout"},
                                                         {T::kEncoderOffset, "encoder_offset"}};
};

}  // namespace walkex::config
