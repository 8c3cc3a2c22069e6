// The field runner's small parts: the bus spec, the log ring, the absolute deadlines, the stop
// signals, the exit codes, and what `walkex field` says when SocketCAN is not there.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <set>
#include <thread>

#include "cli.hpp"
#include "walkex/can/socketcan.hpp"
#include "walkex/harness/bus_spec.hpp"
#include "walkex/harness/field_command.hpp"
#include "walkex/harness/realtime.hpp"
#include "walkex/harness/spsc_ring.hpp"
#include "walkex/harness/stop_signals.hpp"

namespace walkex::harness {
namespace {

using ::testing::HasSubstr;

using test::runCli;

std::string parseError(const std::string& text) {
  try {
    parseBusSpec(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BusSpec, ParsesUdpAndSocketCan) {
  const BusSpec u = parseBusSpec("udp:127.0.0.1:29000");
  EXPECT_EQ(u.kind, BusSpec::Kind::kUdp);
  EXPECT_EQ(u.address, "127.0.0.1");
  EXPECT_EQ(u.port, 29000);
  const BusSpec one = parseBusSpec("socketcan:can0");
  EXPECT_EQ(one.kind, BusSpec::Kind::kSocketCan);
  EXPECT_EQ(one.interfaces[0], "can0");
  EXPECT_EQ(one.interfaces[1], "can1");
  const BusSpec two = parseBusSpec("socketcan:vcan9,vcan3");
  EXPECT_EQ(two.interfaces[0], "vcan9");
  EXPECT_EQ(two.interfaces[1], "vcan3");
  EXPECT_EQ(parseBusSpec("socketcan:can9").interfaces[1], "can10");
}

TEST(BusSpec, BadSpecsSayWhatWasExpected) {
  EXPECT_THAT(parseError("udp:127.0.0.1"), HasSubstr("missing ADDR or PORT"));
  EXPECT_THAT(parseError("udp:127.0.0.1:x9"), HasSubstr("PORT 'x9' is not a number"));
  EXPECT_THAT(parseError("udp:127.0.0.1:65534"), HasSubstr("1 … 65532"));
  EXPECT_THAT(parseError("tcp:1.2.3.4:5"),
              HasSubstr("expected udp:ADDR:PORT or socketcan:IF0[,IF1]"));
  EXPECT_THAT(parseError("socketcan:"), HasSubstr("expected two interfaces"));
  EXPECT_THAT(parseError("socketcan:can0,"), HasSubstr("empty interface name"));
}

TEST(BusSpec, UdpSidesAreEachOthersPeers) {
  // The controller's bus-0 socket receives what the machine side sends on bus 0, and back.
  const BusSpec spec = parseBusSpec("udp:127.0.0.1:" + std::to_string(37000 + getpid() % 1000 * 4));
  auto controller = openBus(spec, BusSide::kController);
  auto machine = openBus(spec, BusSide::kMachine);
  for (int bus = 0; bus < 2; ++bus) {
    can::Frame f;
    f.id = 0x123 + bus;
    f.length = 1;
    f.data[0] = 0x42;
    f.bus = bus;
    ASSERT_TRUE(machine->send(f));
    can::Frame got;
    ASSERT_TRUE(controller->receive(got, controller->now() + 0.5));
    EXPECT_EQ(got.id, f.id);
    EXPECT_EQ(got.bus, bus);
    ASSERT_TRUE(controller->send(f));
    ASSERT_TRUE(machine->receive(got, machine->now() + 0.5));
    EXPECT_EQ(got.bus, bus);
  }
}

TEST(SpscRing, FifoAndCountsWhatAFullRingDrops) {
  SpscRing<int> ring(3);
  EXPECT_TRUE(ring.push(1));
  EXPECT_TRUE(ring.push(2));
  EXPECT_TRUE(ring.push(3));
  EXPECT_FALSE(ring.push(4));
  EXPECT_EQ(ring.dropped(), 1);
  int v = 0;
  for (int expected : {1, 2, 3}) {
    ASSERT_TRUE(ring.pop(v));
    EXPECT_EQ(v, expected);
  }
  EXPECT_FALSE(ring.pop(v));
  EXPECT_TRUE(ring.push(5));
  ASSERT_TRUE(ring.pop(v));
  EXPECT_EQ(v, 5);
}

TEST(SpscRing, TwoThreadsLoseNothingButWhatIsCountedAndKeepTheOrder) {
  SpscRing<long> ring(64);
  constexpr long kItems = 200000;
  std::thread producer([&] {
    for (long i = 0; i < kItems; ++i) ring.push(i);
  });
  long received = 0, last = -1;
  bool ordered = true;
  const auto drain = [&] {
    long v = 0;
    while (ring.pop(v)) {
      ordered = ordered && v > last;
      last = v;
      ++received;
    }
  };
  while (producer.joinable()) {
    drain();
    if (last == kItems - 1 || received + ring.dropped() == kItems) {
      producer.join();
    }
  }
  drain();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(received + ring.dropped(), kItems);
  EXPECT_GT(received, 0);
}

TEST(PeriodicDeadlines, NeverWakesBeforeItsDeadlineSleepingOrSpinning) {
  for (double spin : {0.0, 0.001}) {
    const double start = monotonicNow() + 0.002;
    const PeriodicDeadlines clock(start, 0.003, spin);
    for (long k = 0; k < 20; ++k) {
      const double late = clock.waitFor(k);
      const double now = monotonicNow();
      EXPECT_GE(now, clock.deadline(k)) << "tick " << k << ", spin " << spin;
      EXPECT_GE(late, 0.0);
      EXPECT_NEAR(clock.deadline(k), start + 0.003 * static_cast<double>(k), 1e-12);
    }
  }
}

TEST(PeriodicDeadlines, ALateTickDoesNotPushTheLaterOnes) {
  const double period = 0.02, start = monotonicNow() + 0.001;
  const PeriodicDeadlines clock(start, period);
  clock.waitFor(0);
  while (monotonicNow() < clock.deadline(2) + 0.001) {  // tick 0 overran two periods
  }
  EXPECT_GE(clock.waitFor(1), period);  // tick 1 is late at once…
  // …and tick 3 comes at its own deadline; a relative sleep would have put it a period and a
  // millisecond later (deadline(4) + 1 ms).
  EXPECT_LT(clock.waitFor(3), period);
}

TEST(StopSignals, SigintAndSigtermAreRecordedNotFatal) {
  installStopSignals();
  clearStopSignal();
  EXPECT_EQ(stopSignal(), 0);
  std::raise(SIGTERM);
  EXPECT_EQ(stopSignal(), SIGTERM);
  std::raise(SIGINT);
  EXPECT_EQ(stopSignal(), SIGTERM);  // the first one counts
  clearStopSignal();
  std::raise(SIGINT);
  EXPECT_EQ(stopSignal(), SIGINT);
  clearStopSignal();
}

TEST(FieldExit, EachStopReasonHasItsOwnCode) {
  std::set<int> codes;
  for (StopReason r : {StopReason::kPlanEnd, StopReason::kOperatorStop, StopReason::kEstop,
                       StopReason::kEstimatorFailure, StopReason::kWatchdog})
    codes.insert(fieldExitCode(r));
  EXPECT_EQ(codes.size(), 5u);
  EXPECT_EQ(fieldExitCode(StopReason::kPlanEnd), 0);
  EXPECT_EQ(fieldExitCode(StopReason::kOperatorStop), kFieldOperatorStop);
  EXPECT_EQ(codes.count(kFieldNoGo) + codes.count(kFieldDeclined) + codes.count(kFieldError), 0u);
}

TEST(FieldCli, SocketCanWithoutAfCanIsAOneLineError) {
  std::string why;
  if (can::socketCanAvailable(&why))
    GTEST_SKIP() << "this kernel has AF_CAN: the refusal is not reachable here";
  const auto [code, out] = runCli("field --bus socketcan:can0 --maneuver stand_flat --yes --out " +
                                  ::testing::TempDir() + "/walkex_field_socketcan");
  EXPECT_EQ(code, 1);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_THAT(out, HasSubstr("SocketCAN unavailable"));
}

TEST(FieldCli, PlanAndManeuverTogetherAreRefused) {
  const auto [code, out] = runCli("field --plan /tmp --maneuver stand_flat");
  EXPECT_NE(code, 0);
  EXPECT_THAT(out, HasSubstr("excludes"));
}

}  // namespace
}  // namespace walkex::harness
