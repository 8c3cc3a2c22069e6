#include "walkex/can/codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "walkex/can/crc8.hpp"

namespace walkex::can {
namespace {

std::int64_t limitOf(int bytes) { return (std::int64_t{1} << (8 * bytes - 1)) - 1; }

/// Which value of the IMU / GNSS samples a signal name stands for (const or not with `M`).
template <class M>
auto measurementField(M& m, const std::string& name)
    -> decltype(&m.chassis_imu.angular_velocity.x()) {
  const auto axis = [&](auto& v) {
    const char c = name.back();
    return c == 'x' ? &v.x() : c == 'y' ? &v.y() : &v.z();
  };
  if (name.rfind("chassis_gyro.", 0) == 0) return axis(m.chassis_imu.angular_velocity);
  if (name.rfind("chassis_accel.", 0) == 0) return axis(m.chassis_imu.specific_force);
  if (name.rfind("cabin_gyro.", 0) == 0) return axis(m.cabin_imu.angular_velocity);
  if (name.rfind("cabin_accel.", 0) == 0) return axis(m.cabin_imu.specific_force);
  if (name.rfind("gnss", 0) == 0 && name.size() >= 7 && name[5] == '.' && name[6] != 'f') {
    const int a = name[4] - '0';
    if (a >= 0 && a < interface::GnssSample::kMaxAntennas) return axis(m.gnss.position[a]);
  }
  return nullptr;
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
    if (m.direction == Direction::kToMachine && m.protected_frame) ++n;
  out.resize(n);
  size_t k = 0;
  for (const Message& m : set.messages()) {
    if (m.direction != Direction::kToMachine || !m.protected_frame) continue;
    Frame& f = out[k++];
    f = Frame{};
    f.id = m.id;
    f.length = 8;
    f.bus = m.bus;
    f.stamp = stamp;
    for (const Signal& s : m.signals) writeSignal(f, s, cmd.value[s.joint]);
    seal(f, counter);
  }
}

bool decodeCommand(const MessageSet& set, const Frame& f, interface::Command& cmd) {
  const Message* m = set.find(f.id);
  if (!m || m->direction != Direction::kToMachine || !m->protected_frame || m->signals.empty() ||
      m->signals.front().joint < 0 || !crcValid(f))
    return false;
  for (const Signal& s : m->signals) cmd.value[s.joint] = readSignal(f, s);
  return true;
}

void encodeFeedback(const MessageSet& set, const interface::Measurement& meas, bool with_gnss,
                    double stamp, std::vector<Frame>& out) {
  out.clear();
  const interface::Measurement& m = meas;
  for (const Message& msg : set.messages()) {
    if (msg.direction != Direction::kFromMachine || msg.protected_frame) continue;
    const bool gnss = msg.name.rfind("gnss", 0) == 0;
    if (gnss && !with_gnss) continue;
    if (msg.name.rfind("machine_state", 0) == 0 || msg.name.rfind("heartbeat", 0) == 0) continue;
    if (gnss && msg.name.back() == 'y' && msg.name[4] - '0' >= m.gnss.antennas) continue;
    if (gnss && msg.name.back() == 'z' && msg.name[4] - '0' >= m.gnss.antennas) continue;
    Frame f;
    f.id = msg.id;
    f.length = static_cast<std::uint8_t>(msg.length);
    f.bus = msg.bus;
    f.stamp = stamp;
    for (const Signal& s : msg.signals) {
      double v = 0.0;
      if (s.joint >= 0) {
        const std::string& n = s.name;
        if (n.ends_with(".position"))
          v = m.joint_position[s.joint];
        else if (n.ends_with(".velocity"))
          v = m.joint_velocity[s.joint];
        else if (n.ends_with(".effort"))
          v = m.joint_effort[s.joint];
      } else if (s.name.ends_with(".fix")) {
        v = m.gnss.valid ? 1.0 : 0.0;
      } else if (const double* field = measurementField(m, s.name)) {
        v = *field;
      }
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
    if (s.joint >= 0) {
      const std::string& n = s.name;
      if (n.ends_with(".position"))
        m.joint_position[s.joint] = v;
      else if (n.ends_with(".velocity"))
        m.joint_velocity[s.joint] = v;
      else if (n.ends_with(".effort"))
        m.joint_effort[s.joint] = v;
    } else if (s.name.ends_with(".fix")) {
      m.gnss.valid = v > 0.5;
      m.gnss.antennas = std::max(m.gnss.antennas, s.name[4] - '0' + 1);
    } else if (double* field = measurementField(m, s.name)) {
      *field = v;
      if (s.name.rfind("chassis", 0) == 0) m.chassis_imu.valid = true;
      if (s.name.rfind("cabin", 0) == 0) m.cabin_imu.valid = true;
    }
  }
  return msg;
}

}  // namespace walkex::can
