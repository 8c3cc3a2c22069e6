#include "walkex/can/inprocess_bus.hpp"

#include <algorithm>
#include <stdexcept>

namespace walkex::can {

const char* toString(BusState s) {
  switch (s) {
    case BusState::kErrorActive:
      return "error-active";
    case BusState::kErrorPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
  }
  return "?";
}

InProcessNetwork::InProcessNetwork(double bitrate, std::uint64_t seed, int buses)
    : bitrate_(bitrate), rng_(seed), buses_(static_cast<size_t>(buses)) {
  if (!(bitrate > 0)) throw std::invalid_argument("InProcessNetwork: expected a positive bitrate");
}

InProcessNetwork::Endpoint& InProcessNetwork::endpoint(const std::string& name) {
  endpoints_.push_back(
      std::unique_ptr<Endpoint>(new Endpoint(*this, static_cast<int>(endpoints_.size()), name)));
  return *endpoints_.back();
}

double InProcessNetwork::bitTime(const Frame& f) {
  // Unstuffed: 47 + 8n bits (11-bit id) incl. 3 of inter-frame space; stuffing adds up to
  // (34 + 8n − 1)/4 more: the worst case is worstCaseBits().
  const int base = (f.extended ? 67 : 47) + 8 * f.length;
  const int worst = worstCaseBits(f.length, f.extended);
  std::uniform_int_distribution<int> stuff(0, worst - base);
  return static_cast<double>(base + stuff(rng_)) / bitrate_;
}

bool InProcessNetwork::Endpoint::send(const Frame& frame) {
  if (frame.bus < 0 || frame.bus >= static_cast<int>(net_.buses_.size()) ||
      net_.buses_[frame.bus].off)
    return false;
  net_.buses_[frame.bus].pending.push_back({frame, id_, net_.order_++, -1.0});
  return true;
}

bool InProcessNetwork::Endpoint::receive(Frame& out, double /*deadline*/) {
  if (inbox_.empty()) return false;
  out = inbox_.front();
  inbox_.pop_front();
  return true;
}

BusState InProcessNetwork::Endpoint::state(int bus) const {
  return net_.buses_.at(bus).off ? BusState::kBusOff : BusState::kErrorActive;
}
double InProcessNetwork::Endpoint::now() const { return net_.now_; }

void InProcessNetwork::advanceTo(double t) {
  for (size_t b = 0; b < buses_.size(); ++b) {
    Bus& bus = buses_[b];
    while (!bus.pending.empty()) {
      const double start = std::max(bus.free_at, now_);
      if (start >= t) break;
      // Arbitration: the lowest id wins; equal ids go in the order they were queued.
      auto win = std::min_element(
          bus.pending.begin(), bus.pending.end(), [](const Pending& a, const Pending& c) {
            return a.frame.id != c.frame.id ? a.frame.id < c.frame.id : a.order < c.order;
          });
      if (win->duration < 0.0) win->duration = bitTime(win->frame);  // drawn once: deterministic
      if (start + win->duration > t) break;                          // still on the wire at t
      const Pending p = *win;
      bus.pending.erase(win);
      const double duration = p.duration;
      bus.free_at = start + duration;
      bus.busy += duration;
      Frame delivered = p.frame;
      delivered.stamp = bus.free_at;
      for (auto& e : endpoints_)
        if (e->id_ != p.sender) e->inbox_.push_back(delivered);
      if (tap_) tap_(delivered);
    }
  }
  now_ = t;
}

double InProcessNetwork::utilisation(int bus) const {
  return now_ > 0 ? buses_.at(bus).busy / now_ : 0.0;
}

void InProcessNetwork::setBusOff(int bus, bool off) {
  buses_.at(bus).off = off;
  if (off) buses_.at(bus).pending.clear();
}

}  // namespace walkex::can
