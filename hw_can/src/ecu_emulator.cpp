#include "walkex/can/ecu_emulator.hpp"

#include <algorithm>
#include <cmath>

namespace walkex::can {

EcuEmulator::EcuEmulator(interface::RobotInterface& machine, Transport& bus, const MessageSet& set,
                         EcuOptions options)
    : machine_(machine),
      bus_(bus),
      set_(set),
      o_(options),
      received_(machine.model()),
      applied_(machine.model()),
      m_(machine.model()),
      counters_(set.messages().size()) {
  hold_q_ = Eigen::VectorXd::Zero(machine.model().nJoints());
  hold_tau_ = Eigen::VectorXd::Zero(machine.model().nJoints());
  machine_.read(m_);
  enterSafeState();
  next_feedback_ = o_.feedback_phase_s;
}

void EcuEmulator::startAt(double t) {
  next_feedback_ = t + o_.feedback_phase_s;
  next_gnss_ = t;
  next_beat_ = t;
}

void EcuEmulator::enterSafeState() {
  state_ = EcuState::kSafeStop;
  armed_ = false;
  for (int i = 0; i < static_cast<int>(hold_q_.size()); ++i) {
    hold_q_[i] = std::isfinite(m_.joint_position[i]) ? m_.joint_position[i] : 0.0;
    // The hold starts from what the cylinders press now (their pressure sensors).
    hold_tau_[i] = std::isfinite(m_.joint_effort[i]) ? m_.joint_effort[i] : applied_.value[i];
  }
}

void EcuEmulator::applyCommand() {
  const model::Model& model = machine_.model();
  if (state_ == EcuState::kSafeStop) {
    for (const model::Joint& j : model.joints()) {
      const int i = j.index;
      if (j.mode == model::ActuationMode::kTorque) {
        const double K = o_.hold_stiffness_per_effort * j.limits.effort;
        const double q = std::isfinite(m_.joint_position[i]) ? m_.joint_position[i] : hold_q_[i];
        const double v = std::isfinite(m_.joint_velocity[i]) ? m_.joint_velocity[i] : 0.0;
        applied_.value[i] =
            std::clamp(hold_tau_[i] + K * (hold_q_[i] - q) - K * o_.hold_damping_time_s * v,
                       -j.limits.effort, j.limits.effort);
      } else {
        applied_.value[i] = 0.0;  // valves neutral, wheels braked
      }
    }
  } else {
    applied_.value = received_.value;
  }
  machine_.write(applied_);
}

void EcuEmulator::poll(double now) {
  // The machine's sensors are sampled once per feedback period (what the ECUs would forward).
  const bool feedback_due = now + 1e-9 >= next_feedback_;
  if (feedback_due) machine_.read(m_);
  Frame f;
  while (bus_.receive(f, now)) {
    if (f.id == MessageSet::kHeartbeatBase + 0x01 && f.length >= 1) {  // the controller's NMT state
      if (f.data[0] == kNmtPreOperational) saw_preop_ = true;
      if (f.data[0] == kNmtOperational && saw_preop_ && !armed_) {
        armed_ = true;  // re-armed: from here on commands count again
        saw_preop_ = false;
        for (auto& c : counters_) c.reset();
      }
      continue;
    }
    const Message* msg = set_.find(f.id);
    if (!msg || msg->direction != Direction::kToMachine || !msg->protected_frame) continue;
    const size_t k = static_cast<size_t>(msg - set_.messages().data());
    if (!crcValid(f) || !counters_[k].accept(aliveCounter(f))) {
      ++rejected_;
      continue;
    }
    if (!armed_) {  // latched safe state: old or unarmed commands are never executed
      ++ignored_;
      continue;
    }
    if (decodeCommand(set_, f, received_)) {
      last_valid_ = now;
      if (state_ == EcuState::kSafeStop) {
        state_ = EcuState::kOperational;
        operational_at_ = now;
      }
    }
  }
  if (state_ != EcuState::kSafeStop && now - last_valid_ >= o_.timeout_s - 1e-9) {
    enterSafeState();
    safe_at_ = now;
    valid_before_safe_ = last_valid_;
  }
  applyCommand();

  // Feedback, GNSS, state and heartbeats when due.
  if (feedback_due) {
    next_feedback_ += o_.feedback_period_s;
    const bool gnss = now + 1e-9 >= next_gnss_;
    if (gnss) next_gnss_ += o_.gnss_period_s;
    encodeFeedback(set_, m_, gnss && m_.gnss.valid, now, out_);
    for (const Frame& fr : out_) bus_.send(fr);
  }
  if (now + 1e-9 >= next_beat_) {
    next_beat_ += 0.1;
    for (int bus = 0; bus < 2; ++bus) {
      Frame s;
      s.id = MessageSet::kStateBase + static_cast<std::uint32_t>(bus);
      s.length = 2;
      s.bus = bus;
      s.stamp = now;
      s.data[0] = static_cast<std::uint8_t>(state_);
      bus_.send(s);
      Frame h;
      h.id = MessageSet::kHeartbeatBase + 0x10 + static_cast<std::uint32_t>(bus);
      h.length = 1;
      h.bus = bus;
      h.stamp = now;
      h.data[0] = state_ == EcuState::kSafeStop ? kNmtPreOperational : kNmtOperational;
      bus_.send(h);
    }
  }
}

}  // namespace walkex::can
