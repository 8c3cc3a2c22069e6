// The controller's side of the bus as a RobotInterface: write() encodes the Command into the
// command frames (alive counter, CRC) and sends them with the sync and heartbeat; read() decodes
// whatever feedback arrived and tracks every message's age.
//
// Controller-side watchdog, counted in control cycles without fresh joint feedback: 3 missed →
// degraded (torque joints hold their last good position, velocity commands ramp to zero over
// `ramp_s`), 5 missed, bus-off, `crc_error_limit` CRC errors in a row or the operator's e-stop
// frame → safe stop (the same
// hold, velocities 0, heartbeat in pre-operational). It recovers to normal when fresh feedback
// returns, and re-arms the machine (heartbeat pre-operational → operational) — also whenever an
// ECU's heartbeat says it is in its latched safe state (pre-operational).
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "walkex/can/codec.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/can/transport.hpp"
#include "walkex/interface/robot_interface.hpp"

namespace walkex::can {

enum class LinkState { kNormal, kDegraded, kSafeStop };
const char* toString(LinkState s);

struct CanInterfaceOptions {
  double control_period_s = 0.01;
  int degrade_after = 3, safe_stop_after = 5, crc_error_limit = 3;
  double ramp_s = 0.3;
  double hold_stiffness_per_effort = 2.0;  ///< 1/rad
  double hold_damping_time_s = 0.1;
  /// How old the feedback is when it arrives (the ECUs sample, then send): Measurement::stamp is
  /// the arrival time less this, the sample time the state estimator works at. CAN frames carry
  /// no time of their own; sensors.yaml's joints.latency_s is the machine's figure.
  double sample_age_s = 0.0;
  double gnss_period_s = 0.1;  ///< RTK fix period (sensors.yaml gnss.rate_hz)
};

class CanInterface final : public interface::RobotInterface {
 public:
  /// `advance_world` lets dt pass: steps the simulation (in-process) or waits (real time).
  CanInterface(const model::Model& model, Transport& bus, std::function<void(double)> advance_world,
               CanInterfaceOptions options = {});
  const model::Model& model() const override { return model_; }
  void read(interface::Measurement& out) override;
  void write(const interface::Command& command) override;
  void advance(double dt) override { advance_(dt); }
  double time() const override { return bus_.now(); }

  LinkState link() const { return link_; }
  /// Seconds since each message was last received (∞ before the first), by message index —
  /// heartbeats, machine state and e-stop frames included.
  double age(size_t message) const;
  const MessageSet& messageSet() const { return set_; }
  int missedCycles() const { return missed_; }
  bool estopPressed() const { return estop_; }
  /// The controlled stop: from the next write on, the safe-stop hold (posture held, velocity
  /// joints — wheels, valves — at 0, heartbeat pre-operational) for good.
  void requestSafeStop() { stop_requested_ = true; }
  /// Bits received on a bus so far (worst-case frame bits: the bus load they took).
  double receivedBits(int bus) const { return rx_bits_.at(bus); }
  /// The ECU's last machine-state byte on a bus (EcuState: 0 ok, 1 degraded, 2 safe stop; −1 none
  /// yet).
  int machineState(int bus) const { return machine_state_.at(bus); }

 private:
  const model::Model& model_;
  Transport& bus_;
  std::function<void(double)> advance_;
  CanInterfaceOptions o_;
  MessageSet set_;
  interface::Measurement m_;
  std::vector<double> last_seen_;
  std::vector<size_t> gnss_messages_;  // indices of the GNSS frames in the message set
  double last_gnss_fix_ = -std::numeric_limits<double>::infinity();
  std::vector<Frame> out_;
  std::uint8_t counter_ = 0;
  std::uint16_t tick_ = 0;
  int missed_ = 0, crc_errors_ = 0;
  bool fresh_ = false, estop_ = false, stop_requested_ = false;
  std::array<double, 2> rx_bits_{0.0, 0.0};
  std::array<int, 2> machine_state_{-1, -1};
  LinkState link_ = LinkState::kNormal;
  bool armed_ = false;
  double link_since_ = 0.0, next_beat_ = 0.0;
  interface::Command safe_;
  Eigen::VectorXd last_good_q_, last_tau_;
};

}  // namespace walkex::can
