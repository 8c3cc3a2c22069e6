#include "walkex/can/fault_injection.hpp"

#include <algorithm>

namespace walkex::can {

FaultyTransport::FaultyTransport(Transport& inner, FaultOptions options)
    : inner_(inner), o_(options), rng_(options.seed) {}

void FaultyTransport::setOutage(bool on) {
  if (outage_ && !on) {  // the stale burst: everything held goes out now
    for (const Frame& f : outage_queue_) inner_.send(f);
    outage_queue_.clear();
  }
  outage_ = on;
}

void FaultyTransport::setBabbling(bool on, std::uint32_t id, int frames) {
  babbling_ = on;
  babble_id_ = id;
  babble_frames_ = frames;
}

void FaultyTransport::pump() {
  const double now = inner_.now();
  std::stable_sort(held_.begin(), held_.end(),
                   [](const Held& a, const Held& b) { return a.due < b.due; });
  while (!held_.empty() && held_.front().due <= now + 1e-12) {
    inner_.send(held_.front().frame);
    held_.pop_front();
  }
  if (babbling_) {
    for (int b = 0; b < 2; ++b)
      for (int k = 0; k < babble_frames_; ++k) {
        Frame g;
        g.id = babble_id_;
        g.length = 8;
        g.bus = b;
        g.data.fill(static_cast<std::uint8_t>(rng_()));
        inner_.send(g);
      }
  }
}

bool FaultyTransport::send(const Frame& frame) {
  pump();
  if (frame.bus >= 0 && frame.bus < 2 && bus_off_[frame.bus]) return false;
  if (outage_) {
    outage_queue_.push_back(frame);
    return true;
  }
  bad_ = bad_ ? u_(rng_) >= o_.burst_exit : u_(rng_) < o_.burst_enter;
  if (bad_ || u_(rng_) < o_.loss) {
    ++dropped_;
    return true;  // lost on the wire: the sender cannot tell
  }
  Frame f = frame;
  if (u_(rng_) < o_.corrupt)
    f.data[static_cast<size_t>(u_(rng_) * 8) % 8] ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
  const int copies = u_(rng_) < o_.duplicate ? 2 : 1;
  for (int c = 0; c < copies; ++c) {
    const double extra = std::max(0.0, o_.delay_s + o_.jitter_s * (2.0 * u_(rng_) - 1.0));
    double due = inner_.now() + extra;
    if (!o_.reorder) due = std::max(due, last_due_);  // in order, as a CAN controller sends
    last_due_ = due;
    if (due <= inner_.now() && held_.empty()) {
      inner_.send(f);
    } else {
      held_.push_back({f, due});
    }
  }
  return true;
}

bool FaultyTransport::receive(Frame& out, double deadline) {
  pump();
  while (inner_.receive(out, deadline))
    if (out.bus < 0 || out.bus > 1 || !bus_off_[out.bus])
      return true;  // a bus-off controller hears nothing
  return false;
}

}  // namespace walkex::can
