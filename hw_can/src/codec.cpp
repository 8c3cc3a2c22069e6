#include "walkex/can/codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "walkex/can/crc8.hpp"

namespace walkex::can {
namespace {

std::int64_t limitOf(int bytes) { return (std::int64_t{1} << (8 * bytes - 1)) - 1; }

/// Where in a measurement a signal's value lives (const or not with `M`); nullptr for a signal
/// that is not a measured value (state, heartbeat, e-stop, the GNSS fix flag).
template <class M>
auto measurementField(M& m, const Signal& s) -> decltype(&m.joint_position[0]) {
  const auto axis = [&](auto& v) { return &v[s.axis]; };
  switch (s.quantity) {
    case Quantity::kJointPosition:
      return &m.joint_position[s.index];
    case Quantity::kJointVelocity:
      return &m.joint_velocity[s.index];
    case Quantity::kJointEffort:
      return &m.joint_effort[s.index];
    case Quantity::kChassisGyro:
      return axis(m.chassis_imu.angular_velocity);
    case Quantity::kChassisAccel:
      return axis(m.chassis_imu.specific_force);
    case Quantity::kCabinGyro:
      return axis(m.cabin_imu.angular_velocity);
    case Quantity::kCabinAccel:
      return axis(m.cabin_imu.specific_force);
    case Quantity::kGnssPosition:
      return s.index >= 0 && s.index < interface::GnssSample::kMaxAntennas
                 ? axis(m.gnss.position[s.index])
                 : nullptr;
    default:
      return nullptr;
  }
}

}  // namespace

void writeSignal(Frame& f, const Signal& s, double value) {
  const std::int64_t lim = limitOf(s.bytes);
  const double x = std::isfinite(value) ? std::round((value - s.offset) / s.scale) : 0.0;
  const std::int64_t raw =
      static_cast<std::int64_t>(std::clamp(x, -static_cast<double>(lim), static_cast<double>(lim)));
  const std::uint64_t u = static_cast<std::uint64_t>(raw);
  for (int b = 0; b < s.bytes; ++b)
    f.data[s.start_byte + b] = static_cast<std::uint8_t>(u >> (8 * b));
}

double readSignal(const Frame& f, const Signal& s) {
  std::uint64_t u = 0;
  for (int b = 0; b < s.bytes; ++b)
    u |= static_cast<std::uint64_t>(f.data[s.start_byte + b]) << (8 * b);
  const int shift = 64 - 8 * s.bytes;
  const std::int64_t raw = static_cast<std::int64_t>(u << shift) >> shift;  // sign-extend
  return static_cast<double>(raw) * s.scale + s.offset;
}

namespace {
std::uint8_t frameCrc(const Frame& f) {
  std::uint8_t buf[9];
  buf[0] = static_cast<std::uint8_t>(f.id & 0xFF);
  buf[1] = static_cast<std::uint8_t>((f.id >> 8) & 0xFF);
  std::memcpy(buf + 2, f.data.data(), 7);
  return crc8(buf, 9);
}
}  // namespace

void seal(Frame& f, std::uint8_t counter) {
  f.data[6] = static_cast<std::uint8_t>((f.data[6] & 0xF0) | (counter & 0x0F));
  f.data[7] = frameCrc(f);
}

bool crcValid(const Frame& f) { return f.length == 8 && f.data[7] == frameCrc(f); }
std::uint8_t aliveCounter(const Frame& f) { return f.data[6] & 0x0F; }

bool AliveCounterCheck::accept(std::uint8_t counter) {
  counter &= 0x0F;
  if (!synced_) {
    synced_ = true;
    last_ = counter;
    return true;
  }
  const int step = (counter - last_ + 16) % 16;
  if (step < 1 || step > 3) return false;
  last_ = counter;
  return true;
}

void encodeCommand(const MessageSet& set, const interface::Command& cmd, std::uint8_t counter,
                   double stamp, std::vector<Frame>& out) {
  size_t n = 0;
  for (const Message& m : set.messages())
    if (m.kind == MessageKind::kCommand) ++n;
  out.resize(n);
  size_t k = 0;
  for (const Message& m : set.messages()) {
    if (m.kind != MessageKind::kCommand) continue;
    Frame& f = out[k++];
    f = Frame{};
    f.id = m.id;
    f.length = 8;
    f.bus = m.bus;
    f.stamp = stamp;
    for (const Signal& s : m.signals) writeSignal(f, s, cmd.value[s.index]);
    seal(f, counter);
  }
}

bool decodeCommand(const MessageSet& set, const Frame& f, interface::Command& cmd) {
  const Message* m = set.find(f.id);
  if (!m || m->kind != MessageKind::kCommand || !crcValid(f)) return false;
  for (const Signal& s : m->signals) cmd.value[s.index] = readSignal(f, s);
  return true;
}

void encodeFeedback(const MessageSet& set, const interface::Measurement& meas, bool with_gnss,
                    double stamp, std::vector<Frame>& out) {
  out.clear();
  const interface::Measurement& m = meas;
  for (const Message& msg : set.messages()) {
    // The measured values: joints, IMUs, and the GNSS antennas the fix has (the ECUs send their
    // state and heartbeats themselves).
    const MessageKind k = msg.kind;
    if (k != MessageKind::kJointFeedback && k != MessageKind::kJointEffort &&
        k != MessageKind::kImu && k != MessageKind::kGnss)
      continue;
    if (k == MessageKind::kGnss && (!with_gnss || msg.antenna >= m.gnss.antennas)) continue;
    Frame f;
    f.id = msg.id;
    f.length = static_cast<std::uint8_t>(msg.length);
    f.bus = msg.bus;
    f.stamp = stamp;
    for (const Signal& s : msg.signals) {
      const double* field = measurementField(m, s);
      const double v = s.quantity == Quantity::kGnssFix ? (m.gnss.valid ? 1.0 : 0.0)
                       : field != nullptr               ? *field
                                                        : 0.0;
      writeSignal(f, s, v);
    }
    out.push_back(f);
  }
}

const Message* decodeFeedback(const MessageSet& set, const Frame& f, interface::Measurement& m) {
  const Message* msg = set.find(f.id);
  if (!msg || msg->direction != Direction::kFromMachine || msg->protected_frame ||
      f.length < msg->length)
    return nullptr;
  for (const Signal& s : msg->signals) {
    const double v = readSignal(f, s);
    if (s.quantity == Quantity::kGnssFix) {
      m.gnss.valid = v > 0.5;
      m.gnss.antennas = std::max(m.gnss.antennas, s.index + 1);
    } else if (double* field = measurementField(m, s)) {
      *field = v;
      const Quantity q = s.quantity;
      if (q == Quantity::kChassisGyro || q == Quantity::kChassisAccel) m.chassis_imu.valid = true;
      if (q == Quantity::kCabinGyro || q == Quantity::kCabinAccel) m.cabin_imu.valid = true;
    }
  }
  return msg;
}

}  // namespace walkex::can
