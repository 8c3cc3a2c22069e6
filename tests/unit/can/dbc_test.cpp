// `walkex can-dbc`: the message set as DBC files, read back by python3-canmatrix (a Debian DBC
// reader, not ours), must decode every message our codec encodes to the codec's own values.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "subprocess.hpp"
#include "walkex/can/candump_log.hpp"
#include "walkex/can/codec.hpp"
#include "walkex/can/dbc_export.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/model/load.hpp"

namespace walkex::can {
namespace {

std::string identifier(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

TEST(DbcExport, CanmatrixDecodesEveryMessageOfBothBusesAsOurCodecDoes) {
  const model::Model model =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const MessageSet set(model);
  const auto dir =
      std::filesystem::temp_directory_path() / ("walkex_dbc_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  for (int bus : {0, 1})
    std::ofstream(dir / ("bus" + std::to_string(bus) + ".dbc")) << dbcText(set, bus);
  EXPECT_THROW(dbcText(set, 2), std::invalid_argument);
  // Every message, three times, with random values across each signal's range.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<std::pair<const Message*, Frame>> sent;
  {
    std::ofstream log(dir / "frames.log");
    double t = 1.8e9;
    for (int round = 0; round < 3; ++round) {
      for (const Message& m : set.messages()) {
        Frame f;
        f.id = m.id;
        f.bus = m.bus;
        f.length = static_cast<std::uint8_t>(m.length);
        f.stamp = (t += 0.001);
        for (const Signal& s : m.signals) {
          const double full = s.scale * std::ldexp(1.0, 8 * s.bytes - 1);
          writeSignal(f, s, s.offset + 0.99 * full * U(rng));
        }
        if (m.protected_frame) seal(f, static_cast<std::uint8_t>(round + 3));
        log << candumpLine(f) << "\n";
        sent.emplace_back(&m, f);
      }
    }
  }
  const std::string cmd = "/usr/bin/python3 " WALKEX_SOURCE_DIR "/tests/can_dbc_decode.py " +
                          (dir / "bus0.dbc").string() + " " + (dir / "bus1.dbc").string() + " " +
                          (dir / "frames.log").string() + " 2>&1";
  int status = 0;
  const std::string out = test::shellOutput(cmd, &status);
  if (status == 2) GTEST_SKIP() << out;
  const size_t json_at = out.find('[');  // canmatrix may warn before it ("ldf is not supported")
  ASSERT_NE(json_at, std::string::npos) << out;
  const nlohmann::json frames = nlohmann::json::parse(out.substr(json_at));
  ASSERT_EQ(frames.size(), sent.size());
  int values = 0;
  for (size_t k = 0; k < sent.size(); ++k) {
    const Message& m = *sent[k].first;
    const Frame& f = sent[k].second;
    const nlohmann::json& d = frames[k];
    ASSERT_FALSE(d["name"].is_null()) << m.name << " (bus " << m.bus << ") is not in the DBC";
    EXPECT_EQ(d["name"], identifier(m.name));
    EXPECT_EQ(d["length"], m.length) << m.name;
    EXPECT_EQ(d["cycle_ms"], std::lround(m.period_s * 1000.0)) << m.name;
    EXPECT_EQ(d["sender"][0], m.direction == Direction::kToMachine ? "CONTROLLER" : "MACHINE");
    for (const Signal& s : m.signals) {
      const double ours = readSignal(f, s);
      ASSERT_TRUE(d["signals"].contains(identifier(s.name))) << m.name << " " << s.name;
      EXPECT_NEAR(d["signals"][identifier(s.name)].get<double>(), ours,
                  1e-9 * std::max(1.0, std::abs(ours)))
          << m.name << " " << s.name;
      ++values;
    }
    if (m.protected_frame) {
      EXPECT_EQ(d["signals"]["alive_counter"].get<double>(), aliveCounter(f)) << m.name;
      EXPECT_EQ(d["signals"]["crc8"].get<double>(), f.data[7]) << m.name;
    }
  }
  RecordProperty("signal_values_checked", values);
  EXPECT_GT(values, 3 * 100);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace walkex::can
