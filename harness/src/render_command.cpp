#include "walkex/harness/render_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "render_frames.hpp"
#include "run/log_reader.hpp"
#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/harness/log_schema.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/render/renderer.hpp"
#include "walkex/terrain/generate.hpp"

namespace walkex::harness {
namespace {

/// The run's truth terrain: its scenario with the terrain overrides it ran with, at its seed.
terrain::Terrain runTerrain(const nlohmann::json& run, const std::string& run_json) {
  if (!run.contains("scenario") || !run.contains("seed"))
    throw std::invalid_argument(run_json + ": not a run's run.json (no scenario or seed)");
  std::vector<config::Override> overrides;
  for (const auto& s : run.value("overrides", nlohmann::json::array()))
    overrides.push_back(config::parseOverride(s.get<std::string>(), "run.json overrides"));
  const Scenario sc = loadScenario(run["scenario"].get<std::string>(), overrides);
  return terrain::generate(terrain::loadTerrainSpec(sc.terrain_path, sc.terrain_overrides),
                           run["seed"].get<std::uint64_t>());
}

Eigen::VectorXd configurationAt(const model::Model& m, const LogTable& log, size_t row) {
  Eigen::VectorXd q = m.nominalConfiguration();
  for (int i = 0; i < 3; ++i) q[i] = log.at(row, std::string("base_") + "xyz"[i] + "_m");
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(log.at(row, "base_yaw_rad"), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(log.at(row, "base_pitch_rad"), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(log.at(row, "base_roll_rad"), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  q.segment<4>(3) = Eigen::Quaterniond(R).coeffs();
  for (const model::Joint& j : m.joints()) q[j.q_index] = log.at(row, jointPositionColumn(j));
  return q;
}

/// The frame's overlays: both base paths (the executed one up to `row`), the wheels' normal
/// forces as arrows at their contacts (where the log has them).
void overlays(const model::Model& m, const LogTable& log, size_t row, render::FrameState& f) {
  for (size_t r = 0; r < log.rows.size(); ++r) {
    f.reference_path.emplace_back(log.at(r, "ref_x_m"), log.at(r, "ref_y_m"), log.at(r, "ref_z_m"));
    if (r <= row)
      f.executed_path.emplace_back(log.at(r, "base_x_m"), log.at(r, "base_y_m"),
                                   log.at(r, "base_z_m"));
  }
  if (!log.column.count("fn_LF_N")) return;
  model::Data data(m);
  model::forwardKinematics(m, data, f.q);
  for (int l = 0; l < model::kLegs; ++l) {
    const std::string leg = model::kLegNames[l];
    const Eigen::Vector3d c = data.p_frame[m.frameId(leg + "_WHEEL_CENTER")];
    const double z = log.column.count("contact_z_" + leg + "_m")
                         ? log.at(row, "contact_z_" + leg + "_m")
                         : c.z() - m.wheelRadius(l);
    if (!std::isfinite(z)) continue;  // in the air
    f.contact_point[l] = Eigen::Vector3d(c.x(), c.y(), z);
    f.contact_force[l] = Eigen::Vector3d(0, 0, log.at(row, "fn_" + leg + "_N"));
  }
}

std::pair<int, int> parseSize(const std::string& s) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(s);
  if (!(in >> w >> x >> h) || x != 'x' || !in.eof() || w < 16 || h < 16 || w > 8192 || h > 8192)
    throw std::invalid_argument("--size: expected WxH between 16x16 and 8192x8192, got '" + s +
                                "'");
  return {w, h};
}

/// The log rows the frames are of: nearest to each --t, every --every s, or the last.
std::vector<size_t> frameRows(const RenderCommand& cmd, const LogTable& log) {
  const double t0 = log.at(0, "time_s"), t1 = log.at(log.rows.size() - 1, "time_s");
  std::vector<double> times = cmd.times;
  if (cmd.every_s > 0.0)
    for (double t = t0; t <= t1 + 1e-9; t += cmd.every_s) times.push_back(t);
  if (times.empty()) times.push_back(t1);
  std::vector<size_t> rows;
  for (double t : times) {
    if (!std::isfinite(t) || t < t0 - 1e-9 || t > t1 + 1e-9)
      throw std::invalid_argument("--t " + std::to_string(t) + ": the run's log covers " +
                                  std::to_string(t0) + " … " + std::to_string(t1) + " s");
    size_t best = 0;
    for (size_t r = 0; r < log.rows.size(); ++r)
      if (std::abs(log.at(r, "time_s") - t) < std::abs(log.at(best, "time_s") - t)) best = r;
    rows.push_back(best);
  }
  return rows;
}

/// The frames, in order, as an H.264 MP4 through ffmpeg at `fps`: numbered links in a scratch
/// folder, then the file through a temporary name. std::runtime_error without ffmpeg.
std::string encodeVideo(const std::vector<std::filesystem::path>& frames, double fps,
                        const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  const fs::path scratch = out.string() + ".frames.tmp";
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  for (size_t k = 0; k < frames.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.png", k);
    fs::create_symlink(fs::absolute(frames[k]), scratch / name);
  }
  const std::string tmp = out.string() + ".tmp.mp4";
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  // Even sizes for yuv420p: ffmpeg's scale filter rounds them down.
  const std::string command = "ffmpeg -loglevel error -y -framerate " + std::string(rate) +
                              " -i '" + (scratch / "%06d.png").string() +
                              "' -vf 'scale=trunc(iw/2)*2:trunc(ih/2)*2' -c:v libx264 -pix_fmt "
                              "yuv420p '" +
                              tmp + "'";
  const int rc = std::system(command.c_str());
  fs::remove_all(scratch);
  if (rc != 0) {
    fs::remove(tmp);
    throw std::runtime_error(
        "--video: ffmpeg failed or is not installed (apt install ffmpeg; exit status " +
        std::to_string(rc) + ")");
  }
  fs::rename(tmp, out);
  return out.string();
}

}  // namespace

std::vector<RenderedFrame> renderRunFrames(const nlohmann::json& run, const std::string& run_json,
                                           const LogTable& log, const std::vector<size_t>& rows,
                                           render::View view, int width, int height,
                                           const std::filesystem::path& out, bool progress) {
  const model::Model model =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  const terrain::Terrain terrain = runTerrain(run, run_json);
  render::Renderer renderer(model, terrain, render::loadVisuals(model, model::defaultUrdfPath()),
                            width, height);
  std::filesystem::create_directories(out);
  std::vector<RenderedFrame> frames;
  for (size_t row : rows) {
    const auto t0 = std::chrono::steady_clock::now();
    render::FrameState f;
    f.q = configurationAt(model, log, row);
    overlays(model, log, row, f);
    const render::Image img = renderer.render(f, view);
    char name[64];
    std::snprintf(name, sizeof name, "frame_%s_%08.3f.png", render::viewName(view),
                  log.at(row, "time_s"));
    render::writePng(img, (out / name).string());
    frames.push_back(
        {out / name,
         std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()});
    if (progress) std::cerr << "walkex render: " << name << "\n";
  }
  return frames;
}

std::string runRenderCommand(const RenderCommand& cmd) {
  if (!(cmd.every_s >= 0.0) || !std::isfinite(cmd.every_s))
    throw std::invalid_argument("--every: expected seconds ≥ 0");
  if (cmd.video && !(cmd.every_s > 0.0))
    throw std::invalid_argument("--video: expected --every S (the frames' spacing sets the rate)");
  if (cmd.video && std::system("command -v ffmpeg > /dev/null 2>&1") != 0)
    throw std::invalid_argument("--video: ffmpeg is not installed (apt install ffmpeg)");
  const render::View view = render::parseView(cmd.view);
  const auto [width, height] = parseSize(cmd.size);
  const std::filesystem::path dir(cmd.run_dir);
  const std::string run_json = (dir / "run.json").string();
  if (!std::filesystem::exists(run_json))
    throw std::invalid_argument(cmd.run_dir + ": not a run folder (no run.json)");
  const nlohmann::json run = nlohmann::json::parse(config::readFileText(run_json));
  const LogTable log = readLogCsv((dir / "log.csv").string());
  const std::vector<size_t> rows = frameRows(cmd, log);
  const std::filesystem::path out =
      cmd.out_dir.empty() ? dir / "frames" : std::filesystem::path(cmd.out_dir);
  const std::vector<RenderedFrame> frames =
      renderRunFrames(run, run_json, log, rows, view, width, height, out, cmd.progress);
  std::ostringstream report;
  std::vector<std::filesystem::path> written;
  for (const RenderedFrame& f : frames) {
    report << f.path.string() << "  (" << f.ms << " ms)\n";
    written.push_back(f.path);
  }
  if (cmd.video) {
    const double fps = std::clamp(1.0 / cmd.every_s, 1.0, 60.0);
    report << encodeVideo(written, fps,
                          out / (std::string("video_") + render::viewName(view) + ".mp4"))
           << "  (" << written.size() << " frames at " << fps << " per s)\n";
  }
  return report.str();
}

}  // namespace walkex::harness
