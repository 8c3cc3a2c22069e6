// The field runner's log ring under ThreadSanitizer: a producer thread pushes log-row-sized items
// as fast as it can while this thread pops them; no data race may be reported, every item popped
// must be whole (its payload matches its sequence number) and in order, and every item is either
// popped or counted as dropped. Built with -fsanitize=thread on its own (tests/CMakeLists.txt);
// TSan's report makes the process exit non-zero.
#include <array>
#include <cstdio>
#include <thread>

#include "walkex/harness/spsc_ring.hpp"

namespace {

struct Row {
  std::array<double, 128> v{};
  long n = 0;
};

}  // namespace

int main() {
  walkex::harness::SpscRing<Row> ring(64);
  constexpr long kItems = 200000;
  std::thread producer([&] {
    Row r;
    for (long i = 0; i < kItems; ++i) {
      r.n = i;
      r.v.fill(static_cast<double>(i));
      ring.push(r);
    }
  });
  long popped = 0, last = -1, torn = 0, out_of_order = 0;
  Row r;
  while (popped + ring.dropped() < kItems) {
    while (ring.pop(r)) {
      if (r.n <= last) ++out_of_order;
      if (r.v.front() != static_cast<double>(r.n) || r.v.back() != static_cast<double>(r.n)) ++torn;
      last = r.n;
      ++popped;
    }
  }
  producer.join();
  std::printf("popped %ld, dropped %ld, torn %ld, out of order %ld\n", popped, ring.dropped(), torn,
              out_of_order);
  return popped + ring.dropped() == kItems && popped > 0 && torn == 0 && out_of_order == 0 ? 0 : 1;
}
