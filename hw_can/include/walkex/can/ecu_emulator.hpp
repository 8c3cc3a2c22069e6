// The machine side of the protocol in front of a RobotInterface (the twin): the ECUs that take
// the command frames, check CRC and alive counters, apply them, and answer with feedback, IMU,
// GNSS, machine state and heartbeats.
//
// Machine-side watchdog: no valid command frame for `timeout_s` (50 ms) → safe state: valves
// neutral (velocity joints 0), wheels braked (0), torque joints hold their position (a PD around
// where they were plus the last torque: never zero torque, the boom would drop). The safe state
// latches: only commands that arrive after the controller re-arms (its heartbeat in NMT state
// operational after one in pre-operational) are executed, so frames queued during an outage are
// never executed after recovery.
#pragma once

#include <cstdint>
#include <vector>

#include "walkex/can/codec.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/can/transport.hpp"
#include "walkex/interface/robot_interface.hpp"

namespace walkex::can {

struct EcuOptions {
  double timeout_s = 0.05;
  double feedback_period_s = 0.01;
  /// Feedback leaves this long into each period: late enough to be fresh, early enough that its
  /// ≈ 2.5 ms of frames are through before the controller's next tick (sent at 5 ms, the
  /// feedback was ≈ 5 ms older and yaw tracking over the bus 60 % worse than direct).
  double feedback_phase_s = 0.0075;
  double gnss_period_s = 0.1;
  double hold_stiffness_per_effort = 2.0;  ///< 1/rad: the hold's K = this · effort limit
  double hold_damping_time_s = 0.1;
};

enum class EcuState : std::uint8_t { kOperational = 0, kDegraded = 1, kSafeStop = 2 };

/// CiA 301 NMT states carried by the heartbeats.
constexpr std::uint8_t kNmtOperational = 0x05, kNmtPreOperational = 0x7F;

class EcuEmulator {
 public:
  EcuEmulator(interface::RobotInterface& machine, Transport& bus, const MessageSet& set,
              EcuOptions options = {});
  /// Takes what arrived, runs the watchdog, sends what is due. Call at the physics rate with
  /// the transport's time.
  void poll(double now);
  /// Where its schedules (feedback, GNSS, heartbeats) start on the transport's clock: the
  /// simulation starts them at 0; a wall-clock transport at its `now()` when the ECU comes up.
  void startAt(double t);
  EcuState state() const { return state_; }
  double lastValidCommand() const { return last_valid_; }
  int rejectedFrames() const { return rejected_; }
  /// Valid command frames that arrived while the safe state was latched (never executed).
  int ignoredWhileLatched() const { return ignored_; }
  /// When the watchdog last tripped (−∞ before), and when the ECU last became operational.
  double safeStateEnteredAt() const { return safe_at_; }
  double operationalSince() const { return operational_at_; }
  /// The last valid command before the watchdog last tripped.
  double lastValidBeforeSafeState() const { return valid_before_safe_; }
  const interface::Command& applied() const { return applied_; }

 private:
  void enterSafeState();
  void applyCommand();

  interface::RobotInterface& machine_;
  Transport& bus_;
  const MessageSet& set_;
  EcuOptions o_;
  interface::Command received_, applied_;
  interface::Measurement m_;
  std::vector<AliveCounterCheck> counters_;  // per message index
  std::vector<Frame> out_;
  EcuState state_ = EcuState::kSafeStop;  // until the controller arms it
  bool armed_ = false, saw_preop_ = true;
  double last_valid_ = -1e9, next_feedback_ = 0.0, next_gnss_ = 0.0, next_beat_ = 0.0;
  Eigen::VectorXd hold_q_, hold_tau_;
  int rejected_ = 0, ignored_ = 0;
  double safe_at_ = -1e9, operational_at_ = -1e9, valid_before_safe_ = -1e9;
};

}  // namespace walkex::can
