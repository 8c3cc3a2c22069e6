// The subcommands about the machine and its world: model-info, demo, terrain, twin, render, plot,
// report.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "walkex/harness/model_info.hpp"
#include "walkex/harness/plot_command.hpp"
#include "walkex/harness/render_command.hpp"
#include "walkex/harness/report_command.hpp"
#include "walkex/harness/run_command.hpp"
#include "walkex/harness/terrain_command.hpp"
#include "walkex/harness/twin_command.hpp"
#include "walkex/model/load.hpp"

namespace walkex::harness::cli {
namespace {

struct ModelFiles {
  std::string urdf = model::defaultUrdfPath();
  std::string machine = model::defaultMachinePath();
};

void addModelOptions(CLI::App* cmd, ModelFiles& files) {
  cmd->add_option("--urdf", files.urdf, "machine URDF")->capture_default_str();
  cmd->add_option("--machine", files.machine, "machine.yaml (actuation, limits, hydraulics)")
      ->capture_default_str();
}

}  // namespace

Subcommand addModelInfo(CLI::App& app) {
  auto files = std::make_shared<ModelFiles>();
  auto json = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand(
      "model-info",
      "Print the machine model: joints with mode, encoder and limits; total mass; CoM and wheel "
      "centres at the nominal posture; n_q, n_u.");
  sub->add_flag("--json", *json, "print JSON instead of a table");
  addModelOptions(sub, *files);

  return {sub, [files, json] {
            const model::Model m = model::loadModel(files->urdf, files->machine);
            std::cout << (*json ? modelInfoJson(m) : modelInfoText(m));
            return 0;
          }};
}

Subcommand addDemo(CLI::App& app) {
  auto out = std::make_shared<std::string>("demo_out");
  auto* sub = app.add_subcommand(
      "demo",
      "The main job: drive_over_bump (an unmapped 0.15 m bump under the LF wheel) with the "
      "whole-body controller and with the joint-pd baseline; prints their metrics side by side "
      "and writes both runs under --out.");
  sub->add_option("--out", *out, "output folder (created)")->capture_default_str();

  return {sub, [out] {
            bool passed = false;
            std::cout << runDemo(*out, &passed);
            return passed ? 0 : 3;
          }};
}

Subcommand addTerrain(CLI::App& app) {
  auto cmd = std::make_shared<TerrainCommand>();
  auto* sub = app.add_subcommand(
      "terrain",
      "Generate a terrain from a spec (assets/terrain/*.yaml) and write its truth and the "
      "planner's map as 16-bit PGM and PNG and CSV, with terrain.json describing them.");
  sub->add_option("spec", cmd->spec_path, "terrain spec (YAML)")->required();
  sub->add_option("--seed", cmd->seed, "seed for noise and drawn features")->capture_default_str();
  sub->add_option("--out", cmd->out_dir, "output folder (created)")->capture_default_str();

  return {sub, [cmd] {
            std::cout << runTerrainCommand(*cmd);
            return 0;
          }};
}

Subcommand addTwin(CLI::App& app) {
  auto cmd = std::make_shared<TwinCommand>();
  auto* sub = app.add_subcommand(
      "twin",
      "Drop the machine at the nominal posture on a terrain and hold it with joint-level PD "
      "commands through the hydraulic actuators (no whole-body control); write log.csv and "
      "run.json (metrics: realtime_factor, final_base_pose, base_speed_final_mps, "
      "wheel_normal_force_n, wheel_sinkage_m, total_normal_force_over_weight).");
  sub->add_option("--terrain", cmd->terrain_path,
                  "terrain spec (YAML), e.g. assets/terrain/flat_firm.yaml")
      ->required();
  sub->add_option("--seed", cmd->seed, "seed for the terrain and the sensor noise")
      ->capture_default_str();
  sub->add_option("--duration", cmd->duration_s, "simulated time, s")->capture_default_str();
  sub->add_option("--out", cmd->out_dir, "output folder (created)")->capture_default_str();

  return {sub, [cmd] {
            bool crashed = false;
            std::cout << runTwinCommand(*cmd, &crashed);
            return crashed ? 3 : 0;
          }};
}

Subcommand addRender(CLI::App& app) {
  auto cmd = std::make_shared<RenderCommand>();
  auto* sub = app.add_subcommand(
      "render",
      "Draw frames of a finished run (a `walkex run` folder with log.csv) offscreen with OSMesa: "
      "the truth terrain (coloured by height; mud darker, unmapped features orange), the machine "
      "at the logged state, the reference (blue) and executed (magenta) base paths, the wheels' "
      "normal forces (red). PNGs frame_<view>_<t>.png; the last row's when no time is given.");
  sub->add_option("run", cmd->run_dir, "a run folder (run.json and log.csv)")->required();
  sub->add_option("--t", cmd->times, "a frame at this run time, s (repeatable)");
  sub->add_option("--every", cmd->every_s, "a frame every this many seconds of the run");
  sub->add_option("--view", cmd->view, "camera: chase, side or top (follow the base)")
      ->capture_default_str();
  sub->add_option("--size", cmd->size, "frame size WxH, pixels")->capture_default_str();
  sub->add_option("--out", cmd->out_dir, "output folder (default RUN/frames)");
  sub->add_flag("--video", cmd->video,
                "with --every: also video_<view>.mp4 (ffmpeg, H.264), in the run's time");

  return {sub, [cmd] {
            std::cout << runRenderCommand(*cmd);
            return 0;
          }};
}

Subcommand addPlot(CLI::App& app) {
  auto cmd = std::make_shared<PlotCommand>();
  auto* sub = app.add_subcommand(
      "plot",
      "Plot a finished run (log.csv) with matplotlib: base height, roll and pitch against the "
      "reference with the obstacles' passage shaded; the LF leg; wheel forces and slip; the base "
      "paths from above; joint commands; tick time. Or a sweep (sweep.json): pass and fail over "
      "its two most influential parameters, histograms of the limited metrics. Or a plan "
      "(plan.csv): base, leg joints, contact schedule, path and contacts from above. PNGs in "
      "DIR/plots (needs "
      "python3-matplotlib; WALKEX_PYTHON names another interpreter). Exit 2 bad input, 3 no "
      "matplotlib.");
  sub->add_option("dir", cmd->run_dir,
                  "a run (log.csv), sweep (sweep.json) or plan (plan.csv) folder")
      ->required();
  sub->add_option("--out", cmd->out_dir, "output folder (default DIR/plots)");
  return {sub, [cmd] { return runPlotCommand(*cmd); }};
}

Subcommand addReport(CLI::App& app) {
  auto cmd = std::make_shared<ReportCommand>();
  auto* sub = app.add_subcommand(
      "report",
      "One self-contained HTML page (images embedded; works offline) for a run, a plan or a sweep "
      "folder. A run's: verdict, failures, every metric, three frames (start, worst moment, end) "
      "and its plots. A sweep's: pass rate with its Wilson interval, per family, the worst "
      "samples per limited metric and every sample that did not pass, with replay commands.");
  sub->add_option("dir", cmd->dir, "a run, plan or sweep folder")->required();
  sub->add_option("--out", cmd->out, "the page (default DIR/report.html)");
  return {sub, [cmd] {
            std::cout << runReportCommand(*cmd) << "\n";
            return 0;
          }};
}

}  // namespace walkex::harness::cli
