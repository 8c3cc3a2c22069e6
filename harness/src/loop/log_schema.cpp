#include "walkex/harness/log_schema.hpp"

#include <charconv>
#include <stdexcept>

#include "walkex/interface/reference.hpp"

namespace walkex::harness {

std::string jointPositionColumn(const model::Joint& j) {
  return "q_" + j.name + (j.type == model::JointType::kPrismatic ? "_m" : "_rad");
}

namespace {

/// The unit suffix of a joint's command column (N·m, N, rad/s or m/s by its actuation mode).
std::string jointCommandColumn(const model::Joint& j) {
  const bool prismatic = j.type == model::JointType::kPrismatic;
  const char* unit = j.mode == model::ActuationMode::kTorque ? (prismatic ? "_N" : "_Nm")
                                                             : (prismatic ? "_mps" : "_radps");
  return "cmd_" + j.name + unit;
}

}  // namespace

std::vector<std::string> logColumns(const model::Model& model, unsigned groups) {
  std::vector<std::string> c = {
      "time_s",       "base_x_m",   "base_y_m", "base_z_m", "base_roll_rad", "base_pitch_rad",
      "base_yaw_rad", "ref_x_m",    "ref_y_m",  "ref_z_m",  "ref_roll_rad",  "ref_pitch_rad",
      "ref_yaw_rad",  "ref_time_s", "pace",     "tick_us",  "wbc_us"};
  for (const model::Joint& j : model.joints()) c.push_back(jointPositionColumn(j));
  for (const model::Joint& j : model.joints()) c.push_back(jointCommandColumn(j));
  for (const char* l : interface::kLegNames) c.push_back(std::string("stance_") + l);
  if (groups & static_cast<unsigned>(LogGroup::kContacts)) {
    // The wheel–soil contact: in soft ground the traction sits at its shear limit and the
    // compaction resistance can match it — what a run's lag in mud is made of
    // (docs/plan-decisions.md).
    for (const char* l : interface::kLegNames)
      for (const char* q : {"fn_", "traction_", "shear_limit_", "slip_", "resistance_"})
        c.push_back(std::string(q) + l + (std::string(q) == "slip_" ? "" : "_N"));
    // Where each wheel meets the ground (its lowest rim point's height): which wheel met what.
    for (const char* l : interface::kLegNames) c.push_back(std::string("contact_z_") + l + "_m");
    // And where on the ground, for the wheel tracks and support polygons from above.
    for (const char* l : interface::kLegNames)
      for (const char* a : {"contact_x_", "contact_y_"}) c.push_back(std::string(a) + l + "_m");
  }
  if (groups & static_cast<unsigned>(LogGroup::kEstimate)) {
    for (const char* e :
         {"est_err_x_m", "est_err_y_m", "est_err_z_m", "est_err_rx_rad", "est_err_ry_rad",
          "est_err_rz_rad", "est_err_vx_mps", "est_err_vy_mps", "est_err_vz_mps", "est_nees",
          "est_nees_pos", "est_nees_att", "est_nees_vel"})
      c.push_back(e);
  }
  if (groups & static_cast<unsigned>(LogGroup::kRealtime)) {
    for (const char* e : {"mono_s", "est_us", "late_us", "est_sigma_pos_m", "link", "hold"})
      c.push_back(e);
  }
  return c;
}

void appendCsvRow(const LogRow& row, size_t columns, std::string& out) {
  if (row.n != static_cast<int>(columns) || row.n > LogRow::kMaxColumns)
    throw std::logic_error("log row of " + std::to_string(row.n) + " values for " +
                           std::to_string(columns) + " columns");
  char buf[32];
  for (int i = 0; i < row.n; ++i) {
    if (i) out.push_back(',');
    const auto r = std::to_chars(buf, buf + sizeof buf, row.v[static_cast<size_t>(i)]);
    out.append(buf, r.ptr);
  }
  out.push_back('\n');
}

std::string csvHeader(const std::vector<std::string>& columns) {
  std::string h;
  for (size_t i = 0; i < columns.size(); ++i) (h += i ? "," : "") += columns[i];
  return h + "\n";
}

}  // namespace walkex::harness
