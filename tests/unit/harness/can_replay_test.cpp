// `walkex can-replay`: a frame the message set cannot decode is marked, not decoded as if whole,
// and a remote request or error frame does not stop the decode.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walkex/can/candump_log.hpp"
#include "walkex/can/message_set.hpp"
#include "walkex/harness/can_commands.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness {
namespace {

using ::testing::HasSubstr;

TEST(CanReplay, AShortFrameIsMarkedAndRemoteAndErrorFramesDoNotStopTheDecode) {
  const model::Model model =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const can::MessageSet set(model);
  const can::Message* gnss = nullptr;
  for (const can::Message& m : set.messages())
    if (m.kind == can::MessageKind::kGnss && gnss == nullptr) gnss = &m;
  ASSERT_NE(gnss, nullptr);
  can::Frame f;
  f.id = gnss->id;
  f.bus = gnss->bus;
  f.length = 1;  // a GNSS fix cut to its first byte
  f.stamp = 1.0;
  const std::string log =
      (std::filesystem::temp_directory_path() / ("walkex_replay_" + std::to_string(::getpid())))
          .string();
  std::ofstream(log) << can::candumpLine(f) << "\n(1.1) can0 123#R\n(1.2) can0 20000004#0000\n";
  const std::string text = canReplayText(log, 0);
  EXPECT_THAT(text, HasSubstr(gnss->name + " "));
  EXPECT_THAT(text, HasSubstr("LENGTH 1 (expected " + std::to_string(gnss->length) + ")"));
  EXPECT_THAT(text, HasSubstr("(remote request)"));
  EXPECT_THAT(text, HasSubstr("(error frame)"));
  EXPECT_THAT(text, HasSubstr("3 of 3 frames shown"));
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace walkex::harness
