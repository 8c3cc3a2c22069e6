#include "walkex/harness/rehearsal_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "../output.hpp"
#include "../run_metrics.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/plan_file.hpp"

namespace walkex::harness {
namespace {

namespace fs = std::filesystem;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::string path;
  int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(path + ":1: no column '" + name + "'");
    return static_cast<int>(it - header.begin());
  }
};

Table readCsv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  Table t;
  t.path = path.string();
  std::string line, cell;
  if (!std::getline(in, line))
    throw std::runtime_error(t.path + ":1: empty, expected a CSV header");
  std::stringstream hs(line);
  while (std::getline(hs, cell, ',')) t.header.push_back(cell);
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<double> row;
    row.reserve(t.header.size());
    std::stringstream ls(line);
    while (std::getline(ls, cell, ',')) {
      char* end = nullptr;
      row.push_back(std::strtod(cell.c_str(), &end));
      if (end == cell.c_str())
        throw std::runtime_error(t.path + ":" + std::to_string(n) + ": column " +
                                 std::to_string(row.size()) + ": expected a number, got '" + cell +
                                 "'");
    }
    // The last line of a killed run may be cut short: it is left out, every other one must be
    // whole.
    if (row.size() != t.header.size()) {
      if (in.peek() == EOF) break;
      throw std::runtime_error(t.path + ":" + std::to_string(n) + ": " +
                               std::to_string(row.size()) + " columns, expected " +
                               std::to_string(t.header.size()));
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

nlohmann::json readJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

/// The truth's (q, u) at monotonic time t: linear between its 100 Hz samples, the quaternion
/// renormalised.
void truthAt(const Table& truth, int q0, int nq, int nu, double t, Eigen::VectorXd& q,
             Eigen::VectorXd& u) {
  const auto& rows = truth.rows;
  const auto it = std::lower_bound(rows.begin(), rows.end(), t,
                                   [](const std::vector<double>& r, double v) { return r[0] < v; });
  const size_t hi = std::clamp<size_t>(static_cast<size_t>(it - rows.begin()), 1, rows.size() - 1),
               lo = hi - 1;
  const double s =
      std::clamp((t - rows[lo][0]) / std::max(1e-9, rows[hi][0] - rows[lo][0]), 0.0, 1.0);
  for (int i = 0; i < nq; ++i) q[i] = (1 - s) * rows[lo][q0 + i] + s * rows[hi][q0 + i];
  for (int i = 0; i < nu; ++i) u[i] = (1 - s) * rows[lo][q0 + nq + i] + s * rows[hi][q0 + nq + i];
  q.segment<4>(3).normalize();
}

/// The real-time figures, reported beside the verdict (the goals: lateness p99 ≤ 1 ms, ≤ 0.1 %
/// misses).
void addRealtimeFigures(const nlohmann::json& field_run, const nlohmann::json& ecu,
                        nlohmann::json& r) {
  if (field_run.contains("timing")) {
    const auto& t = field_run["timing"];
    r["timing"] = t;
    r["timing_goals_met"] =
        t.value("tick_lateness_ms_p99", 1e9) <= 1.0 && t.value("deadline_miss_ratio", 1.0) <= 0.001;
  }
  if (field_run.contains("realtime")) r["realtime"] = field_run["realtime"];
  r["ecu"] = {{"late_steps", ecu.value("late_steps", -1)},
              {"max_lateness_ms", ecu.value("max_lateness_ms", -1.0)},
              {"events", ecu.value("events", nlohmann::json::array())}};
}

/// Files cut short: a truth that no longer covers every maneuver tick would judge only the ticks
/// it still covers; a log with fewer rows than the field run wrote.
void coverageFailures(int outside, int judged, const Table& truth, const Table& log,
                      const nlohmann::json& field_run, nlohmann::json& failures) {
  if (outside > 0)
    failures.push_back(std::to_string(outside) + " of " + std::to_string(judged + outside) +
                       " maneuver ticks lie outside " + truth.path + "'s time span (" +
                       std::to_string(truth.rows.front()[0]) + " to " +
                       std::to_string(truth.rows.back()[0]) +
                       " s): cut short, or another rehearsal's; they cannot be judged");
  const auto logged = field_run.find("log");
  if (logged != field_run.end() && logged->contains("rows") &&
      static_cast<long>(log.rows.size()) < (*logged)["rows"].get<long>())
    failures.push_back(log.path + ": " + std::to_string(log.rows.size()) + " rows, run.json says " +
                       std::to_string((*logged)["rows"].get<long>()) + " were written: cut short");
}

}  // namespace

nlohmann::json rehearsalReport(const RehearsalReportCommand& cmd) {
  const Scenario sc = loadScenario(resolveScenario(cmd.scenario_path, "--scenario"));
  const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  const model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  const fs::path field(cmd.field_dir), sim(cmd.sim_dir);
  const nlohmann::json field_run = readJson(field / "run.json"), ecu = readJson(sim / "ecu.json");
  const Table log = readCsv(field / "log.csv"), truth = readCsv(sim / "truth.csv");
  const interface::Reference reference =
      plan::readPlanCsv((field / "reference.csv").string(), model);
  if (truth.rows.size() < 2) throw std::runtime_error(truth.path + ": fewer than two samples");
  const int nq = model.nq(), nu = model.nu(), q0 = truth.column("q0");
  if (truth.column("u" + std::to_string(nu - 1)) != q0 + nq + nu - 1)
    throw std::runtime_error(truth.path + ":1: expected q0…q" + std::to_string(nq - 1) + ", u0…u" +
                             std::to_string(nu - 1));
  const int c_mono = log.column("mono_s"), c_hold = log.column("hold"),
            c_tick = log.column("tick_us");
  const int c_x = log.column("base_x_m"), c_yaw = log.column("base_yaw_rad");
  const int c_ref_t = log.column("ref_time_s");  // the reference clock's time: the plan's, paced

  RunMetrics metrics(model);
  interface::ReferencePoint ref(model);
  Eigen::VectorXd q(nq), u(nu);
  const double period = reference.period();
  double est_pos_sq = 0.0, est_yaw_sq = 0.0;
  int n = 0, outside = 0;
  const double t_first = truth.rows.front()[0], t_last = truth.rows.back()[0];
  for (const auto& row : log.rows) {
    if (row[c_hold] != 0.0) continue;  // the controlled stop is not the maneuver
    const double mono = row[c_mono];
    if (mono < t_first || mono > t_last) {
      ++outside;
      continue;
    }
    truthAt(truth, q0, nq, nu, mono, q, u);
    reference.sample(row[c_ref_t], ref);
    metrics.add(q, u, ref, period, row[c_tick], !reference.ended(row[c_ref_t]));
    est_pos_sq +=
        (Eigen::Vector3d(row[c_x], row[c_x + 1], row[c_x + 2]) - q.head<3>()).squaredNorm();
    est_yaw_sq += std::pow(std::remainder(row[c_yaw] - baseRollPitchYaw(q).z(), 2 * M_PI), 2);
    ++n;
  }
  if (n == 0)
    throw std::runtime_error(log.path + ": no tick of the maneuver lies within " + truth.path +
                             "'s time span: not the same rehearsal?");

  nlohmann::json r;
  r["command"] = "rehearsal-report";
  r["scenario"] = sc.source;
  r["field_dir"] = cmd.field_dir;
  r["sim_dir"] = cmd.sim_dir;
  r["ticks_judged"] = n;
  r["ticks_outside_truth"] = outside;
  r["metrics"] = metrics.finish(ecu.value("crashed", false), n * period, n * period);
  r["metrics"]["est_pos_err_rms_m"] = std::sqrt(est_pos_sq / n);
  r["metrics"]["est_yaw_err_rms_deg"] = std::sqrt(est_yaw_sq / n) * 180.0 / M_PI;
  nlohmann::json failures = nlohmann::json::array();
  if (r["metrics"]["fell"].get<bool>())
    failures.push_back("fell: the machine tipped over or its body hit the ground");
  coverageFailures(outside, n, truth, log, field_run, failures);
  const std::string stop = field_run.value("stop_reason", "?");
  if (stop != "plan_end")
    failures.push_back("the field run ended by " + stop + ", not at the plan's end");
  nlohmann::json unchecked = nlohmann::json::array();
  applyPassLimits(sc.pass, r["metrics"], failures, unchecked);
  r["passed"] = failures.empty();
  r["failures"] = failures;
  if (!unchecked.empty()) r["unchecked"] = unchecked;
  addRealtimeFigures(field_run, ecu, r);
  writeAtomically(cmd.out.empty() ? (field / "rehearsal.json").string() : cmd.out,
                  r.dump(2) + "\n");
  return r;
}

}  // namespace walkex::harness
