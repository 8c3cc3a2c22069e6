#include "walkex/plan/plan_file.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "walkex/model/center_of_mass.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"

namespace walkex::plan {
namespace {

/// Written to a temporary, then renamed: a failed write leaves what was there.
void writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(path + ": cannot write");
  }
  std::filesystem::rename(tmp, path);
}

std::vector<std::string> header(const model::Model& model) {
  std::vector<std::string> h = {"t",       "base_x",  "base_y",  "base_z",
                                "base_qx", "base_qy", "base_qz", "base_qw"};
  for (const model::Joint& j : model.joints()) h.push_back("q_" + j.name);
  for (const char* n : {"base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"})
    h.push_back(n);
  for (const model::Joint& j : model.joints()) h.push_back("u_" + j.name);
  for (const char* l : interface::kLegNames) {
    for (const char* a : {"x", "y", "z"}) h.push_back(std::string("wheel_") + l + "_" + a);
    for (const char* a : {"vx", "vy", "vz"}) h.push_back(std::string("wheel_") + l + "_" + a);
    h.push_back(std::string("stance_") + l);
  }
  for (const char* n :
       {"shovel_x", "shovel_y", "shovel_z", "shovel_qx", "shovel_qy", "shovel_qz", "shovel_qw",
        "shovel_vx", "shovel_vy", "shovel_vz", "shovel_wx", "shovel_wy", "shovel_wz"})
    h.push_back(n);
  return h;
}

}  // namespace

void writePlanCsv(const std::string& path, const model::Model& model,
                  const interface::Reference& ref) {
  std::ostringstream os;
  const auto h = header(model);
  for (size_t i = 0; i < h.size(); ++i) os << (i ? "," : "") << h[i];
  // After the reference's own columns, what a reader of the plan wants and the reference does not
  // carry: the machine's CoM (for its stability margin). readPlanCsv reads the columns it knows.
  os << ",com_x,com_y,com_z\n";
  model::Data data(model);
  // Every double in its shortest form that reads back exactly: a plan tracked from this file is
  // the plan. (At 9 digits a stepping run in clay tracked 1.5 cm differently:
  // docs/plan-decisions.md.)
  char buf[32];
  const auto number = [&](double v) {
    os.write(buf, std::to_chars(buf, buf + sizeof buf, v).ptr - buf);
  };
  const auto put = [&](double v) {
    os << ',';
    number(v);
  };
  // Every sample of the grid: a held or repeating reference (a stand, a stopped drive) is
  // written out to its end, as long as it lasts.
  for (long k = 0; k < ref.sampleCount(); ++k) {
    const interface::ReferencePoint& p = ref.sampleAt(k);
    number(ref.startTime() + ref.period() * static_cast<double>(k));
    for (int i = 0; i < 7; ++i) put(p.q[i]);
    for (const model::Joint& j : model.joints()) put(p.q[j.q_index]);
    for (int i = 0; i < 6; ++i) put(p.u[i]);
    for (const model::Joint& j : model.joints()) put(p.u[j.u_index]);
    for (int l = 0; l < interface::kLegs; ++l) {
      for (int a = 0; a < 3; ++a) put(p.wheel_position[l][a]);
      for (int a = 0; a < 3; ++a) put(p.wheel_velocity[l][a]);
      put(p.stance[l] ? 1.0 : 0.0);
    }
    for (int a = 0; a < 3; ++a) put(p.shovel_position[a]);
    put(p.shovel_orientation.x());
    put(p.shovel_orientation.y());
    put(p.shovel_orientation.z());
    put(p.shovel_orientation.w());
    for (int a = 0; a < 6; ++a) put(p.shovel_twist[a]);
    model::forwardKinematics(model, data, p.q);
    model::centerOfMass(model, data);
    for (int a = 0; a < 3; ++a) put(data.com[a]);
    os << "\n";
  }
  writeAtomically(path, os.str());
}

namespace {

constexpr double kPlanValueLimit = 1e6;

/// A row the machine could be asked for: its time on the uniform grid t0 + n·dt (increasing), a
/// unit base quaternion, every joint within its limits.
void checkPlanRow(const std::string& path, int row, const model::Model& model,
                  const interface::ReferencePoint& p, size_t n, double t0, double dt) {
  const std::string at = path + ":" + std::to_string(row) + ": ";
  if (n >= 1 && !(dt > 0.0))
    throw std::runtime_error(at + "t: expected increasing times, got " + std::to_string(p.t) +
                             " after " + std::to_string(t0));
  const double expected = t0 + static_cast<double>(n) * dt;
  if (n >= 2 && !(std::abs(p.t - expected) <= 1e-6))
    throw std::runtime_error(at + "t: expected " + std::to_string(expected) +
                             " (uniform times, every " + std::to_string(dt) + " s), got " +
                             std::to_string(p.t));
  const double norm = p.q.segment<4>(3).norm();
  if (!(std::abs(norm - 1.0) <= 1e-3))
    throw std::runtime_error(at + "base_qx..base_qw: expected a unit quaternion, its norm is " +
                             std::to_string(norm));
  for (const model::Joint& j : model.joints()) {
    if (j.continuous) continue;
    const double q = p.q[j.q_index];
    constexpr double kSlack = 1e-3;  // a plan meets its limits to the solver's tolerance
    if (!(q >= j.limits.lower - kSlack && q <= j.limits.upper + kSlack))
      throw std::runtime_error(at + "q_" + j.name + ": " + std::to_string(q) +
                               " is outside the joint's limits [" + std::to_string(j.limits.lower) +
                               ", " + std::to_string(j.limits.upper) + "]");
  }
}

}  // namespace

interface::Reference readPlanCsv(const std::string& path, const model::Model& model) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  // A plan edited elsewhere may come with CRLF line ends.
  const auto next = [&](std::string& l) {
    if (!std::getline(in, l)) return false;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    return true;
  };
  next(line);
  const auto h = header(model);
  {
    std::stringstream ss(line);
    std::string cell;
    for (size_t i = 0; i < h.size(); ++i) {
      if (!std::getline(ss, cell, ',') || cell != h[i])
        throw std::runtime_error(path + ":1: column " + std::to_string(i + 1) + ": expected '" +
                                 h[i] + "', got '" + cell + "' (a plan for another model?)");
    }
  }
  std::vector<interface::ReferencePoint> pts;
  double t0 = 0.0, dt = 0.01;
  int row = 1;
  std::vector<double> v(h.size());
  while (next(line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    for (size_t i = 0; i < h.size(); ++i) {
      if (!std::getline(ss, cell, ','))
        throw std::runtime_error(path + ":" + std::to_string(row) + ": column " +
                                 std::to_string(i + 1) + " (" + h[i] + "): missing");
      try {
        size_t used = 0;
        v[i] = std::stod(cell, &used);
        if (used != cell.size()) throw std::invalid_argument(cell);
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(row) + ": column " +
                                 std::to_string(i + 1) + " (" + h[i] +
                                 "): expected a number, got '" + cell + "'");
      }
      // Nothing a machine can be asked for is beyond 1e6 in any unit here (m, rad, m/s).
      if (!(std::abs(v[i]) <= kPlanValueLimit))
        throw std::runtime_error(path + ":" + std::to_string(row) + ": " + h[i] +
                                 ": expected a finite number within ±1e6, got '" + cell + "'");
    }
    interface::ReferencePoint p(model);
    size_t k = 0;
    p.t = v[k++];
    for (int i = 0; i < 7; ++i) p.q[i] = v[k++];
    for (const model::Joint& j : model.joints()) p.q[j.q_index] = v[k++];
    for (int i = 0; i < 6; ++i) p.u[i] = v[k++];
    for (const model::Joint& j : model.joints()) p.u[j.u_index] = v[k++];
    for (int l = 0; l < interface::kLegs; ++l) {
      for (int a = 0; a < 3; ++a) p.wheel_position[l][a] = v[k++];
      for (int a = 0; a < 3; ++a) p.wheel_velocity[l][a] = v[k++];
      p.stance[l] = v[k++] > 0.5;
    }
    for (int a = 0; a < 3; ++a) p.shovel_position[a] = v[k++];
    p.shovel_orientation = Eigen::Quaterniond(v[k + 3], v[k], v[k + 1], v[k + 2]);
    k += 4;
    for (int a = 0; a < 6; ++a) p.shovel_twist[a] = v[k++];
    if (pts.empty()) t0 = p.t;
    // A control period is a whole number of nanoseconds; the difference of two times is not
    // (1.01 − 1.0 is 0.01 + 9e-18), and a plan read back must run at the period it was made at.
    if (pts.size() == 1) dt = std::round((p.t - t0) * 1e9) / 1e9;
    checkPlanRow(path, row, model, p, pts.size(), t0, dt);
    pts.push_back(p);
  }
  if (pts.empty()) throw std::runtime_error(path + ": no samples");
  return interface::Reference(t0, dt, std::move(pts));
}

void writePlanNodes(const std::string& path, const Eigen::MatrixXd& x, const Eigen::MatrixXd& xd,
                    double duration_s, const nlp::Duals* duals) {
  nlohmann::json j;
  j["coordinates"] = x.rows();
  j["nodes"] = x.cols();
  j["duration_s"] = duration_s;
  const auto columns = [](const Eigen::MatrixXd& m) {
    nlohmann::json a = nlohmann::json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k)
      a.push_back(std::vector<double>(m.col(k).data(), m.col(k).data() + m.rows()));
    return a;
  };
  j["x"] = columns(x);
  j["xd"] = columns(xd);
  if (duals != nullptr && !duals->empty()) {
    const auto list = [](const Eigen::VectorXd& v) {
      return std::vector<double>(v.data(), v.data() + v.size());
    };
    j["multipliers"] = {{"bounds_lower", list(duals->lower)},
                        {"bounds_upper", list(duals->upper)},
                        {"constraints", list(duals->constraints)}};
  }
  writeAtomically(path, j.dump() + "\n");
}

double readPlanNodes(const std::string& path, Eigen::MatrixXd& x, Eigen::MatrixXd& xd,
                     nlp::Duals* duals) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const int rows = j.at("coordinates").get<int>(), cols = j.at("nodes").get<int>();
    for (const char* key : {"x", "xd"}) {
      const nlohmann::json& a = j.at(key);
      Eigen::MatrixXd& m = std::string(key) == "x" ? x : xd;
      if (!a.is_array() || static_cast<int>(a.size()) != cols)
        throw std::runtime_error(path + ": " + key + ": expected " + std::to_string(cols) +
                                 " nodes");
      m.resize(rows, cols);
      for (int k = 0; k < cols; ++k) {
        const std::vector<double> v = a[static_cast<size_t>(k)].get<std::vector<double>>();
        if (static_cast<int>(v.size()) != rows)
          throw std::runtime_error(path + ": " + key + "[" + std::to_string(k) + "]: expected " +
                                   std::to_string(rows) + " coordinates");
        m.col(k) = Eigen::Map<const Eigen::VectorXd>(v.data(), rows);
      }
    }
    if (duals != nullptr) {
      *duals = {};
      if (j.contains("multipliers")) {
        const nlohmann::json& mj = j["multipliers"];
        const auto read = [&](const char* key, Eigen::VectorXd& v) {
          if (!mj.contains(key) || !mj[key].is_array())
            throw std::runtime_error(path + ": multipliers." + key +
                                     ": expected an array of numbers");
          const std::vector<double> a = mj[key].get<std::vector<double>>();
          v = Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
        };
        read("bounds_lower", duals->lower);
        read("bounds_upper", duals->upper);
        read("constraints", duals->constraints);
        if (duals->lower.size() != static_cast<Eigen::Index>(rows) * cols * 2 ||
            duals->upper.size() != duals->lower.size())
          throw std::runtime_error(
              path + ": multipliers: expected " + std::to_string(2 * rows * cols) +
              " bound multipliers each (the nodes' values and rates), got " +
              std::to_string(duals->lower.size()) + " and " + std::to_string(duals->upper.size()));
      }
    }
    if (!j.contains("duration_s")) return 0.0;
    const double duration = j["duration_s"].get<double>();
    if (!(duration > 0.0))
      throw std::runtime_error(path + ": duration_s: expected a positive duration, got " +
                               j["duration_s"].dump());
    return duration;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not a plan_nodes.json written by `walkex plan` (" +
                             e.what() + ")");
  }
}

}  // namespace walkex::plan
