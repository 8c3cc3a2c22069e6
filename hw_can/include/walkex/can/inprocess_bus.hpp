// An in-process CAN network stepped by the simulation clock: two buses, each transmitting one
// frame at a time, the lowest pending id first (arbitration), each taking its bit time —
// 47 + 8·n bits plus the stuff bits the payload needs, drawn deterministically from the seed
// between none and the worst case (DEPENDENCIES.md) — and delivered to every other endpoint at
// the end of its transmission. Deterministic for a seed. Not thread-safe: one simulation thread.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "walkex/can/transport.hpp"

namespace walkex::can {

class InProcessNetwork {
 public:
  explicit InProcessNetwork(double bitrate = 1e6, std::uint64_t seed = 1, int buses = 2);

  class Endpoint final : public Transport {
   public:
    bool send(const Frame& frame) override;
    /// Frames delivered by now; the in-process bus never waits (the simulation owns the clock).
    bool receive(Frame& out, double deadline) override;
    BusState state(int bus) const override;
    double now() const override;
    const std::string& name() const { return name_; }

   private:
    friend class InProcessNetwork;
    Endpoint(InProcessNetwork& net, int id, std::string name)
        : net_(net), id_(id), name_(std::move(name)) {}
    InProcessNetwork& net_;
    int id_;
    std::string name_;
    std::deque<Frame> inbox_;
  };

  /// A node on every bus. The network keeps it; the reference stays valid.
  Endpoint& endpoint(const std::string& name);
  /// Transmits what the buses can until time t.
  void advanceTo(double t);
  double now() const { return now_; }
  /// Fraction of the time each bus was busy so far.
  double utilisation(int bus) const;
  void setBusOff(int bus, bool off);
  /// Called with every frame at the end of its transmission (for a candump log).
  void setTap(std::function<void(const Frame&)> tap) { tap_ = std::move(tap); }

 private:
  struct Pending {
    Frame frame;
    int sender;
    std::uint64_t order;
    double duration = -1.0;  // its bit time once it won arbitration
  };
  struct Bus {
    std::vector<Pending> pending;
    double free_at = 0.0, busy = 0.0;
    bool off = false;
  };
  double bitTime(const Frame& f);

  double bitrate_;
  std::mt19937_64 rng_;
  double now_ = 0.0;
  std::uint64_t order_ = 0;
  std::vector<Bus> buses_;
  std::vector<std::unique_ptr<Endpoint>> endpoints_;
  std::function<void(const Frame&)> tap_;
};

}  // namespace walkex::can
