#include "walkex/harness/twin_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "output.hpp"
#include "walkex/harness/standing_start.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/terrain/generate.hpp"
#include "walkex/twin/simulation.hpp"
#include "walkex/twin/twin_interface.hpp"

namespace walkex::harness {
namespace {

const char* kWheelNames[twin::Simulation::kWheels] = {"LF", "RF", "LH", "RH"};

// Joint-level PD through the hydraulics: 4 rad/s on the measured joints (slow enough for the
// 30 ms dead time and 50 ms pressure lag), the holding torques fed forward; velocity joints
// steer back to the posture with 2 rad/s; wheels commanded to stand still.
void holdPosture(const model::Model& model, const model::Data& data, const StandingStart& start,
                 const interface::Measurement& m, interface::Command& command) {
  for (const model::Joint& j : model.joints()) {
    const int i = j.index;
    const double mkk = data.M(j.u_index, j.u_index);
    const double target = start.q_dropped[j.q_index];
    if (j.mode == model::ActuationMode::kTorque) {
      command.value[i] = start.efforts[i] + 16.0 * mkk * (target - m.joint_position[i]) -
                         5.6 * mkk * m.joint_velocity[i];
    } else if (j.has_encoder) {
      command.value[i] = 2.0 * (target - m.joint_position[i]);
    } else {
      command.value[i] = 0.0;  // wheels: stand still
    }
  }
}

std::string logHeader(const model::Model& model) {
  std::ostringstream log;
  log << "time_s,base_x_m,base_y_m,base_z_m,roll_rad,pitch_rad,yaw_rad,base_vx_mps,base_vy_mps,"
         "base_vz_mps";
  for (const model::Joint& j : model.joints()) log << ",q_" << j.name;
  for (const char* w : kWheelNames) log << ",fn_" << w << "_n,sinkage_" << w << "_m";
  log << "\n";
  return log.str();
}

void logRow(std::ostream& log, const model::Model& model, const twin::TwinInterface& twin,
            const interface::Measurement& m) {
  const Eigen::Vector3d rpy = baseRollPitchYaw(m.true_q);
  char row[256];
  std::snprintf(row, sizeof row, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", twin.time(),
                m.true_q[0], m.true_q[1], m.true_q[2], rpy.x(), rpy.y(), rpy.z(), m.true_u[0],
                m.true_u[1], m.true_u[2]);
  log << row;
  for (const model::Joint& j : model.joints()) log << "," << m.true_q[j.q_index];
  for (int w = 0; w < twin::Simulation::kWheels; ++w) {
    const auto& c = twin.simulation().wheelContact(w);
    log << "," << c.normal_force << "," << c.sinkage;
  }
  log << "\n";
}

/// run.json's metrics of the hold: the final pose and speed, the wheels' forces and sinkage.
nlohmann::json holdMetrics(const model::Model& model, const twin::TwinInterface& twin,
                           const interface::Measurement& m, double realtime_factor) {
  nlohmann::json metrics;
  metrics["realtime_factor"] = realtime_factor;
  const Eigen::Vector3d rpy = baseRollPitchYaw(m.true_q);
  metrics["final_base_pose"] = {{"x_m", m.true_q[0]},   {"y_m", m.true_q[1]},
                                {"z_m", m.true_q[2]},   {"roll_rad", rpy.x()},
                                {"pitch_rad", rpy.y()}, {"yaw_rad", rpy.z()}};
  metrics["base_speed_final_mps"] = m.true_u.head<3>().norm();
  double total = 0.0;
  for (int w = 0; w < twin::Simulation::kWheels; ++w) {
    const auto& c = twin.simulation().wheelContact(w);
    metrics["wheel_normal_force_n"][kWheelNames[w]] = c.normal_force;
    metrics["wheel_sinkage_m"][kWheelNames[w]] = c.sinkage;
    total += c.normal_force;
  }
  metrics["total_normal_force_over_weight"] = total / (model.totalMass() * 9.81);
  metrics["crashed"] = twin.simulation().crashed();  // base, cabin or shovel touched the terrain
  return metrics;
}

}  // namespace

std::string runTwinCommand(const TwinCommand& cmd, bool* crashed) {
  if (!(cmd.duration_s > 0.0 && cmd.duration_s <= 3600.0))
    throw std::invalid_argument("--duration: expected a number of seconds in (0, 3600], not " +
                                std::to_string(cmd.duration_s));
  const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  const model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  const terrain::Terrain terrain =
      terrain::generate(terrain::loadTerrainSpec(cmd.terrain_path), cmd.seed);

  const StandingStart start = settleStanding(model, terrain);
  twin::TwinOptions options;
  options.sensors.seed = cmd.seed;
  twin::TwinInterface twin(model, machine, terrain, options);
  twin.reset(start.q, Eigen::VectorXd::Zero(model.nu()), &start.efforts, &start.soil);

  model::Data data(model);
  model::forwardKinematics(model, data, start.q);
  model::massMatrix(model, data);
  interface::Measurement m(model);
  interface::Command command(model);
  std::ostringstream log;
  log << logHeader(model);
  const double period = 1.0 / cmd.control_rate;
  const int ticks = static_cast<int>(std::lround(cmd.duration_s * cmd.control_rate));
  const auto wall0 = std::chrono::steady_clock::now();
  for (int k = 0; k < ticks; ++k) {
    twin.read(m);
    holdPosture(model, data, start, m, command);
    twin.write(command);
    twin.advance(period);
    logRow(log, model, twin, m);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  twin.read(m);
  nlohmann::json run;
  run["command"] = "twin";
  run["terrain"] = cmd.terrain_path;
  run["seed"] = cmd.seed;
  run["duration_s"] = cmd.duration_s;
  run["control_rate_hz"] = cmd.control_rate;
  run["physics_rate_hz"] = 1.0 / twin.simulation().timeStep();
  run["metrics"] = holdMetrics(model, twin, m, cmd.duration_s / wall);
  const double total = run["metrics"]["total_normal_force_over_weight"].get<double>();

  std::filesystem::create_directories(cmd.out_dir);
  const auto out = [&](const char* name) {
    return (std::filesystem::path(cmd.out_dir) / name).string();
  };
  writeAtomically(out("log.csv"), log.str());
  writeAtomically(out("run.json"), run.dump(2) + "\n");
  std::ostringstream os;
  os << "twin on " << cmd.terrain_path << " (seed " << cmd.seed << "): " << cmd.duration_s
     << " s in " << wall << " s (" << cmd.duration_s / wall << "× real time); final base speed "
     << m.true_u.head<3>().norm() << " m/s; wheel force / weight " << total
     << (twin.simulation().crashed() ? "; CRASHED (body on the ground)" : "") << " → "
     << cmd.out_dir << "/\n";
  if (crashed) *crashed = twin.simulation().crashed();
  return os.str();
}

}  // namespace walkex::harness
