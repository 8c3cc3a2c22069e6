// `walkex render` on a run folder: the frames it writes, and one clear line for a folder that is
// not a run, a log cut short or a time outside the run (and no frame written then).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "walkex/harness/plot_command.hpp"
#include "walkex/harness/render_command.hpp"
#include "walkex/harness/report_command.hpp"
#include "walkex/harness/run_command.hpp"

namespace walkex::harness {
namespace {

/// A run of drive_curb_lf, made once per process and removed when the process ends.
struct RunFolder {
  std::filesystem::path path;
  RunFolder() {
    // One folder per process: ctest runs this file's tests side by side, each running the
    // scenario for itself (a shared folder raced: one run's rename into place found the other's
    // folder gone).
    path = std::filesystem::temp_directory_path() /
           ("walkex_render_run_" + std::to_string(::getpid()));
    RunCommand cmd;
    cmd.scenario_path = std::string(WALKEX_ASSETS_DIR) + "/scenarios/drive_curb_lf.yaml";
    cmd.set = {"duration_s=2"};
    cmd.out_dir = path.string();
    cmd.progress = false;
    runScenario(cmd);
  }
  ~RunFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

std::filesystem::path runDir() {
  static const RunFolder folder;
  return folder.path;
}

std::string refusal(const RenderCommand& cmd) {
  try {
    runRenderCommand(cmd);
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted " << cmd.run_dir;
  return "";
}

TEST(RenderCommand, WritesAFramePerTimeAsked) {
  RenderCommand cmd;
  cmd.run_dir = runDir().string();
  cmd.times = {0.5, 1.5};
  cmd.view = "side";
  cmd.size = "320x240";
  cmd.out_dir = (runDir() / "frames").string();
  cmd.progress = false;
  const std::string report = runRenderCommand(cmd);
  for (const char* name : {"frame_side_0000.500.png", "frame_side_0001.500.png"})
    EXPECT_TRUE(std::filesystem::exists(runDir() / "frames" / name)) << report;
}

TEST(RenderCommand, BadInputIsOneLineAndWritesNothing) {
  const auto empty = std::filesystem::temp_directory_path() / "walkex_render_empty";
  std::filesystem::create_directories(empty);
  RenderCommand cmd;
  cmd.progress = false;
  cmd.run_dir = empty.string();
  EXPECT_NE(refusal(cmd).find("not a run folder (no run.json)"), std::string::npos);
  // A log cut off in the middle of a row.
  const auto cut = std::filesystem::temp_directory_path() / "walkex_render_cut";
  std::filesystem::create_directories(cut);
  std::filesystem::copy_file(runDir() / "run.json", cut / "run.json",
                             std::filesystem::copy_options::overwrite_existing);
  {
    std::ifstream in(runDir() / "log.csv");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut / "log.csv") << text.substr(0, text.size() / 2);
  }
  cmd.run_dir = cut.string();
  const std::string msg = refusal(cmd);
  EXPECT_NE(msg.find("log.csv:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(a log cut short?)"), std::string::npos) << msg;
  {  // cut right after a minus sign: not a number, and still a log cut short
    std::ifstream in(runDir() / "log.csv");
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    std::ofstream(cut / "log.csv") << header << '\n'
                                   << row << '\n'
                                   << row.substr(0, row.find(',') + 1) << '-';
  }
  const std::string minus = refusal(cmd);
  EXPECT_NE(minus.find("log.csv:3: '-' is not a number (a log cut short?)"), std::string::npos)
      << minus;
  cmd.run_dir = runDir().string();
  cmd.times = {99.0};
  EXPECT_NE(refusal(cmd).find("--t 99.000000: the run's log covers"), std::string::npos);
  cmd.times = {};
  cmd.view = "front";
  EXPECT_NE(refusal(cmd).find("--view: expected chase, side or top"), std::string::npos);
  cmd.view = "chase";
  cmd.size = "800by600";
  EXPECT_NE(refusal(cmd).find("--size: expected WxH"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(cut / "frames"));
  std::filesystem::remove_all(empty);
  std::filesystem::remove_all(cut);
}

TEST(PlotCommand, ThePlotsOfARunAndOneLineForBadInput) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
    GTEST_SKIP() << "matplotlib missing (apt install python3-matplotlib)";
  PlotCommand cmd;
  cmd.run_dir = runDir().string();
  cmd.out_dir = (runDir() / "plots").string();
  ASSERT_EQ(runPlotCommand(cmd), 0);
  for (const char* f :
       {"attitude.png", "lf_leg.png", "wheels.png", "path.png", "commands.png", "timing.png"}) {
    const auto path = runDir() / "plots" / f;
    ASSERT_TRUE(std::filesystem::exists(path)) << f;
    EXPECT_GT(std::filesystem::file_size(path), 10000u) << f;  // axes, lines and labels
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp.png")) << f;
  }
  const auto cut = std::filesystem::temp_directory_path() / "walkex_plot_cut";
  std::filesystem::create_directories(cut);
  {
    std::ifstream in(runDir() / "log.csv");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut / "log.csv") << text.substr(0, text.size() / 2);
  }
  cmd.run_dir = cut.string();
  cmd.out_dir = (cut / "plots").string();
  EXPECT_EQ(runPlotCommand(cmd), 2);
  EXPECT_FALSE(std::filesystem::exists(cut / "plots"));
  std::filesystem::remove_all(cut);
}

TEST(ReportCommand, ARunsPageCarriesItsImagesAndABadFolderNone) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
    GTEST_SKIP() << "matplotlib missing (apt install python3-matplotlib)";
  ReportCommand cmd;
  cmd.dir = runDir().string();
  cmd.progress = false;
  const std::string path = runReportCommand(cmd);
  std::ifstream in(path);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t images = 0;
  for (size_t at = html.find("<img"); at != std::string::npos; at = html.find("<img", at + 1))
    ++images;
  // Six plots and the frames of the start, the worst moment and the end (two when the worst is
  // one of those), all embedded.
  EXPECT_GE(images, 6u + 2u);
  EXPECT_LE(images, 6u + 3u);
  EXPECT_NE(html.find("alt=\"frame_chase_0000.000.png\""), std::string::npos);
  EXPECT_EQ(html.find("src=\"file:"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing fetched from anywhere
  EXPECT_NE(html.find("<h2>Pass limits</h2>"), std::string::npos);
  EXPECT_NE(html.find("body_clearance_min_m"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path + ".files.tmp"));
  const auto empty = std::filesystem::temp_directory_path() / "walkex_report_empty";
  std::filesystem::create_directories(empty);
  cmd.dir = empty.string();
  EXPECT_THROW(runReportCommand(cmd), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(empty / "report.html"));
  std::filesystem::remove_all(empty);
}

TEST(PlotCommand, APlansPlotsAndPage) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
    GTEST_SKIP() << "matplotlib missing (apt install python3-matplotlib)";
  const auto dir = std::filesystem::temp_directory_path() / "walkex_plot_plan";
  std::filesystem::remove_all(dir);
  const std::string plan = std::string(WALKEX_CLI) + " plan " + WALKEX_ASSETS_DIR +
                           "/scenarios/plan_drive_crab.yaml --out " + dir.string() + " > /dev/null";
  ASSERT_EQ(std::system(plan.c_str()), 0);
  PlotCommand cmd;
  cmd.run_dir = dir.string();  // plan.csv, no log.csv: the plan's plots
  cmd.stdout_path = "/dev/null";
  ASSERT_EQ(runPlotCommand(cmd), 0);
  for (const char* f : {"plan_base.png", "plan_joints.png", "plan_contacts.png", "plan_path.png",
                        "plan_margins.png"})
    EXPECT_GT(std::filesystem::file_size(dir / "plots" / f), 10000u) << f;
  ReportCommand rc;
  rc.dir = dir.string();
  rc.progress = false;
  std::ifstream in(runReportCommand(rc));
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t images = 0;
  for (size_t at = html.find("<img"); at != std::string::npos; at = html.find("<img", at + 1))
    ++images;
  EXPECT_EQ(images, 5u);
  EXPECT_NE(html.find("walkex plan:"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(RenderCommand, VideoOfTheFramesWithFfmpeg) {
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0 ||
      std::system("command -v ffprobe > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffmpeg missing (apt install ffmpeg)";
  RenderCommand cmd;
  cmd.run_dir = runDir().string();
  cmd.every_s = 0.25;
  cmd.size = "160x120";
  cmd.out_dir = (runDir() / "video").string();
  cmd.progress = false;
  cmd.video = true;
  runRenderCommand(cmd);
  const auto mp4 = runDir() / "video" / "video_chase.mp4";
  ASSERT_TRUE(std::filesystem::exists(mp4));
  size_t frames = 0;
  for (const auto& e : std::filesystem::directory_iterator(runDir() / "video"))
    frames += e.path().extension() == ".png";
  // ffmpeg's own reader counts the video's frames: one per PNG.
  const std::string probe =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      mp4.string() + "' > '" + (runDir() / "video" / "n.txt").string() + "'";
  ASSERT_EQ(std::system(probe.c_str()), 0);
  std::ifstream in(runDir() / "video" / "n.txt");
  size_t n = 0;
  in >> n;
  EXPECT_EQ(n, frames);
  EXPECT_GE(frames, 8u);  // 2 s of run every 0.25 s
  cmd.every_s = 0.0;
  EXPECT_THROW(runRenderCommand(cmd), std::invalid_argument);  // --video needs --every
}

TEST(ReportCommand, AComparisonsPageSaysWhatRegressed) {
  const auto dir = std::filesystem::temp_directory_path() / "walkex_report_compare";
  std::filesystem::create_directories(dir);
  const nlohmann::json side = {{"n", 100}, {"passed", 90}, {"wilson95", {0.83, 0.94}}};
  nlohmann::json c = {{"base", "a"}, {"new", "b"}, {"alpha", 0.01}, {"regressed", true}};
  c["families"]["f"] = {
      {"pass_base", side}, {"pass_new", side}, {"pass_p", 1.0}, {"pass_regressed", false}};
  c["families"]["f"]["metrics"]["base_roll_max_deg"] = {{"limited", true},
                                                        {"median_base", 1.0},
                                                        {"median_new", 1.4},
                                                        {"p", 1e-4},
                                                        {"regressed", true}};
  c["families"]["f"]["metrics"]["base_drift_m"] = {{"limited", false},
                                                   {"median_base", 8.0},
                                                   {"median_new", 8.0},
                                                   {"p", 0.9},
                                                   {"regressed", false}};
  std::ofstream(dir / "sweep-compare.json") << c.dump();
  ReportCommand cmd;
  cmd.dir = dir.string();
  cmd.progress = false;
  std::ifstream in(runReportCommand(cmd));
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find(">REGRESSION<"), std::string::npos);
  EXPECT_NE(html.find("<td>base_roll_max_deg</td>"), std::string::npos);
  EXPECT_NE(html.find(">REGRESSED<"), std::string::npos);
  EXPECT_EQ(html.find("base_drift_m"), std::string::npos);  // neither limited nor moved
  std::filesystem::remove_all(dir);
}

TEST(ReportCommand, ARunWhoseTerrainIsGoneIsOneLineAndNoPage) {
  const auto dir = std::filesystem::temp_directory_path() / "walkex_report_noterrain";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scenario.yaml")
      << "terrain: gone.yaml\nduration_s: 2\nreference: {type: stand}\n";
  std::ifstream in(runDir() / "run.json");
  nlohmann::json run = nlohmann::json::parse(in);
  run["scenario"] = (dir / "scenario.yaml").string();
  std::ofstream(dir / "run.json") << run.dump();
  std::filesystem::copy_file(runDir() / "log.csv", dir / "log.csv",
                             std::filesystem::copy_options::overwrite_existing);
  ReportCommand cmd;
  cmd.dir = dir.string();
  cmd.progress = false;
  try {
    runReportCommand(cmd);
    ADD_FAILURE() << "a run without its terrain reported";
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("gone.yaml"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;  // one line
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "report.html"));
  EXPECT_FALSE(std::filesystem::exists(dir / "report.html.files.tmp"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace walkex::harness
