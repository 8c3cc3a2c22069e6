// The in-process bus (arbitration, bit times, determinism), candump logs read by can-utils'
// log2asc and python3-can, and the watchdogs on both sides of the bus.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "subprocess.hpp"
#include "walkex/can/can_interface.hpp"
#include "walkex/can/candump_log.hpp"
#include "walkex/can/ecu_emulator.hpp"
#include "walkex/can/fault_injection.hpp"
#include "walkex/can/inprocess_bus.hpp"
#include "walkex/model/load.hpp"

namespace walkex::can {
namespace {

const model::Model& heap() {
  static const model::Model m =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return m;
}

Frame frame(std::uint32_t id, int length, int bus = 0) {
  Frame f;
  f.id = id;
  f.length = static_cast<std::uint8_t>(length);
  f.bus = bus;
  for (int i = 0; i < length; ++i) f.data[i] = static_cast<std::uint8_t>(id + i);
  return f;
}

TEST(InProcessNetwork, LowestIdWinsAndFramesTakeTheirBitTimes) {
  InProcessNetwork net(1e6, 3);
  auto& a = net.endpoint("a");
  auto& b = net.endpoint("b");
  for (std::uint32_t id : {0x300u, 0x100u, 0x200u}) ASSERT_TRUE(a.send(frame(id, 8)));
  net.advanceTo(0.01);
  Frame f;
  std::vector<Frame> got;
  while (b.receive(f, 0.01)) got.push_back(f);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].id, 0x100u);
  EXPECT_EQ(got[1].id, 0x200u);
  EXPECT_EQ(got[2].id, 0x300u);
  double prev = 0.0;
  for (const Frame& g : got) {
    const double dt = g.stamp - prev;
    EXPECT_GE(dt, (47 + 64) / 1e6 - 1e-12);                // no fewer than the unstuffed bits
    EXPECT_LE(dt, worstCaseBits(8, false) / 1e6 + 1e-12);  // no more than the worst case
    prev = g.stamp;
  }
  EXPECT_FALSE(a.receive(f, 0.01));  // a sender does not hear itself
}

TEST(InProcessNetwork, SameSeedSameTimingOtherSeedOther) {
  const auto stamps = [](std::uint64_t seed) {
    InProcessNetwork net(1e6, seed);
    auto& a = net.endpoint("a");
    auto& b = net.endpoint("b");
    for (int k = 0; k < 50; ++k) a.send(frame(0x100 + k % 7, 8));
    net.advanceTo(0.1);
    std::vector<double> s;
    Frame f;
    while (b.receive(f, 0.1)) s.push_back(f.stamp);
    return s;
  };
  EXPECT_EQ(stamps(1), stamps(1));
  EXPECT_NE(stamps(1), stamps(2));
  EXPECT_EQ(stamps(1).size(), 50u);
}

TEST(CandumpLog, CanUtilsAndPythonCanReadOurLogs) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_candump_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto log = dir / "bus.log";
  std::vector<Frame> frames = {frame(0x100, 8, 0), frame(0x7FF, 0, 1), frame(0x001, 3, 0)};
  Frame ext = frame(0x18FEF100, 8, 1);
  ext.extended = true;
  frames.push_back(ext);
  {
    std::ofstream o(log);
    double t = 1700000000.0;
    for (Frame f : frames) {
      f.stamp = (t += 0.01);
      o << candumpLine(f) << "\n";
    }
  }
  // Our own parser reads it back.
  std::ifstream in(log);
  std::string line;
  size_t k = 0;
  for (; std::getline(in, line); ++k) {
    Frame back;
    ASSERT_TRUE(parseCandumpLine(line, back)) << line;
    EXPECT_EQ(back.id, frames[k].id);
    EXPECT_EQ(back.length, frames[k].length);
    EXPECT_EQ(back.data, frames[k].data);
    EXPECT_EQ(back.bus, frames[k].bus);
  }
  EXPECT_EQ(k, frames.size());
  const auto run = [](const std::string& cmd) { return test::shellOutput(cmd); };
  if (std::filesystem::exists("/usr/bin/log2asc")) {
    const std::string asc = run("/usr/bin/log2asc -I " + log.string() + " can0 can1 2>&1");
    EXPECT_NE(asc.find("100"), std::string::npos) << asc;
    EXPECT_NE(asc.find("18FEF100x"), std::string::npos) << asc;  // extended ids end in x in ASC
    EXPECT_NE(asc.find("00 01 02 03 04 05 06 07"), std::string::npos) << asc;  // 0x100's data
  } else {
    ADD_FAILURE() << "log2asc missing: scripts/install-deps installs can-utils";
  }
  if (std::filesystem::exists("/usr/bin/python3")) {
    const std::string py =
        run("/usr/bin/python3 -c \"import can\nfor m in can.CanutilsLogReader('" + log.string() +
            "'): print(hex(m.arbitration_id), m.dlc, m.channel, m.data.hex())\" 2>&1");
    EXPECT_NE(py.find("0x100 8 can0 0001020304050607"), std::string::npos) << py;
    EXPECT_NE(py.find("0x7ff 0 can1"), std::string::npos) << py;
    EXPECT_NE(py.find("0x18fef100 8 can1"), std::string::npos) << py;
  }
  std::filesystem::remove_all(dir);
}

/// A machine that records what it is told and reports a fixed posture with holding pressures.
class FakeMachine final : public interface::RobotInterface {
 public:
  explicit FakeMachine(const model::Model& m) : last_(m), model_(m) {}
  const model::Model& model() const override { return model_; }
  void read(interface::Measurement& out) override {
    out = interface::Measurement(model_);
    for (const model::Joint& j : model_.joints()) {
      const int i = j.index;
      if (j.has_encoder) {
        out.joint_position[i] = 0.1;
        out.joint_velocity[i] = 0.0;
      }
      if (j.mode == model::ActuationMode::kTorque) out.joint_effort[i] = 1000.0 + i;
    }
  }
  void write(const interface::Command& c) override {
    last_ = c;
    history_.push_back({t_, c.value[model_.jointId("TURN")]});
  }
  void advance(double dt) override { t_ += dt; }
  double time() const override { return t_; }
  interface::Command last_;
  std::vector<std::pair<double, double>> history_;  // (time, TURN command)
  double t_ = 0.0;

 private:
  const model::Model& model_;
};

TEST(Watchdogs, CommsCutReachesTheSafeStateWithin50msAndNothingStaleRunsAfter) {
  const model::Model& md = heap();
  const MessageSet set(md);
  std::mt19937 seeds(99);
  int passed = 0;
  for (int trial = 0; trial < 50; ++trial) {
    InProcessNetwork net(1e6, trial + 1);
    auto& cport = net.endpoint("controller");
    auto& eport = net.endpoint("ecu");
    FaultyTransport faulty(cport, FaultOptions{.seed = static_cast<std::uint64_t>(trial + 1)});
    FakeMachine machine(md);
    EcuEmulator ecu(machine, eport, set);
    CanInterface canif(md, faulty, [&](double dt) {
      for (int k = 0; k < static_cast<int>(std::lround(dt / 1e-3)); ++k) {
        net.advanceTo(machine.time());
        ecu.poll(machine.time());
        machine.advance(1e-3);
      }
      net.advanceTo(machine.time());
    });
    interface::Measurement m(md);
    interface::Command cmd(md);
    const int turn = md.jointId("TURN");
    const double cut_at = 1.0 + 0.5 * std::uniform_real_distribution<double>(0, 1)(seeds);
    double cut_time = -1, safe_time = -1, recovered = -1;
    bool stale_after = false, resumed = false;
    for (int k = 0; k < 300; ++k) {
      const double t = canif.time();
      canif.read(m);
      const bool out = t >= cut_at && t < cut_at + 0.5;
      if (out && cut_time < 0) cut_time = t;
      faulty.setOutage(out);
      if (!out && cut_time > 0 && recovered < 0) recovered = t;
      cmd.value[turn] =
          out ? 0.777 : (cut_time > 0 ? 0.111 : 0.333);  // 0.777: only ever sent in the outage
      canif.write(cmd);
      canif.advance(0.01);
      if (cut_time > 0 && safe_time < 0 && ecu.state() == EcuState::kSafeStop)
        safe_time = machine.time();
    }
    for (const auto& [t, v] : machine.history_) {
      if (std::abs(v - 0.777) < 1e-3) stale_after = true;
      if (recovered > 0 && t > recovered && std::abs(v - 0.111) < 1e-3) resumed = true;
    }
    // Safe within 50 ms of the last command that got through (sent just before the cut).
    const bool in_time = safe_time > 0 && safe_time - cut_time <= 0.05 + 0.002;
    EXPECT_TRUE(in_time) << "trial " << trial << ": cut " << cut_time << ", safe " << safe_time;
    EXPECT_FALSE(stale_after) << "trial " << trial
                              << ": a command sent during the outage was executed";
    EXPECT_TRUE(resumed) << "trial " << trial << ": never re-armed";
    passed += in_time && !stale_after && resumed;
  }
  EXPECT_EQ(passed, 50);
  RecordProperty("trials_passed", passed);
}

TEST(Watchdogs, SafeStateHoldsTorqueJointsAndStopsTheRest) {
  const model::Model& md = heap();
  const MessageSet set(md);
  InProcessNetwork net(1e6, 1);
  auto& eport = net.endpoint("ecu");
  net.endpoint("nobody");
  FakeMachine machine(md);
  EcuEmulator ecu(machine, eport, set);
  for (int k = 0; k < 100; ++k) {  // never armed, never commanded
    ecu.poll(machine.time());
    machine.advance(1e-3);
  }
  EXPECT_EQ(ecu.state(), EcuState::kSafeStop);
  for (const model::Joint& j : md.joints()) {
    const double v = machine.last_.value[j.index];
    if (j.mode == model::ActuationMode::kTorque)
      EXPECT_NEAR(v, 1000.0 + (j.index), 1e-6)
          << j.name;  // holds what the cylinders press: never 0
    else
      EXPECT_EQ(v, 0.0) << j.name;  // valves neutral, wheels braked
  }
}

TEST(Watchdogs, ControllerSideDegradesAfter3AndStopsAfter5MissedCycles) {
  const model::Model& md = heap();
  InProcessNetwork net(1e6, 1);
  auto& cport = net.endpoint("controller");
  double t = 0.0;
  CanInterface canif(md, cport, [&](double dt) { net.advanceTo(t += dt); });
  interface::Measurement m(md);
  interface::Command cmd(md);
  cmd.value[md.jointId("TURN")] = 0.5;
  std::vector<LinkState> states;
  for (int k = 0; k < 7; ++k) {  // no machine answers: every cycle misses its feedback
    canif.read(m);
    canif.write(cmd);
    states.push_back(canif.link());
    canif.advance(0.01);
  }
  EXPECT_EQ(states[1], LinkState::kNormal);    // 2 missed
  EXPECT_EQ(states[2], LinkState::kDegraded);  // 3 missed
  EXPECT_EQ(states[3], LinkState::kDegraded);
  EXPECT_EQ(states[4], LinkState::kSafeStop);  // 5 missed
  EXPECT_EQ(states[6], LinkState::kSafeStop);
}

}  // namespace
}  // namespace walkex::can

namespace walkex::can {
namespace {

TEST(Watchdogs, BusOffAndTheOperatorsEstopStopTheController) {
  const model::Model& md = heap();
  const MessageSet set(md);
  InProcessNetwork net(1e6, 1);
  auto& cport = net.endpoint("controller");
  auto& panel = net.endpoint("operator panel");
  double t = 0.0;
  CanInterface canif(md, cport, [&](double dt) { net.advanceTo(t += dt); });
  interface::Measurement m(md);
  interface::Command cmd(md);
  canif.read(m);
  canif.write(cmd);
  EXPECT_EQ(canif.link(), LinkState::kNormal);
  // The operator presses the e-stop: a protected frame with a valid CRC.
  Frame e;
  e.id = MessageSet::kEstopId;
  e.length = 8;
  e.data[0] = 1;
  e.bus = 0;
  seal(e, 1);
  panel.send(e);
  canif.advance(0.01);
  canif.read(m);
  canif.write(cmd);
  EXPECT_TRUE(canif.estopPressed());
  EXPECT_EQ(canif.link(), LinkState::kSafeStop);
  // A forged e-stop release with a bad CRC does not count.
  Frame forged = e;
  forged.data[0] = 0;
  panel.send(forged);
  canif.advance(0.01);
  canif.read(m);
  EXPECT_TRUE(canif.estopPressed());
  // Bus-off: safe stop whatever else happens.
  InProcessNetwork net2(1e6, 2);
  auto& c2 = net2.endpoint("controller");
  double t2 = 0.0;
  CanInterface canif2(md, c2, [&](double dt) { net2.advanceTo(t2 += dt); });
  net2.setBusOff(1, true);
  canif2.read(m);
  canif2.write(cmd);
  EXPECT_EQ(canif2.link(), LinkState::kSafeStop);
}

TEST(FaultyTransport, LossBurstsDuplicatesCorruptionAndBabbling) {
  const auto sendMany = [](FaultOptions o, int n, std::vector<Frame>& got, bool babble = false) {
    InProcessNetwork net(1e6, 1);
    auto& a = net.endpoint("a");
    auto& b = net.endpoint("b");
    FaultyTransport f(a, o);
    if (babble) f.setBabbling(true, 0x002, 5);
    double t = 0.0;
    for (int k = 0; k < n; ++k) {
      Frame fr;
      fr.id = 0x200;
      fr.length = 8;
      fr.data[0] = static_cast<std::uint8_t>(k);
      fr.data[1] = static_cast<std::uint8_t>(k >> 8);
      f.send(fr);
      net.advanceTo(t += 0.01);
      f.pump();
    }
    net.advanceTo(t + 1.0);
    got.clear();
    Frame g;
    while (b.receive(g, t)) got.push_back(g);
    return f.dropped();
  };
  std::vector<Frame> got;
  FaultOptions lossy;
  lossy.loss = 0.2;
  const int dropped = sendMany(lossy, 2000, got);
  EXPECT_NEAR(dropped / 2000.0, 0.2, 0.03);
  EXPECT_EQ(static_cast<int>(got.size()), 2000 - dropped);
  FaultOptions bursty;
  bursty.burst_enter = 0.02;
  bursty.burst_exit = 0.2;
  sendMany(bursty, 2000, got);
  int longest = 0, run = 0, prev = -1;  // bursty loss loses runs of consecutive frames
  for (const Frame& g : got) {
    const int k = g.data[0] | (g.data[1] << 8);
    run = k - prev - 1;
    longest = std::max(longest, run);
    prev = k;
  }
  EXPECT_GE(longest, 5);
  FaultOptions dup;
  dup.duplicate = 0.5;
  sendMany(dup, 1000, got);
  EXPECT_NEAR(got.size() / 1000.0, 1.5, 0.06);
  FaultOptions corrupt;
  corrupt.corrupt = 1.0;
  sendMany(corrupt, 100, got);
  int changed = 0;
  for (const Frame& g : got)
    changed += (g.data[0] | (g.data[1] << 8)) >= 100 || g.data[2] || g.data[3] || g.data[4] ||
               g.data[5] || g.data[6] || g.data[7];
  EXPECT_GT(changed, 10);  // a flipped bit somewhere in every frame (in bytes 2–7 most of the time)
  {                        // a bus-off episode: refused on that bus, and the state says so
    InProcessNetwork net(1e6, 1);
    auto& a = net.endpoint("a");
    FaultyTransport f(a, FaultOptions{});
    f.setBusOff(1, true);
    Frame fr;
    fr.bus = 1;
    EXPECT_FALSE(f.send(fr));
    EXPECT_EQ(f.state(1), BusState::kBusOff);
    fr.bus = 0;
    EXPECT_TRUE(f.send(fr));
    f.setBusOff(1, false);
    EXPECT_EQ(f.state(1), BusState::kErrorActive);
  }
  sendMany(FaultOptions{}, 100, got, true);
  int babble = 0;
  for (const Frame& g : got) babble += g.id == 0x002;
  EXPECT_GT(babble, 400);  // the babbler floods its high-priority id
}

TEST(CandumpLog, IdsTimesAndDataAreReadStrictlyAndRemoteAndErrorFramesAreFrames) {
  Frame f;
  std::string why;
  ASSERT_TRUE(parseCandumpLine("(1700000000.010000) can1 123#0102", f, &why)) << why;
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_EQ(f.bus, 1);
  EXPECT_EQ(f.length, 2);
  EXPECT_FALSE(f.remote || f.error || f.extended);
  // Refused, each saying why: what strtoul or sscanf alone took for an id, a time, a bus.
  const std::pair<const char*, const char*> refused[] = {
      {"(0.0) can0 +01#00", "id: expected hex digits"},  // read as the e-stop's 0x001 before
      {"(0.0) can0 -01#00", "id: expected hex digits"},  // 0xFFFFFFFF before
      {"(0.0) can0 800#00", "beyond 11 bits"},
      {"(0.0) can0 7FFFFFFF#00", "beyond 29 bits"},
      {"(nan) can0 123#00", "timestamp"},
      {"(inf) can0 123#00", "timestamp"},
      {"(-1.5) can0 123#00", "timestamp"},
      {"(0.0) can99999999999 123#00", "bus number"},
      {"(0.0) can0 123#0G", "hex pairs"},
      {"(0.0) can0 123#010203040506070809", "hex pairs"},
      {"(0.0) can0 123##1AB", "CAN FD"},
      {"(0.0) can0 123#R9", "remote frame"},
      {"(0.0) can0 123#00 junk", "expected '(stamp) iface ID#DATA'"},
  };
  for (const auto& [line, reason] : refused) {
    EXPECT_FALSE(parseCandumpLine(line, f, &why)) << line;
    EXPECT_NE(why.find(reason), std::string::npos) << line << ": " << why;
  }
  // A remote request, with and without a DLC, and an error frame (CAN_ERR_FLAG | CAN_ERR_BUSOFF).
  ASSERT_TRUE(parseCandumpLine("(1.0) can0 123#R", f, &why)) << why;
  EXPECT_TRUE(f.remote);
  EXPECT_EQ(f.length, 0);
  ASSERT_TRUE(parseCandumpLine("(1.0) can0 123#R4", f, &why)) << why;
  EXPECT_EQ(f.length, 4);
  ASSERT_TRUE(parseCandumpLine("(1.0) can0 20000040#0000000000000000", f, &why)) << why;
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, 0x40u);
}

}  // namespace
}  // namespace walkex::can
