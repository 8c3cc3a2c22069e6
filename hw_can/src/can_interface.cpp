#include "walkex/can/can_interface.hpp"

#include "walkex/can/ecu_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace walkex::can {

const char* toString(LinkState s) {
  switch (s) {
    case LinkState::kNormal:
      return "normal";
    case LinkState::kDegraded:
      return "degraded";
    case LinkState::kSafeStop:
      return "safe stop";
  }
  return "?";
}

CanInterface::CanInterface(const model::Model& model, Transport& bus,
                           std::function<void(double)> advance_world, CanInterfaceOptions options)
    : model_(model),
      bus_(bus),
      advance_(std::move(advance_world)),
      o_(options),
      set_(model),
      m_(model),
      last_seen_(set_.messages().size(), -std::numeric_limits<double>::infinity()),
      safe_(model) {
  last_good_q_ = Eigen::VectorXd::Zero(model.nJoints());
  last_tau_ = Eigen::VectorXd::Zero(model.nJoints());
  for (size_t k = 0; k < set_.messages().size(); ++k)
    if (set_.messages()[k].kind == MessageKind::kGnss) gnss_messages_.push_back(k);
  m_.gnss.stamp = -std::numeric_limits<double>::infinity();  // no fix until all its frames came
}

double CanInterface::age(size_t message) const { return bus_.now() - last_seen_.at(message); }

void CanInterface::read(interface::Measurement& out) {
  Frame f;
  bool joint_feedback = false;
  while (bus_.receive(f, bus_.now())) {
    if (f.bus >= 0 && f.bus < 2) rx_bits_[f.bus] += worstCaseBits(f.length, f.extended);
    const Message* msg = set_.find(f.id);
    if (!msg) continue;
    const size_t index = static_cast<size_t>(msg - set_.messages().data());
    if ((f.id == MessageSet::kHeartbeatBase + 0x10 || f.id == MessageSet::kHeartbeatBase + 0x11) &&
        f.length >= 1) {
      // An ECU in pre-operational is in its latched safe state: re-arm it once the link is good.
      if (f.data[0] == kNmtPreOperational) armed_ = false;
      last_seen_[index] = f.stamp;
      continue;
    }
    if (f.id == MessageSet::kStateBase || f.id == MessageSet::kStateBase + 1) {
      if (f.length >= 1) machine_state_[f.id - MessageSet::kStateBase] = f.data[0];
      last_seen_[index] = f.stamp;
      continue;
    }
    if (msg->protected_frame &&
        msg->direction == Direction::kFromMachine) {  // the operator's e-stop
      if (!crcValid(f)) {
        ++crc_errors_;
      } else {
        crc_errors_ = 0;
        estop_ = f.data[0] != 0;
        last_seen_[index] = f.stamp;
      }
      continue;
    }
    if (decodeFeedback(set_, f, m_)) {
      last_seen_[index] = f.stamp;
      joint_feedback = joint_feedback || msg->kind == MessageKind::kJointFeedback;
      crc_errors_ = 0;
    }
  }
  m_.stamp = bus_.now() - o_.sample_age_s;
  // A GNSS fix is new once every frame of it (each antenna's x-y and z-status frames) has come,
  // all within half a fix period of each other: a lost or late frame would mix two fixes.
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (size_t k : gnss_messages_) {
    if (set_.messages()[k].antenna >= m_.gnss.antennas) continue;
    first = std::min(first, last_seen_[k]);
    last = std::max(last, last_seen_[k]);
  }
  if (std::isfinite(first) && first > last_gnss_fix_ && last - first < 0.5 * o_.gnss_period_s) {
    m_.gnss.stamp = last;  // the ECU forwards a fix at its next feedback slot: as old as that
    last_gnss_fix_ = last;
  }
  fresh_ = joint_feedback;
  for (const model::Joint& j : model_.joints())
    if (std::isfinite(m_.joint_position[j.index]))
      last_good_q_[j.index] = m_.joint_position[j.index];
  out = m_;
  out.true_q.resize(0);  // a bus carries no ground truth
  out.true_u.resize(0);
}

void CanInterface::write(const interface::Command& command) {
  const double now = bus_.now();
  // The watchdog, once per control cycle (a write is one cycle).
  missed_ = fresh_ ? 0 : missed_ + 1;
  fresh_ = false;
  bool bus_off = false;
  for (int b = 0; b < 2; ++b) bus_off = bus_off || bus_.state(b) == BusState::kBusOff;
  const LinkState before = link_;
  if (missed_ >= o_.safe_stop_after || bus_off || crc_errors_ >= o_.crc_error_limit || estop_ ||
      stop_requested_) {
    link_ = LinkState::kSafeStop;
  } else if (missed_ >= o_.degrade_after) {
    link_ = link_ == LinkState::kSafeStop ? LinkState::kSafeStop : LinkState::kDegraded;
  } else if (missed_ == 0) {
    link_ =
        LinkState::kNormal;  // (an e-stop stays until released, a requested stop for good: above)
  }
  if (link_ != before) link_since_ = now;

  const interface::Command* send = &command;
  if (link_ == LinkState::kNormal) {
    last_tau_ = command.value;
  } else {
    // Torque joints hold their last good position around the last torque; velocities ramp down.
    const double ramp =
        link_ == LinkState::kSafeStop ? 0.0 : std::max(0.0, 1.0 - (now - link_since_) / o_.ramp_s);
    for (const model::Joint& j : model_.joints()) {
      const int i = j.index;
      if (j.mode == model::ActuationMode::kTorque) {
        const double K = o_.hold_stiffness_per_effort * j.limits.effort;
        const double q =
            std::isfinite(m_.joint_position[i]) ? m_.joint_position[i] : last_good_q_[i];
        safe_.value[i] =
            std::clamp(last_tau_[i] + K * (last_good_q_[i] - q), -j.limits.effort, j.limits.effort);
      } else {
        safe_.value[i] = ramp * command.value[i];
      }
    }
    send = &safe_;
  }
  encodeCommand(set_, *send, counter_++, now, out_);
  for (const Frame& f : out_) bus_.send(f);
  for (int b = 0; b < 2; ++b) {
    Frame s;
    s.id = MessageSet::kSyncId;
    s.length = 2;
    s.bus = b;
    s.stamp = now;
    s.data[0] = static_cast<std::uint8_t>(tick_ & 0xFF);
    s.data[1] = static_cast<std::uint8_t>(tick_ >> 8);
    bus_.send(s);
  }
  ++tick_;
  // Heartbeat: pre-operational while not healthy; operational (which re-arms the machine) once
  // the link is normal again. The first beat goes out at once.
  const bool healthy = link_ == LinkState::kNormal;
  if (now + 1e-9 >= next_beat_ || healthy != armed_) {
    next_beat_ = now + 0.1;
    if (healthy && !armed_) {  // a pre-operational beat first, so the machine sees the transition
      Frame pre;
      pre.id = MessageSet::kHeartbeatBase + 0x01;
      pre.length = 1;
      pre.data[0] = kNmtPreOperational;
      for (int b = 0; b < 2; ++b) {
        pre.bus = b;
        bus_.send(pre);
      }
    }
    armed_ = healthy;
    Frame h;
    h.id = MessageSet::kHeartbeatBase + 0x01;
    h.length = 1;
    h.stamp = now;
    h.data[0] = healthy ? kNmtOperational : kNmtPreOperational;
    for (int b = 0; b < 2; ++b) {
      h.bus = b;
      bus_.send(h);
    }
  }
}

}  // namespace walkex::can
