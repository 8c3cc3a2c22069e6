#include "bus_rig.hpp"

#include <filesystem>

#include <unistd.h>

#include <cmath>
#include <stdexcept>

#include "walkex/can/candump_log.hpp"

namespace walkex::harness {

BusRig::BusRig(const RunCommand& cmd, World& world, const std::string& out_dir)
    : cmd_(cmd),
      world_(world),
      over_udp_(cmd.bus == "udp"),
      over_bus_(cmd.bus == "inproc" || over_udp_),
      network_(1e6, world.seed) {
  if (!over_bus_ && cmd.bus != "none")
    throw std::invalid_argument("--bus: expected none, inproc or udp, got '" + cmd.bus + "'");
  // udp: both sides in this process; the ports come from the process id.
  const int port = 30000 + static_cast<int>(getpid() % 5000) * 4;
  if (over_udp_) {
    udp_controller_ = std::make_unique<can::UdpTransport>(
        can::UdpEndpoints{"127.0.0.1", {port, port + 2}, {port + 1, port + 3}});
    udp_ecu_ = std::make_unique<can::UdpTransport>(
        can::UdpEndpoints{"127.0.0.1", {port + 1, port + 3}, {port, port + 2}});
  }
  can::InProcessNetwork::Endpoint& controller_port = network_.endpoint("controller");
  can::InProcessNetwork::Endpoint& ecu_port = network_.endpoint("ecu");
  can::FaultOptions faults;
  faults.loss = cmd.bus_loss;
  faults.delay_s = cmd.bus_jitter_s;
  faults.jitter_s = cmd.bus_jitter_s;
  faults.seed = world.seed + 2000;
  controller_link_ = std::make_unique<can::FaultyTransport>(
      over_udp_ ? static_cast<can::Transport&>(*udp_controller_) : controller_port, faults);
  faults.seed = world.seed + 3000;
  ecu_link_ = std::make_unique<can::FaultyTransport>(
      over_udp_ ? static_cast<can::Transport&>(*udp_ecu_) : ecu_port, faults);
  if (!over_bus_) return;
  if (hasCanLog()) {
    can_log_ =
        std::make_unique<StreamedFile>((std::filesystem::path(out_dir) / "can.log").string());
    // Stamped with the twin's time: the run's wall-clock start makes them candump's epoch time.
    const double epoch = can::epochOffset(world.twin->time());
    network_.setTap([this, epoch](const can::Frame& f) {
      can_log_->buffer() += can::candumpLine(f, "can", epoch);
      can_log_->write("\n");
    });
  }
  twin::TwinInterface& twin = *world.twin;
  message_set_ = std::make_unique<can::MessageSet>(world.model);
  ecu_ = std::make_unique<can::EcuEmulator>(twin, *ecu_link_, *message_set_);
  const double dt_physics = twin.simulation().timeStep();
  can::CanInterfaceOptions o;
  o.sample_age_s = world.twin_options.sensors.config.joints.latency_s;
  o.gnss_period_s = 1.0 / world.twin_options.sensors.config.gnss.rate_hz;
  interface_ = std::make_unique<can::CanInterface>(
      world.model, *controller_link_,
      [this, &twin, dt_physics](double dt) {
        const int steps = static_cast<int>(std::lround(dt / dt_physics));
        for (int k = 0; k < steps; ++k) {
          network_.advanceTo(twin.time());
          ecu_->poll(twin.time());
          twin.advance(dt_physics);
        }
        network_.advanceTo(twin.time());
      },
      o);
}

interface::RobotInterface& BusRig::robot() {
  if (over_bus_) return *interface_;
  return *world_.twin;
}

void BusRig::beforeTick(double t) {
  if (over_bus_ && cmd_.bus_outage_duration_s > 0.0) {
    const bool cut =
        t >= cmd_.bus_outage_start_s && t < cmd_.bus_outage_start_s + cmd_.bus_outage_duration_s;
    controller_link_->setOutage(cut);
    if (cut && last_sent_before_cut_ < 0.0) last_sent_before_cut_ = last_tick_;
  }
  last_tick_ = t;
}

void BusRig::afterWrite() {
  if (over_bus_) link_ticks_[static_cast<int>(interface_->link())]++;
}

void BusRig::describe(nlohmann::json& run) const {
  run["bus"] = cmd_.bus;
  if (!over_bus_) return;
  run["bus_faults"] = {{"loss", cmd_.bus_loss}, {"jitter_s", cmd_.bus_jitter_s}};
  run["bus_frames_dropped"] = controller_link_->dropped() + ecu_link_->dropped();
  run["link_ticks"] = {
      {"normal", link_ticks_[0]}, {"degraded", link_ticks_[1]}, {"safe_stop", link_ticks_[2]}};
  if (cmd_.bus_outage_duration_s > 0.0) {
    // The last command frames before the cut left at the last tick before it; the
    // machine-side watchdog counts from their arrival.
    run["outage"] = {{"start_s", cmd_.bus_outage_start_s},
                     {"duration_s", cmd_.bus_outage_duration_s},
                     {"last_command_sent_s", last_sent_before_cut_},
                     {"ecu_safe_state_at_s", ecu_->safeStateEnteredAt()},
                     {"ecu_last_valid_command_s", ecu_->lastValidBeforeSafeState()},
                     {"ecu_operational_again_at_s", ecu_->operationalSince()},
                     {"stale_frames_ignored", ecu_->ignoredWhileLatched()}};
  }
  if (!over_udp_) run["bus_utilisation"] = {network_.utilisation(0), network_.utilisation(1)};
  if (over_udp_)
    run["udp_sequence_gaps"] = udp_controller_->sequenceGaps(0) + udp_controller_->sequenceGaps(1) +
                               udp_ecu_->sequenceGaps(0) + udp_ecu_->sequenceGaps(1);
  run["ecu_rejected_frames"] = ecu_->rejectedFrames();
}

}  // namespace walkex::harness
