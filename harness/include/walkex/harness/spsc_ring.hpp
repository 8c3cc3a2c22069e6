// A single-producer single-consumer ring of fixed capacity: the real-time loop pushes, a logging
// thread pops. Lock-free and allocation-free after construction; a full ring drops the new item
// and counts it (the loop never waits for the disk).
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

namespace walkex::harness {

template <class T>
class SpscRing {
 public:
  explicit SpscRing(std::size_t capacity) : slots_(capacity + 1) {}
  /// Producer side. False (and counted) when full.
  bool push(const T& item) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = (head + 1) % slots_.size();
    if (next == tail_.load(std::memory_order_acquire)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head] = item;
    head_.store(next, std::memory_order_release);
    return true;
  }
  /// Consumer side. False when empty.
  bool pop(T& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail];
    tail_.store((tail + 1) % slots_.size(), std::memory_order_release);
    return true;
  }
  long dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<T> slots_;
  std::atomic<std::size_t> head_{0}, tail_{0};
  std::atomic<long> dropped_{0};
};

}  // namespace walkex::harness
