// A fault-injecting wrapper around any Transport, on the frames this node sends: Bernoulli and
// bursty (Gilbert–Elliott) loss, delay with jitter, reordering (optional), duplication,
// corruption (one flipped bit), outages during which frames are held and then released at once
// when it ends (the stale burst after recovery), bus-off episodes, and a babbling node flooding a
// high-priority id.
// Seeded: the same faults for the same seed.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <random>

#include "walkex/can/transport.hpp"

namespace walkex::can {

struct FaultOptions {
  double loss = 0.0;                     ///< Bernoulli loss probability per frame
  double burst_enter = 0.0;              ///< Gilbert–Elliott: P(good → bad) per frame
  double burst_exit = 0.3;               ///< P(bad → good); in the bad state every frame is lost
  double delay_s = 0.0, jitter_s = 0.0;  ///< extra latency, uniform ± jitter
  /// Let a delayed frame overtake an earlier one. A CAN controller sends in order, so jitter
  /// alone keeps the order; reordering is what a UDP bridge adds.
  bool reorder = false;
  double duplicate = 0.0, corrupt = 0.0;
  std::uint64_t seed = 1;
};

class FaultyTransport final : public Transport {
 public:
  FaultyTransport(Transport& inner, FaultOptions options);
  bool send(const Frame& frame) override;
  bool receive(Frame& out, double deadline) override;
  BusState state(int bus) const override {
    return bus_off_[bus] ? BusState::kBusOff : inner_.state(bus);
  }
  double now() const override { return inner_.now(); }

  /// Frames sent while `on` are held; when it ends they all go out at once.
  void setOutage(bool on);
  /// Until switched off: every pump() also sends `frames` garbage frames with id `id`.
  void setBabbling(bool on, std::uint32_t id = 0x002, int frames = 20);
  /// A bus-off episode on one bus: its state reads bus-off and nothing is sent or received on it.
  void setBusOff(int bus, bool off) { bus_off_.at(bus) = off; }
  /// Releases delayed frames that are due (called by send and receive too).
  void pump();
  int dropped() const { return dropped_; }

 private:
  struct Held {
    Frame frame;
    double due;
  };
  Transport& inner_;
  FaultOptions o_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  bool bad_ = false, outage_ = false, babbling_ = false;
  std::uint32_t babble_id_ = 0x002;
  int babble_frames_ = 0, dropped_ = 0;
  std::deque<Held> held_;
  double last_due_ = 0.0;
  std::deque<Frame> outage_queue_;
  std::array<bool, 2> bus_off_{};
};

}  // namespace walkex::can
