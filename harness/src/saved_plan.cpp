// A `walkex plan` folder read back (`walkex run --plan`, the field's pre-flight): plan.json's
// summary, plan.csv against it, and where it starts. Apart from planning (plan_command.cpp): it
// needs the plan's files and the model, not the planner.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "walkex/harness/plan_command.hpp"
#include "walkex/plan/plan_file.hpp"

namespace walkex::harness {

namespace {

/// plan.json as `walkex plan` writes it: a map nested a few levels deep. Deeper is refused while
/// it is parsed (a deeply nested file would exhaust the stack where it is copied or destroyed).
nlohmann::json parsePlanJson(std::istream& in, const std::string& path) {
  constexpr int kMaxDepth = 16;
  const nlohmann::json::parser_callback_t depth = [&](int d, nlohmann::json::parse_event_t,
                                                      nlohmann::json&) {
    if (d > kMaxDepth)
      throw std::invalid_argument("--plan: " + path + ": nested deeper than " +
                                  std::to_string(kMaxDepth) + " levels: not a plan.json");
    return true;
  };
  return nlohmann::json::parse(in, depth);
}

/// What run.json keeps of a saved plan.json: its scalars and its flat maps of scalars (goal,
/// costs, self_collision …), not its lists; a run's record stays the size of a summary whatever
/// the file holds.
nlohmann::json summaryOf(const nlohmann::json& plan_json) {
  nlohmann::json s = nlohmann::json::object();
  for (const auto& [key, value] : plan_json.items()) {
    if (value.is_primitive()) {
      s[key] = value;
    } else if (value.is_object()) {
      nlohmann::json flat = nlohmann::json::object();
      for (const auto& [k, v] : value.items())
        if (v.is_primitive()) flat[k] = v;
      s[key] = flat;
    }
  }
  return s;
}

/// plan.csv as long as plan.json says, from its start time: a file cut short, or another plan's.
void checkRowsAgainstSummary(const interface::Reference& ref, const nlohmann::json& summary,
                             const std::string& csv) {
  const auto duration = summary.find("duration_s"), start = summary.find("start_time_s");
  if (duration != summary.end() && duration->is_number()) {
    const auto rows =
        static_cast<size_t>(std::floor(duration->get<double>() / ref.period() + 1e-6) + 1.0);
    if (ref.points().size() != rows)
      throw std::invalid_argument("--plan: " + csv + ": " + std::to_string(ref.points().size()) +
                                  " samples, plan.json's duration_s " +
                                  std::to_string(duration->get<double>()) + " s needs " +
                                  std::to_string(rows) + " (a file cut short?)");
  }
  if (start != summary.end() && start->is_number() &&
      !(std::abs(ref.startTime() - start->get<double>()) <= 1e-6))
    throw std::invalid_argument("--plan: " + csv + ":2: t: " + std::to_string(ref.startTime()) +
                                ", plan.json's start_time_s is " +
                                std::to_string(start->get<double>()));
}

}  // namespace

SavedPlan readSavedPlan(const std::string& dir, const model::Model& model) {
  namespace fs = std::filesystem;
  const fs::path json_path = fs::path(dir) / "plan.json", csv_path = fs::path(dir) / "plan.csv";
  for (const fs::path& p : {json_path, csv_path})
    if (!fs::exists(p))
      throw std::invalid_argument(
          "--plan: " + p.string() +
          " not found (write the folder with `walkex plan SCENARIO --out DIR`)");
  SavedPlan saved;
  std::ifstream in(json_path);
  try {
    saved.summary = parsePlanJson(in, json_path.string());
    saved.converged = saved.summary.at("converged").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("--plan: " + json_path.string() +
                                ": not a plan.json written by `walkex plan` (" + e.what() + ")");
  }
  if (const auto left = saved.summary.find("left_out");
      left != saved.summary.end() && left->is_array() && !left->empty())
    throw std::invalid_argument("--plan: " + json_path.string() + ": solved with " + left->dump() +
                                " left out (`walkex plan --leave-out`, a diagnosis): it breaks "
                                "them; plan without --leave-out to run it");
  try {
    saved.reference = plan::readPlanCsv(csv_path.string(), model);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("--plan: ") + e.what());
  }
  checkRowsAgainstSummary(saved.reference, saved.summary, csv_path.string());
  saved.summary = summaryOf(saved.summary);
  saved.summary["from"] = dir;
  return saved;
}

SavedPlan loadSavedPlan(const std::string& dir, const model::Model& model,
                        const Eigen::VectorXd& q_start) {
  SavedPlan saved = readSavedPlan(dir, model);
  const std::string csv = (std::filesystem::path(dir) / "plan.csv").string();
  const Eigen::VectorXd& q0 = saved.reference.points().front().q;
  if (q0.size() != q_start.size())
    throw std::invalid_argument("--plan: " + csv + ": not a plan for this model");
  Eigen::VectorXd d = q0 - q_start;
  if (q0.segment<4>(3).dot(q_start.segment<4>(3)) < 0.0)
    d.segment<4>(3) = q0.segment<4>(3) + q_start.segment<4>(3);  // q ≡ −q
  Eigen::Index worst = 0;
  const double off = d.cwiseAbs().maxCoeff(&worst);
  if (off > kSavedPlanStartTolerance) {
    static const char* const kBase[] = {"base_x",  "base_y",  "base_z", "base_qx",
                                        "base_qy", "base_qz", "base_qw"};
    const std::string name =
        worst < 7 ? kBase[worst] : "q_" + model.joints()[static_cast<size_t>(worst - 7)].name;
    std::ostringstream msg;
    msg << "--plan: " << csv << " starts " << off << " off where this scenario's machine stands ("
        << name << ": " << q0[worst] << " against " << q_start[worst] << "; at most "
        << kSavedPlanStartTolerance
        << "): plan this scenario with `walkex plan SCENARIO --out DIR`";
    throw std::invalid_argument(msg.str());
  }
  return saved;
}

}  // namespace walkex::harness
