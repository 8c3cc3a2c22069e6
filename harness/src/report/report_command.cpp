#include "walkex/harness/report_command.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "../output.hpp"
#include "../render_frames.hpp"
#include "../run/log_reader.hpp"
#include "walkex/common/config/yaml_reader.hpp"
#include "walkex/harness/pass_limit.hpp"
#include "walkex/harness/plot_command.hpp"
#include "walkex/harness/run_command.hpp"

namespace walkex::harness {
namespace {

namespace fs = std::filesystem;

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned a = static_cast<unsigned char>(bytes[i]);
    const unsigned b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const unsigned c = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const unsigned v = (a << 16) | (b << 8) | c;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return out;
}

/// A PNG file as an <img> the page carries itself.
std::string image(const fs::path& png, const std::string& alt) {
  std::ifstream in(png, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return "<img alt=\"" + markupEscape(alt) + "\" src=\"data:image/png;base64," +
         base64(bytes.str()) + "\">";
}

std::string value(const nlohmann::json& v) {
  if (v.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v.get<double>());
    return b;
  }
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string page(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
         markupEscape(title) +
         "</title><style>body{font:14px/1.4 sans-serif;margin:2em;max-width:1100px}"
         "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px;"
         "text-align:left}.pass{color:#080}.fail{color:#b00}img{max-width:100%;margin:4px 0}"
         ".frames img{width:32%}code{background:#f4f4f4}</style></head><body>\n<h1>" +
         markupEscape(title) + "</h1>\n" + body + "</body></html>\n";
}

std::string verdict(bool passed) {
  return std::string("<p class=\"") + (passed ? "pass\">PASSED" : "fail\">FAILED") + "</p>\n";
}

/// The log row the page shows as the worst moment: the largest error of the first failing
/// limit's kind (attitude, height or position), the largest attitude error when none failed.
size_t worstRow(const LogTable& log, const nlohmann::json& run, std::string& why) {
  std::string failing;
  for (const auto& f : run.value("failures", nlohmann::json::array())) {
    failing = f.get<std::string>();
    break;
  }
  const auto error = [&](size_t r) {
    const double er = log.at(r, "base_roll_rad") - log.at(r, "ref_roll_rad");
    const double ep = log.at(r, "base_pitch_rad") - log.at(r, "ref_pitch_rad");
    if (failing.find("height") != std::string::npos)
      return std::abs(log.at(r, "base_z_m") - log.at(r, "ref_z_m"));
    if (failing.find("xy") != std::string::npos || failing.find("slip") != std::string::npos)
      return std::hypot(log.at(r, "base_x_m") - log.at(r, "ref_x_m"),
                        log.at(r, "base_y_m") - log.at(r, "ref_y_m"));
    return std::max(std::abs(er), std::abs(ep));
  };
  why = failing.empty() ? "the largest attitude error"
                        : "the largest error of the first failure (" + failing + ")";
  size_t worst = 0;
  for (size_t r = 0; r < log.rows.size(); ++r)
    if (error(r) > error(worst)) worst = r;
  return worst;
}

/// The scenario's pass limits against the run's values (run.json keeps the scenario as read).
std::string limitsTable(const nlohmann::json& run) {
  const nlohmann::json pass =
      run.contains("configuration")
          ? run["configuration"]["values"]["scenario"].value("pass", nlohmann::json::object())
          : nlohmann::json::object();
  if (pass.empty()) return "";
  std::ostringstream b;
  b << "<h2>Pass limits</h2><table><tr><th>metric</th><th>min</th><th>max</th><th>value</th>"
       "<th></th></tr>";
  const nlohmann::json& m = run.at("metrics");
  for (const auto& [k, limit] : pass.items()) {
    const bool has = m.contains(k);
    // Judged as the run judged it: one limit through applyPassLimits.
    PassLimit l;
    if (!limit["min"].is_null()) l.min = limit["min"].get<double>();
    if (!limit["max"].is_null()) l.max = limit["max"].get<double>();
    nlohmann::json failures = nlohmann::json::array(), unchecked = nlohmann::json::array();
    applyPassLimits({{k, l}}, m, failures, unchecked);
    const bool ok = has && failures.empty();
    b << "<tr><td>" << markupEscape(k) << "</td><td>"
      << (limit["min"].is_null() ? "" : value(limit["min"])) << "</td><td>"
      << (limit["max"].is_null() ? "" : value(limit["max"])) << "</td><td>"
      << (has ? value(m[k]) : "not measured") << "</td><td class=\""
      << (ok ? "pass\">ok" : "fail\">no") << "</td></tr>";
  }
  b << "</table>\n";
  return b.str();
}

std::string runBody(const fs::path& dir, const nlohmann::json& run, const fs::path& work,
                    bool progress) {
  std::ostringstream b;
  b << verdict(run.value("passed", false)) << "<p>" << markupEscape(run.value("scenario", ""))
    << " with " << markupEscape(run.value("controller", "")) << ", seed " << run.value("seed", 0)
    << ", " << value(run.value("duration_s", nlohmann::json(0.0))) << " s</p>\n";
  if (!run.value("failures", nlohmann::json::array()).empty()) {
    b << "<h2>Failures</h2><ul>";
    for (const auto& f : run["failures"])
      b << "<li>" << markupEscape(f.get<std::string>()) << "</li>";
    b << "</ul>\n";
  }
  b << limitsTable(run);
  b << "<h2>Metrics</h2><table><tr><th>metric</th><th>value</th></tr>";
  const nlohmann::json& metrics = run.at("metrics");
  for (const auto& [k, v] : metrics.items())
    b << "<tr><td>" << markupEscape(k) << "</td><td>" << markupEscape(value(v)) << "</td></tr>";
  b << "</table>\n";
  const fs::path log_path = dir / "log.csv";
  if (!fs::exists(log_path)) {
    b << "<p>No log.csv (a run written with --no-log): no plots or frames.</p>\n";
    return b.str();
  }
  const LogTable log = readLogCsv(log_path.string());
  std::string why;
  const size_t worst = worstRow(log, run, why);
  // The start, the worst moment and the end (fewer where the worst is one of the others).
  std::vector<size_t> rows = {0, worst, log.rows.size() - 1};
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  b << "<h2>Frames</h2><p>The start, the worst moment (" << markupEscape(why)
    << ", t = " << value(nlohmann::json(log.at(worst, "time_s")))
    << " s) and the end.</p><div class=\"frames\">";
  for (const RenderedFrame& f :
       renderRunFrames(run, (dir / "run.json").string(), log, rows, render::View::kChase, 640, 480,
                       work / "frames", false))
    b << image(f.path, f.path.filename().string());
  b << "</div>\n";
  PlotCommand pc{dir.string(), (work / "plots").string(), "plot/plot_run.py", "/dev/null"};
  if (progress) std::cerr << "walkex report: plotting …\n";
  const int rc_plot = runPlotCommand(pc);
  b << "<h2>Plots</h2>";
  if (rc_plot != 0) {
    b << "<p>No plots: walkex plot ended with " << rc_plot << " (3: matplotlib missing).</p>";
  } else {
    for (const char* f :
         {"attitude.png", "lf_leg.png", "wheels.png", "path.png", "commands.png", "timing.png"})
      if (fs::exists(work / "plots" / f)) b << image(work / "plots" / f, f);
  }
  return b.str();
}

/// The sweep's plots and its parameters' importance (plot_sweep.py), or why there are none.
std::string sweepPlots(const fs::path& dir, const fs::path& work) {
  fs::create_directories(work);
  PlotCommand pc{dir.string(), (work / "plots").string(), "plot/plot_sweep.py",
                 (work / "importance.txt").string()};
  const int rc = runPlotCommand(pc);
  if (rc != 0) return "<p>No plots: the sweep plot ended with " + std::to_string(rc) + ".</p>\n";
  std::ostringstream b;
  b << "<h2>What mattered</h2><p>Importance: |point-biserial correlation| between a parameter's "
       "values and pass/fail over the samples that ran through (0 where all passed or all "
       "failed).</p><table><tr><th>importance</th><th>parameter</th></tr>";
  std::ifstream in(work / "importance.txt");
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);  // "importance 0.544 terrain.features[1].height"
    std::string word, imp, key;
    if (ls >> word >> imp >> key && word == "importance")
      b << "<tr><td>" << markupEscape(imp) << "</td><td>" << markupEscape(key) << "</td></tr>";
  }
  b << "</table>\n";
  for (const char* f : {"scatter.png", "histograms.png"})
    if (fs::exists(work / "plots" / f)) b << image(work / "plots" / f, f);
  return b.str();
}

/// Failed samples shown with a frame: each costs its replay.
constexpr int kThumbnails = 4;

/// A failed sample's frame at its worst moment: the sample replayed from its flattened
/// scenario.yaml into `work` (a sweep's runs keep no log), then drawn small.
std::string thumbnail(const fs::path& run_dir, const fs::path& work) {
  try {
    RunCommand replay;
    replay.scenario_path = (run_dir / "scenario.yaml").string();
    replay.out_dir = work.string();
    const nlohmann::json run = runScenario(replay);
    const LogTable log = readLogCsv((work / "log.csv").string());
    std::string why;
    const std::vector<size_t> rows = {worstRow(log, run, why)};
    for (const RenderedFrame& f :
         renderRunFrames(run, (work / "run.json").string(), log, rows, render::View::kChase, 240,
                         180, work / "frames", false))
      return image(f.path, "sample at its worst moment: " + why);
  } catch (const std::exception& e) {
    return "<small>replay failed: " + markupEscape(e.what()) + "</small>";
  }
  return "";
}

std::string sweepBody(const nlohmann::json& sw, const fs::path& dir, const fs::path& work) {
  std::ostringstream b;
  const nlohmann::json& s = sw;
  const nlohmann::json& p = s.at("pass");
  b << verdict(p.value("passed", 0) == p.value("n", -1)) << "<p>" << p.value("passed", 0) << " of "
    << p.value("n", 0) << " passed: " << value(p.value("rate", nlohmann::json(0.0))) << " ["
    << value(p["wilson95"][0]) << ", " << value(p["wilson95"][1]) << "] (Wilson 95 %)</p>\n";
  if (s.contains("by_family")) {
    b << "<h2>By family</h2><table><tr><th>family</th><th>passed</th><th>n</th></tr>";
    for (const auto& [k, v] : s.at("by_family").items())
      b << "<tr><td>" << markupEscape(k) << "</td><td>" << v.value("passed", 0) << "</td><td>"
        << v.value("n", 0) << "</td></tr>";
    b << "</table>\n";
  }
  b << sweepPlots(dir, work);
  b << "<h2>Worst samples per limited metric</h2>";
  const nlohmann::json worst = s.value("worst", nlohmann::json::object());
  for (const auto& [metric, list] : worst.items()) {
    b << "<h3>" << markupEscape(metric)
      << "</h3><table><tr><th>sample</th><th>value</th><th>limit</th>"
      << "<th>replay</th></tr>";
    for (const auto& w : list)
      b << "<tr><td>" << w.value("index", 0) << "</td><td>" << markupEscape(value(w["value"]))
        << "</td><td>" << markupEscape(value(w["limit"])) << "</td><td><code>"
        << markupEscape(w.value("replay", "")) << "</code></td></tr>";
    b << "</table>\n";
  }
  b << "<h2>Samples that did not pass</h2><p>The first " << kThumbnails
    << " are replayed (their runs keep no log) for a frame of their worst moment.</p><table><tr>"
       "<th>sample</th><th>status</th><th>values</th><th>replay</th><th>worst moment</th></tr>";
  int thumbnails = 0;
  for (const auto& r : sw.value("samples", nlohmann::json::array())) {
    if (r.value("status", "") == "passed") continue;
    b << "<tr><td>" << r.value("index", 0) << "</td><td>" << markupEscape(r.value("status", ""))
      << "</td><td>" << markupEscape(r.value("label", "")) << "</td><td><code>"
      << markupEscape(r.value("replay", "")) << "</code></td><td>";
    // The sample's folder under this sweep's (run_dir names where it ran; the folder may move).
    const fs::path sample = dir / "runs" / std::to_string(r.value("index", 0));
    if (thumbnails < kThumbnails && r.value("status", "") == "failed" &&
        fs::exists(sample / "scenario.yaml"))
      b << thumbnail(sample, work / ("replay" + std::to_string(thumbnails)));
    ++thumbnails;
    b << "</td></tr>";
  }
  b << "</table>\n";
  return b.str();
}

std::string planBody(const nlohmann::json& plan, const fs::path& dir, const fs::path& work) {
  std::ostringstream b;
  b << verdict(plan.value("converged", plan.value("success", false)))
    << "<table><tr><th>key</th><th>value</th></tr>";
  for (const auto& [k, v] : plan.items())
    if (!v.is_object() && !v.is_array())
      b << "<tr><td>" << markupEscape(k) << "</td><td>" << markupEscape(value(v)) << "</td></tr>";
  b << "</table>\n";
  if (!fs::exists(dir / "plan.csv")) return b.str();
  PlotCommand pc{dir.string(), (work / "plots").string(), "plot/plot_plan.py", "/dev/null"};
  const int rc = runPlotCommand(pc);
  b << "<h2>Plots</h2>";
  if (rc != 0) b << "<p>No plots: the plan plot ended with " << rc << ".</p>";
  for (const char* f : {"plan_base.png", "plan_joints.png", "plan_contacts.png", "plan_path.png",
                        "plan_margins.png"})
    if (rc == 0 && fs::exists(work / "plots" / f)) b << image(work / "plots" / f, f);
  return b.str();
}

/// Two nights side by side (sweep-compare.json): each family's pass rates with Fisher's p, and
/// the metrics that are limited or moved, with Mann–Whitney's p.
std::string compareBody(const nlohmann::json& c) {
  std::ostringstream b;
  const bool regressed = c.value("regressed", false);
  b << "<p class=\"" << (regressed ? "fail\">REGRESSION" : "pass\">no regression") << "</p><p>"
    << markupEscape(c.value("base", "")) << " → " << markupEscape(c.value("new", ""))
    << " at p &lt; " << value(c.value("alpha", nlohmann::json(0.0))) << "</p>\n";
  const nlohmann::json families = c.value("families", nlohmann::json::object());
  for (const auto& [family, f] : families.items()) {
    const auto rate = [&](const char* k) {
      const nlohmann::json& p = f.at(k);
      return std::to_string(p.value("passed", 0)) + "/" + std::to_string(p.value("n", 0)) + " [" +
             value(p["wilson95"][0]) + ", " + value(p["wilson95"][1]) + "]";
    };
    b << "<h2>" << markupEscape(family) << "</h2><p>passed " << rate("pass_base") << " → "
      << rate("pass_new") << ", Fisher p = " << value(f["pass_p"])
      << (f.value("pass_regressed", false) ? " <span class=\"fail\">worse</span>" : "")
      << "</p><table><tr><th>metric</th><th>median before</th><th>median after</th><th>p</th>"
         "<th></th></tr>";
    const nlohmann::json metrics = f.value("metrics", nlohmann::json::object());
    for (const auto& [m, r] : metrics.items()) {
      const bool moved = r.value("p", 1.0) < c.value("alpha", 0.01);
      if (!r.value("limited", false) && !moved) continue;
      const bool worse = r.value("regressed", false);
      b << "<tr><td>" << markupEscape(m) << "</td><td>" << value(r["median_base"]) << "</td><td>"
        << value(r["median_new"]) << "</td><td>" << value(r["p"]) << "</td><td"
        << (worse   ? " class=\"fail\">REGRESSED"
            : moved ? ">moved"
                    : ">same")
        << "</td></tr>";
    }
    b << "</table>\n";
  }
  return b.str();
}

}  // namespace

std::string runReportCommand(const ReportCommand& cmd) {
  const fs::path dir(cmd.dir);
  const fs::path out = cmd.out.empty() ? dir / "report.html" : fs::path(cmd.out);
  const auto json = [&](const char* name) {
    return nlohmann::json::parse(config::readFileText((dir / name).string()));
  };
  // Frames and plots are made in a scratch folder and embedded; it goes when the page is done.
  const fs::path work = out.string() + ".files.tmp";
  fs::remove_all(work);
  std::string html;
  try {
    if (fs::exists(dir / "run.json")) {
      const nlohmann::json run = json("run.json");
      html = page("walkex run: " + fs::path(run.value("scenario", "")).stem().string(),
                  runBody(dir, run, work, cmd.progress));
    } else if (fs::exists(dir / "sweep.json")) {
      const nlohmann::json sw = json("sweep.json");
      const std::string name = sw.contains("sweep") ? sw["sweep"].value("name", "") : "";
      html = page("walkex sweep: " + (name.empty() ? dir.filename().string() : name),
                  sweepBody(sw, dir, work));
    } else if (fs::exists(dir / "sweep-compare.json")) {
      html = page("walkex sweep compare", compareBody(json("sweep-compare.json")));
    } else if (fs::exists(dir / "plan.json")) {
      html =
          page("walkex plan: " + dir.filename().string(), planBody(json("plan.json"), dir, work));
    } else {
      throw std::invalid_argument(cmd.dir +
                                  ": none of a run, a plan, a sweep or a comparison folder (no "
                                  "run.json, plan.json, sweep.json or sweep-compare.json)");
    }
  } catch (...) {
    fs::remove_all(work);
    throw;
  }
  fs::remove_all(work);
  writeAtomically(out.string(), html);
  return out.string();
}

}  // namespace walkex::harness
