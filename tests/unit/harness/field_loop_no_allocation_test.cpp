// The field runner's control loop allocates nothing once it runs: bus read over UDP, state
// estimate, reference sample, whole-body controller, command frames out, the log row and the CAN
// frames into their rings. The machine is the twin behind the ECU emulator on the other end of a
// loopback UDP pair, advanced in wall-clock time between ticks (not counted: it is the machine).
#include <gtest/gtest.h>
#include <unistd.h>

#include "allocation_counter.hpp"
#include "walkex/can/can_interface.hpp"
#include "walkex/can/cannelloni.hpp"
#include "walkex/can/ecu_emulator.hpp"
#include "walkex/control/controller.hpp"
#include "walkex/control/estimation/tsif_estimator.hpp"
#include "walkex/harness/field_loop.hpp"
#include "walkex/harness/frame_tap.hpp"
#include "walkex/harness/realtime.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/standing_start.hpp"
#include "walkex/model/load.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/twin_interface.hpp"

namespace walkex::harness {
namespace {

TEST(FieldLoopNoAllocation, TicksOverUdpAllocateNothing) {
  const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  const model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  const Scenario sc = loadScenario(model::assetPath("scenarios/stand_flat.yaml"));
  const terrain::Terrain terrain =
      terrain::generate(terrain::loadTerrainSpec(sc.terrain_path), sc.seed);
  const StandingStart start = settleStanding(model, terrain);
  twin::TwinOptions options;
  twin::TwinInterface twin(model, machine, terrain, options);
  twin.reset(start.q, Eigen::VectorXd::Zero(model.nu()), &start.efforts);
  const double dt = twin.simulation().timeStep();

  const int port = 36000 + static_cast<int>(getpid() % 1000) * 4;
  can::UdpTransport controller_udp(
      can::UdpEndpoints{"127.0.0.1", {port, port + 2}, {port + 1, port + 3}});
  can::UdpTransport ecu_udp(can::UdpEndpoints{"127.0.0.1", {port + 1, port + 3}, {port, port + 2}});
  const can::MessageSet set(model);
  can::EcuEmulator ecu(twin, ecu_udp, set);
  SpscRing<LogRow> rows(64);
  SpscRing<can::Frame> frames(4096);
  FrameTap tap(controller_udp, frames, true);
  can::CanInterfaceOptions bo;
  bo.sample_age_s = options.sensors.config.joints.latency_s;
  can::CanInterface bus(
      model, tap, [](double) {}, bo);
  control::TsifEstimator tsif(model, options.sensors.config);
  auto controller = control::makeController(
      "wbc", model, control::loadControllerConfig(control::defaultControllerPath()));
  const interface::Reference reference = scriptedReference(model, sc, start.q);
  FieldLoop loop(model, bus, tsif, *controller, reference, rows);

  const double t0 = monotonicNow() + 0.01;
  ecu.startAt(t0);
  const PeriodicDeadlines physics(t0, dt);
  LogRow row;
  can::Frame frame;
  int counted = 0, went_operational = 0;
  long allocations = 0;
  interface::Measurement listened(model);
  const std::array<bool, interface::kLegs> stance{true, true, true, true};
  for (long k = 0; k < 400; ++k) {
    for (long s = 0; s < 10; ++s) {  // the machine: 10 ms of physics, paced
      physics.waitFor(10 * k + s);
      ecu.poll(ecu_udp.now());
      twin.advance(dt);
    }
    while (rows.pop(row)) {
    }
    while (frames.pop(frame)) {
    }
    if (k < 100) {  // the runner's pre-flight: listen, align the estimator, send nothing
      bus.read(listened);
      tsif.update(listened, stance, bus.time());
      continue;
    }
    const bool check = k >= 250;  // the ECUs armed, every buffer warm
    const long before = test::allocationCount();
    const StopReason r = loop.tick(0.01 * static_cast<double>(k), bus.time(), 0.0, false);
    if (check) allocations += test::allocationCount() - before;
    ASSERT_EQ(r, StopReason::kNone) << "tick " << k;
    if (check) {
      ++counted;
      if (ecu.state() == can::EcuState::kOperational) ++went_operational;
    }
  }
  EXPECT_EQ(counted, 150);
  EXPECT_EQ(went_operational, 150);  // the loop really drove the machine
  EXPECT_TRUE(loop.lastEstimate().valid);
  Eigen::VectorXd q, u;
  twin.simulation().state(q, u);
  EXPECT_LT((loop.lastEstimate().position - q.head<3>()).norm(), 0.05);
  EXPECT_EQ(rows.dropped(), 0);
  EXPECT_EQ(frames.dropped(), 0);
  if (test::countingAllocations()) {
    EXPECT_EQ(allocations, 0);
  } else {
    GTEST_SKIP() << "allocations are not counted under AddressSanitizer";
  }
}

}  // namespace
}  // namespace walkex::harness
