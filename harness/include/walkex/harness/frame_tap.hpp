// The field runner's view of the bus: every frame it sends or receives also goes into a ring for
// the candump log (drained by the logging thread, so the loop never writes to disk). In a dry run
// the sends end here: logged, never put on the bus.
#pragma once

#include "walkex/can/transport.hpp"
#include "walkex/harness/spsc_ring.hpp"

namespace walkex::harness {

class FrameTap final : public can::Transport {
 public:
  FrameTap(can::Transport& inner, SpscRing<can::Frame>& ring, bool forward_sends)
      : inner_(inner), ring_(ring), forward_(forward_sends) {}
  bool send(const can::Frame& frame) override {
    can::Frame logged = frame;
    logged.stamp = inner_.now();
    ring_.push(logged);
    return forward_ ? inner_.send(frame) : true;
  }
  bool receive(can::Frame& out, double deadline) override {
    if (!inner_.receive(out, deadline)) return false;
    ring_.push(out);
    return true;
  }
  can::BusState state(int bus) const override { return inner_.state(bus); }
  double now() const override { return inner_.now(); }

 private:
  can::Transport& inner_;
  SpscRing<can::Frame>& ring_;
  bool forward_;
};

}  // namespace walkex::harness
