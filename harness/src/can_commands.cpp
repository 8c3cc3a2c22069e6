#include "walkex/harness/can_commands.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "walkex/can/dbc_export.hpp"
#include "walkex/can/frame.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness {

std::string canLoadText(double rate, double bitrate, bool* above_limit) {
  if (!(rate > 0.0 && rate <= 10000.0))
    throw std::invalid_argument("--rate: expected a control rate in (0, 10000] Hz");
  if (!(bitrate >= 10e3 && bitrate <= 1e6))
    throw std::invalid_argument(
        "--bitrate: expected a classic CAN bitrate in [10000, 1000000] bit/s");
  const model::Model model =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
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
    std::snprintf(line, sizeof line,
                  "  %-22s %5.1f %%  (%d frames per tick + fixed-period messages)%s\n", names[b],
                  100.0 * load[b], frames, load[b] > 0.5 ? "  ABOVE 50 %" : "");
    os << line;
  }
  if (above_limit) *above_limit = load[0] > 0.5 || load[1] > 0.5;
  return os.str();
}

std::string canDbcText(int bus) {
  const model::Model model =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return can::dbcText(can::MessageSet(model), bus);
}

std::string canTableText() {
  const model::Model model =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return can::MessageSet(model).markdownTable();
}

}  // namespace walkex::harness

#include <fstream>

#include "walkex/can/candump_log.hpp"
#include "walkex/can/codec.hpp"
#include "walkex/common/config/yaml_reader.hpp"

namespace walkex::harness {

std::string canReplayText(const std::string& path, int limit) {
  if (const std::string why = config::notAFile(path); !why.empty())
    throw std::runtime_error("log: " + path + ": " + why);
  std::ifstream in(path);
  if (!in) throw std::runtime_error("log: " + path + ": cannot be opened for reading");
  const model::Model model =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const can::MessageSet set(model);
  std::vector<can::AliveCounterCheck> counters(set.messages().size() * 2);
  std::ostringstream os;
  std::string line, error;
  int n = 0, shown = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    can::Frame f;
    if (!can::parseCandumpLine(line, f, &error))
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " + error);
    if (limit > 0 && shown >= limit) continue;
    ++shown;
    char head[96];
    const can::Message* m = nullptr;
    for (const can::Message& msg : set.messages())
      if (msg.id == f.id && msg.bus == f.bus) m = &msg;
    if (f.error || f.remote) m = nullptr;  // nothing of the message set to decode
    std::snprintf(head, sizeof head, "%.6f bus%d 0x%03X %-22s", f.stamp, f.bus, f.id,
                  f.error    ? "(error frame)"
                  : f.remote ? "(remote request)"
                  : m        ? m->name.c_str()
                             : "(unknown id)");
    os << head;
    if (m && f.length != m->length) {
      os << "  LENGTH " << int(f.length) << " (expected " << m->length << "): not decoded\n";
      continue;
    }
    if (m) {
      for (const can::Signal& s : m->signals) {
        char v[96];
        std::snprintf(v, sizeof v, " %s=%.6g%s%s", s.name.c_str(), can::readSignal(f, s),
                      s.unit.empty() ? "" : " ", s.unit.c_str());
        os << v;
      }
      if (m->protected_frame) {
        const size_t k = static_cast<size_t>(m - set.messages().data());
        if (!can::crcValid(f))
          os << "  CRC ERROR";
        else if (!counters[k].accept(can::aliveCounter(f)))
          os << "  STALE (alive counter)";
      }
    }
    os << "\n";
  }
  os << shown << " of " << n << " frames shown\n";
  return os.str();
}

}  // namespace walkex::harness
