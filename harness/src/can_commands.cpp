#include "walkex/harness/can_commands.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "walkex/can/frame.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness {

std::string canLoadText(double rate, double bitrate) {
  if (!(rate > 0.0 && rate <= 10000.0)) throw std::invalid_argument("--rate: expected a control rate in (0, 10000] Hz");
  if (!(bitrate >= 10e3 && bitrate <= 1e6))
    throw std::invalid_argument("--bitrate: expected a classic CAN bitrate in [10000, 1000000] bit/s");
  const model::Model model = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const can::MessageSet set(model);
  const std::vector<double> load = can::busLoad(set, rate, bitrate);
  std::ostringstream os;
  const char* names[2] = {"bus 0 (legs + wheels)", "bus 1 (arm + cabin)"};
  os << "worst-case load at " << rate << " Hz control, " << bitrate / 1e3
     << " kbit/s (bit stuffing and inter-frame space included):\n";
  for (int b = 0; b < 2; ++b) {
    int frames = 0;
    for (const can::Message& m : set.messages()) frames += m.bus == b && m.rate_scaled;
    char line[160];
    std::snprintf(line, sizeof line, "  %-22s %5.1f %%  (%d frames per tick + fixed-period messages)%s\n", names[b],
                  100.0 * load[b], frames, load[b] > 0.5 ? "  ABOVE 50 %" : "");
    os << line;
  }
  return os.str();
}

std::string canTableText() {
  const model::Model model = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return can::MessageSet(model).markdownTable();
}

}  // namespace walkex::harness
