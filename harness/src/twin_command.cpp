#include "walkex/harness/twin_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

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

Eigen::Vector3d rollPitchYaw(const Eigen::VectorXd& q) {
  const Eigen::Matrix3d R = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0))};
}

/// The nominal posture dropped onto the truth terrain at the origin (wheels just touching).
Eigen::VectorXd droppedPosture(const model::Model& model, const terrain::Terrain& t) {
  model::Data data(model);
  Eigen::VectorXd q = model.nominalConfiguration();
  model::forwardKinematics(model, data, q);
  double lowest = -1e9;
  for (const char* w : kWheelNames) {
    const Eigen::Vector3d c = data.p_frame[model.frameId(std::string(w) + "_WHEEL_CENTER")];
    lowest = std::max(lowest, t.truth.height(c.x(), c.y()) - (c.z() - 0.6296));
  }
  q[2] = lowest;
  return q;
}

/// Holding torques: the machine settled for 2 s in the bare simulation under a stiff joint hold
/// (1 kHz, no actuator dynamics); what that hold applies at rest is what the legs must carry.
Eigen::VectorXd holdingEfforts(const model::Model& model, const terrain::Terrain& t, Eigen::VectorXd& q) {
  twin::Simulation sim(model, t);
  sim.setState(q, Eigen::VectorXd::Zero(model.nu()));
  model::Data data(model);
  model::forwardKinematics(model, data, q);
  model::massMatrix(model, data);
  Eigen::VectorXd qs, us, efforts(model.nJoints());
  for (int k = 0; k < 2000; ++k) {
    sim.state(qs, us);
    for (const model::Joint& j : model.joints()) {
      const double mkk = data.M(j.u_index, j.u_index);
      efforts[j.u_index - 6] = 1600.0 * mkk * (q[j.q_index] - qs[j.q_index]) - 80.0 * mkk * us[j.u_index];
    }
    sim.setJointEfforts(efforts);
    sim.step();
  }
  sim.state(qs, us);
  q = qs;
  return efforts;
}

void writeAtomically(const std::string& path, const std::string& text) {
  {
    std::ofstream o(path + ".tmp");
    o << text;
    if (!o) throw std::runtime_error(path + ": write failed");
  }
  std::filesystem::rename(path + ".tmp", path);
}

}  // namespace

std::string runTwinCommand(const TwinCommand& cmd) {
  if (!(cmd.duration_s > 0.0)) throw std::invalid_argument("--duration: expected a positive number of seconds");
  const model::MachineConfig machine = model::loadMachineConfig(model::defaultMachinePath());
  const model::Model model = model::loadModel(model::defaultUrdfPath(), machine);
  const terrain::Terrain terrain = terrain::generate(terrain::loadTerrainSpec(cmd.terrain_path), cmd.seed);

  const Eigen::VectorXd q_nominal = droppedPosture(model, terrain);
  Eigen::VectorXd q_start = q_nominal;
  const Eigen::VectorXd hold = holdingEfforts(model, terrain, q_start);

  twin::TwinOptions options;
  options.sensors.seed = cmd.seed;
  twin::TwinInterface twin(model, machine, terrain, options);
  twin.reset(q_start, Eigen::VectorXd::Zero(model.nu()), &hold);

  // Joint-level PD through the hydraulics: 4 rad/s on the measured joints (slow enough for the
  // 30 ms dead time and 50 ms pressure lag), the holding torques fed forward; velocity joints
  // steer back to the posture with 2 rad/s; wheels commanded to stand still.
  model::Data data(model);
  model::forwardKinematics(model, data, q_start);
  model::massMatrix(model, data);
  interface::Measurement m(model);
  interface::Command command(model);
  std::ostringstream log;
  log << "time_s,base_x_m,base_y_m,base_z_m,roll_rad,pitch_rad,yaw_rad,base_vx_mps,base_vy_mps,base_vz_mps";
  for (const model::Joint& j : model.joints()) log << ",q_" << j.name;
  for (const char* w : kWheelNames) log << ",fn_" << w << "_n,sinkage_" << w << "_m";
  log << "\n";
  const double period = 1.0 / cmd.control_rate;
  const int ticks = static_cast<int>(std::lround(cmd.duration_s * cmd.control_rate));
  const auto wall0 = std::chrono::steady_clock::now();
  for (int k = 0; k < ticks; ++k) {
    twin.read(m);
    for (const model::Joint& j : model.joints()) {
      const int i = j.u_index - 6;
      const double mkk = data.M(j.u_index, j.u_index);
      if (j.mode == model::ActuationMode::kTorque) {
        command.value[i] = hold[i] + 16.0 * mkk * (q_nominal[j.q_index] - m.joint_position[i]) -
                           5.6 * mkk * m.joint_velocity[i];
      } else if (j.has_encoder) {
        command.value[i] = 2.0 * (q_nominal[j.q_index] - m.joint_position[i]);
      } else {
        command.value[i] = 0.0;  // wheels: stand still
      }
    }
    twin.write(command);
    twin.advance(period);
    const Eigen::Vector3d rpy = rollPitchYaw(m.true_q);
    char row[256];
    std::snprintf(row, sizeof row, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", twin.time(), m.true_q[0],
                  m.true_q[1], m.true_q[2], rpy.x(), rpy.y(), rpy.z(), m.true_u[0], m.true_u[1], m.true_u[2]);
    log << row;
    for (const model::Joint& j : model.joints()) log << "," << m.true_q[j.q_index];
    for (int w = 0; w < twin::Simulation::kWheels; ++w) {
      const auto& c = twin.simulation().wheelContact(w);
      log << "," << c.normal_force << "," << c.sinkage;
    }
    log << "\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  twin.read(m);
  nlohmann::json run;
  run["command"] = "twin";
  run["terrain"] = cmd.terrain_path;
  run["seed"] = cmd.seed;
  run["duration_s"] = cmd.duration_s;
  run["control_rate_hz"] = cmd.control_rate;
  run["physics_rate_hz"] = 1.0 / twin.simulation().timeStep();
  auto& metrics = run["metrics"];
  metrics["realtime_factor"] = cmd.duration_s / wall;
  const Eigen::Vector3d rpy = rollPitchYaw(m.true_q);
  metrics["final_base_pose"] = {{"x_m", m.true_q[0]}, {"y_m", m.true_q[1]}, {"z_m", m.true_q[2]},
                                {"roll_rad", rpy.x()}, {"pitch_rad", rpy.y()}, {"yaw_rad", rpy.z()}};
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

  std::filesystem::create_directories(cmd.out_dir);
  const auto out = [&](const char* name) { return (std::filesystem::path(cmd.out_dir) / name).string(); };
  writeAtomically(out("log.csv"), log.str());
  writeAtomically(out("run.json"), run.dump(2) + "\n");
  std::ostringstream os;
  os << "twin on " << cmd.terrain_path << " (seed " << cmd.seed << "): " << cmd.duration_s << " s in " << wall
     << " s (" << cmd.duration_s / wall << "× real time); final base speed " << m.true_u.head<3>().norm()
     << " m/s; wheel force / weight " << total / (model.totalMass() * 9.81)
     << (twin.simulation().crashed() ? "; CRASHED (body on the ground)" : "") << " → " << cmd.out_dir << "/\n";
  return os.str();
}

}  // namespace walkex::harness
