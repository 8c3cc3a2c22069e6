// The message set and its codec: CRC check value, every signal's round trip over its full range
// with saturation at the edges, CRC and alive-counter rejection, whole-command and feedback round
// trips on HEAP, worst-case bus load, and docs/can.md as the table the code makes.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "walkex/can/codec.hpp"
#include "walkex/can/crc8.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/model/load.hpp"

namespace walkex::can {
namespace {

const model::Model& heap() {
  static const model::Model m =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return m;
}

TEST(Crc8, SaeJ1850CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc8(reinterpret_cast<const std::uint8_t*>(s), 9), 0x4B);
}

TEST(MessageSet, EverySignalRoundTripsOverItsRangeAndSaturatesAtTheEdges) {
  const MessageSet set(heap());
  std::mt19937 rng(1);
  int signals = 0;
  for (const Message& m : set.messages()) {
    for (const Signal& s : m.signals) {
      ++signals;
      const double top = static_cast<double>((std::int64_t{1} << (8 * s.bytes - 1)) - 1) * s.scale;
      std::uniform_real_distribution<double> u(-top, top);
      for (double v : {-top, -0.5 * top, 0.0, s.scale, 0.999 * top, top, u(rng), u(rng)}) {
        Frame f;
        writeSignal(f, s, v);
        EXPECT_NEAR(readSignal(f, s), v, 0.5 * s.scale * (1.0 + 1e-9))
            << s.name << " " << v;  // half an LSB
      }
      Frame f;
      writeSignal(f, s, 3.0 * top);
      EXPECT_NEAR(readSignal(f, s), top, 1e-9 * top) << s.name;  // saturates, never wraps
      writeSignal(f, s, -3.0 * top);
      EXPECT_NEAR(readSignal(f, s), -top, 1e-9 * top) << s.name;
      EXPECT_LE(s.start_byte + s.bytes, m.length) << m.name;
    }
  }
  EXPECT_GT(signals, 60);
}

TEST(MessageSet, EveryJointIsCommandedInItsModeAndWheelsSendNoFeedback) {
  const model::Model& md = heap();
  const MessageSet set(md);
  std::vector<int> commanded(md.nJoints(), 0), fed_back(md.nJoints(), 0);
  for (const Message& m : set.messages())
    for (const Signal& s : m.signals) {
      if (s.quantity != Quantity::kJointCommand && s.quantity != Quantity::kJointPosition) continue;
      const model::Joint& j = md.joint(s.index);
      if (s.quantity == Quantity::kJointCommand) {
        ++commanded[s.index];
        EXPECT_TRUE(
            s.name.ends_with(j.mode == model::ActuationMode::kTorque ? ".torque" : ".velocity"))
            << s.name;
        EXPECT_TRUE(m.protected_frame);
      } else {
        ++fed_back[s.index];
      }
    }
  for (const model::Joint& j : md.joints()) {
    EXPECT_EQ(commanded[j.index], 1) << j.name;
    EXPECT_EQ(fed_back[j.index], j.has_encoder ? 1 : 0) << j.name;
  }
}

// The codec maps a signal by its quantity and target, as a DBC signal's meaning: each signal
// must name one that exists.
TEST(MessageSet, EverySignalNamesItsQuantityAndItsTarget) {
  const model::Model& md = heap();
  const MessageSet set(md);
  for (const Message& m : set.messages())
    for (const Signal& s : m.signals) {
      switch (s.quantity) {
        case Quantity::kJointCommand:
        case Quantity::kJointPosition:
        case Quantity::kJointVelocity:
        case Quantity::kJointEffort:
          ASSERT_GE(s.index, 0) << s.name;
          ASSERT_LT(s.index, md.nJoints()) << s.name;
          EXPECT_TRUE(s.name.starts_with(md.joint(s.index).name + ".")) << s.name;
          EXPECT_EQ(s.axis, -1) << s.name;
          break;
        case Quantity::kChassisGyro:
        case Quantity::kChassisAccel:
        case Quantity::kCabinGyro:
        case Quantity::kCabinAccel:
          EXPECT_EQ(m.kind, MessageKind::kImu) << s.name;
          ASSERT_GE(s.axis, 0) << s.name;
          ASSERT_LE(s.axis, 2) << s.name;
          EXPECT_EQ(s.name.back(), "xyz"[s.axis]) << s.name;
          break;
        case Quantity::kGnssPosition:
        case Quantity::kGnssFix:
          EXPECT_EQ(m.kind, MessageKind::kGnss) << s.name;
          EXPECT_EQ(s.index, m.antenna) << s.name;
          ASSERT_GE(s.index, 0) << s.name;
          ASSERT_LT(s.index, interface::GnssSample::kMaxAntennas) << s.name;
          EXPECT_EQ(s.quantity == Quantity::kGnssFix, s.axis < 0) << s.name;
          break;
        default:
          EXPECT_EQ(s.index, -1) << s.name;
      }
      EXPECT_EQ(s.quantity == Quantity::kJointCommand, m.kind == MessageKind::kCommand) << s.name;
    }
}

TEST(Codec, CrcAndAliveCounterReject) {
  const MessageSet set(heap());
  interface::Command cmd(heap());
  std::vector<Frame> frames;
  encodeCommand(set, cmd, 5, 0.0, frames);
  ASSERT_FALSE(frames.empty());
  for (const Frame& good : frames) {
    EXPECT_TRUE(crcValid(good));
    for (int byte = 0; byte < 8; ++byte)
      for (int bit = 0; bit < 8; ++bit) {
        Frame bad = good;
        bad.data[byte] ^= static_cast<std::uint8_t>(1u << bit);
        EXPECT_FALSE(crcValid(bad)) << byte << ":" << bit;  // every single-bit error caught
        interface::Command out(heap());
        EXPECT_FALSE(decodeCommand(set, bad, out));
      }
    Frame wrong_id = good;
    wrong_id.id ^= 0x1;  // the CRC covers the id: a frame under another id is rejected
    EXPECT_FALSE(crcValid(wrong_id));
  }
  AliveCounterCheck c;
  EXPECT_TRUE(c.accept(5));
  EXPECT_FALSE(c.accept(5));  // repeated: a duplicate
  EXPECT_TRUE(c.accept(6));
  EXPECT_TRUE(c.accept(8));    // one frame lost
  EXPECT_FALSE(c.accept(7));   // older: stale
  EXPECT_TRUE(c.accept(11));   // two lost
  EXPECT_FALSE(c.accept(15));  // three lost: a gap, not a continuation
  EXPECT_TRUE(c.accept(14));   // 11 → 14 wraps fine
  EXPECT_TRUE(c.accept(1));    // 14 → 1 across the wrap (step 3)
}

TEST(Codec, CommandAndFeedbackRoundTripOnHeap) {
  const model::Model& md = heap();
  const MessageSet set(md);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  interface::Command cmd(md), back(md);
  for (const model::Joint& j : md.joints())
    cmd.value[j.index] =
        u(rng) * (j.mode == model::ActuationMode::kTorque ? j.limits.effort : j.limits.velocity);
  std::vector<Frame> frames;
  encodeCommand(set, cmd, 1, 0.0, frames);
  for (const Frame& f : frames) ASSERT_TRUE(decodeCommand(set, f, back));
  for (const model::Joint& j : md.joints()) {
    const double lsb =
        (j.mode == model::ActuationMode::kTorque ? j.limits.effort : j.limits.velocity) / 32767.0;
    EXPECT_NEAR(back.value[j.index], cmd.value[j.index], 0.5 * lsb + 1e-12) << j.name;
  }

  interface::Measurement m(md), got(md);
  for (const model::Joint& j : md.joints()) {
    const int i = j.index;
    if (j.has_encoder) {
      m.joint_position[i] = j.continuous ? u(rng) * 3.0
                                         : 0.5 * (j.limits.lower + j.limits.upper) +
                                               0.4 * u(rng) * (j.limits.upper - j.limits.lower);
      m.joint_velocity[i] = u(rng) * j.limits.velocity;
    }
    if (j.mode == model::ActuationMode::kTorque) m.joint_effort[i] = u(rng) * j.limits.effort;
  }
  m.chassis_imu.angular_velocity = Eigen::Vector3d(0.1, -0.2, 0.05);
  m.chassis_imu.specific_force = Eigen::Vector3d(0.3, -0.1, 9.81);
  m.cabin_imu.angular_velocity = Eigen::Vector3d(-0.01, 0.02, 0.3);
  m.cabin_imu.specific_force = Eigen::Vector3d(0.0, 0.2, 9.7);
  m.gnss.antennas = 2;
  m.gnss.valid = true;
  m.gnss.position[0] = Eigen::Vector3d(123456.789, -98765.432, 432.1);
  m.gnss.position[1] = Eigen::Vector3d(123455.0, -98764.0, 432.0);
  encodeFeedback(set, m, true, 0.0, frames);
  for (const Frame& f : frames) ASSERT_NE(decodeFeedback(set, f, got), nullptr) << f.id;
  for (const model::Joint& j : md.joints()) {
    const int i = j.index;
    if (j.has_encoder) {
      EXPECT_NEAR(got.joint_position[i], m.joint_position[i], 1e-4) << j.name;
      EXPECT_NEAR(got.joint_velocity[i], m.joint_velocity[i], 1e-4 * (1 + j.limits.velocity))
          << j.name;
    } else {
      EXPECT_TRUE(std::isnan(got.joint_position[i])) << j.name;  // nothing was sent
    }
    if (j.mode == model::ActuationMode::kTorque) {
      EXPECT_NEAR(got.joint_effort[i], m.joint_effort[i], 1e-4 * j.limits.effort);
    }
  }
  EXPECT_LT((got.chassis_imu.angular_velocity - m.chassis_imu.angular_velocity).norm(), 1e-4);
  EXPECT_LT((got.cabin_imu.specific_force - m.cabin_imu.specific_force).norm(), 2e-3);
  EXPECT_TRUE(got.gnss.valid);
  EXPECT_EQ(got.gnss.antennas, 2);
  EXPECT_LT((got.gnss.position[0] - m.gnss.position[0]).norm(), 1e-3);
  EXPECT_LT((got.gnss.position[1] - m.gnss.position[1]).norm(), 1e-3);
}

TEST(MessageSet, WorstCaseBusLoadAt100HzIsAtMostHalfOfEachBus) {
  const MessageSet set(heap());
  const std::vector<double> load = busLoad(set, 100.0, 1e6);
  ASSERT_EQ(load.size(), 2u);
  for (double l : load) {
    EXPECT_GT(l, 0.05);
    EXPECT_LE(l, 0.5);
  }
  RecordProperty("bus0_load", std::to_string(load[0]));
  RecordProperty("bus1_load", std::to_string(load[1]));
  // The arithmetic itself: one 8-byte frame at 100 Hz on 1 Mbit/s is 135 bits · 100 / 1e6.
  EXPECT_DOUBLE_EQ(worstCaseBits(8, false) * 100.0 / 1e6, 0.0135);
}

TEST(MessageSet, DocsCanMdHoldsTheTableTheCodeMakes) {
  std::ifstream in(std::string(WALKEX_SOURCE_DIR) + "/docs/can.md");
  ASSERT_TRUE(in) << "docs/can.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find(MessageSet(heap()).markdownTable()), std::string::npos)
      << "docs/can.md is stale: regenerate the table with `walkex can-table`";
}

}  // namespace
}  // namespace walkex::can
