// HEAP's CAN message set, built from the model so that it cannot disagree with it: per-joint
// commands (torque or velocity by machine.yaml's mode) packed three joints to a frame with an
// alive counter and a CRC-8; joint feedback (position + velocity, two joints to a frame; efforts
// four to a frame); the chassis and cabin IMUs; RTK-GNSS per antenna; machine state; heartbeats;
// e-stop. Fixed point, little-endian, 11-bit ids, two buses (0: legs + wheels, 1: arm + cabin).
// docs/can.md is this table (`walkex can-table` prints it; a test keeps them equal).
#pragma once

#include <string>
#include <vector>

#include "walkex/model/model.hpp"

namespace walkex::can {

enum class Direction { kToMachine, kFromMachine };

/// What a message is for: the codec, the interface and the pre-flight checks go by this, never
/// by its name.
enum class MessageKind {
  kCommand,
  kJointFeedback,
  kJointEffort,
  kImu,
  kGnss,
  kSync,
  kMachineState,
  kEcuHeartbeat,
  kControllerHeartbeat,
  kEstop
};

/// What a signal's value is (as a DBC signal's meaning and its target): the codec maps each to
/// its place in a Command or a Measurement by this and the signal's index and axis.
enum class Quantity {
  kJointCommand,   ///< torque or velocity, in the joint's mode (index: joint)
  kJointPosition,  ///< index: joint
  kJointVelocity,  ///< index: joint
  kJointEffort,    ///< index: joint
  kChassisGyro,    ///< axis: x, y, z
  kChassisAccel,
  kCabinGyro,
  kCabinAccel,
  kGnssPosition,  ///< index: antenna; axis: x, y, z
  kGnssFix,       ///< index: antenna
  kSyncTick,
  kMachineState,
  kFaultBits,
  kNmtState,
  kEstopPressed
};

/// One fixed-point field: raw = round((value − offset) / scale), saturated to its width.
struct Signal {
  std::string name;  ///< e.g. "LF_HFE.torque", "chassis_gyro.x": for people and logs
  Quantity quantity = Quantity::kJointCommand;
  int index = -1;  ///< the joint (model joint index) or the antenna it belongs to, or −1
  int axis = -1;   ///< 0, 1, 2 for a vector's x, y, z, or −1
  int start_byte = 0;
  int bytes = 2;       ///< 1, 2 or 4; signed
  double scale = 1.0;  ///< unit per LSB
  double offset = 0.0;
  std::string unit;
};

struct Message {
  std::string name;
  std::uint32_t id = 0;
  int bus = 0;
  double period_s = 0.01;  ///< at the nominal 100 Hz control rate (scaled with the rate)
  Direction direction = Direction::kToMachine;
  int length = 8;
  bool protected_frame = false;  ///< byte 6 low nibble: alive counter, byte 7: CRC-8
  bool rate_scaled = true;       ///< sent every control tick (else at its own fixed period)
  std::vector<Signal> signals;
  MessageKind kind = MessageKind::kCommand;
  int antenna = -1;  ///< a GNSS message's antenna
};

class MessageSet {
 public:
  static constexpr int kJointsPerCommand = 3, kJointsPerFeedback = 2, kJointsPerEffort = 4;
  static constexpr std::uint32_t kEstopId = 0x001, kSyncId = 0x080, kCommandBase = 0x100,
                                 kFeedbackBase = 0x200, kEffortBase = 0x280, kImuBase = 0x300,
                                 kGnssBase = 0x310, kStateBase = 0x400, kHeartbeatBase = 0x700;

  explicit MessageSet(const model::Model& model);
  const std::vector<Message>& messages() const { return messages_; }
  const Message* find(std::uint32_t id) const;
  /// The bus a joint's frames travel on (legs and wheels 0; TURN and the arm 1).
  int busOf(int joint) const { return joint_bus_[joint]; }
  /// Markdown table: id, name, bus, period, direction, length, layout (signals with scaling).
  std::string markdownTable() const;

 private:
  std::vector<Message> messages_;
  std::vector<int> joint_bus_;
};

/// Worst-case load of each bus at a control rate and bitrate (fraction of the bitrate).
std::vector<double> busLoad(const MessageSet& set, double control_rate_hz, double bitrate);

}  // namespace walkex::can
