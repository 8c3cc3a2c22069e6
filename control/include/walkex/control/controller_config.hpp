// controller.yaml: task priorities and gains of the whole-body controller, its impedance, IK,
// wheel-speed loop and the joint-pd baseline. Strict parser: errors name file, line and field.
#pragma once

#include <string>
#include <vector>

#include "walkex/control/reference/pace_config.hpp"

namespace walkex::control {

/// Second-order task-space error dynamics ë + 2ζω ė + ω² e = 0.
struct TaskGain {
  double omega = 1.0;  ///< rad/s
  double zeta = 1.0;
  /// 1/s: integral action ω²·integral·∫e (0: none). Against seal stiction: a hydraulic machine's
  /// small corrections stay inside its joints' breakaway band without it.
  double integral = 0.0;
  double kp() const { return omega * omega; }
  double kd() const { return 2.0 * zeta * omega; }
};

struct ControllerConfig {
  std::string source;
  struct Priorities {
    int physics = 1, base_roll_pitch_height = 2, base_yaw_xy = 3, wheel_yaw = 3, wheel_xy = 3,
        swing = 4, regularization = 5;
    int deepest() const;
  } priorities;
  TaskGain base_roll_pitch, base_height, base_xy, base_yaw;
  /// The base's origin kept at least this above the mean of its stance wheels' contact points
  /// (m; 0: the plan's height alone): a body the clay has let down towards the ground.
  double base_min_clearance = 0.0;
  TaskGain wheel_xy, wheel_yaw;
  double wheel_normal_damping = 5.0;
  /// Eq. 12–14: K_pe at and above `wheel_pursuit_full_speed` (rad/s of planned wheel spin),
  /// falling linearly to 0 at standstill.
  double wheel_pursuit_gain = 0.0, wheel_pursuit_full_speed = 1.0;
  TaskGain shovel_position, shovel_orientation;
  double friction_coefficient = 0.5;
  double min_normal_force = 3000.0;
  double limit_horizon_s = 0.2;
  double acceleration_weight = 1.0, force_weight = 1e-4;
  TaskGain impedance;
  /// Impedance stiffness floors, per joint-name suffix, as a fraction of the joint's effort
  /// limit per radian (1/rad), and the damping time D/K (s): what holds a stance leg against
  /// ground forces the model does not know (ω²·I_j alone is ≈ 2.5 kN·m/rad on HAA against a
  /// 17 kN·m drag). HFE is left out so that a leg can give up height over a bump.
  std::vector<std::pair<std::string, double>> impedance_floors;
  double impedance_damping_time = 0.0;
  /// Seal friction fed forward on the torque joints along the planned joint velocity
  /// (N·m or N, identified on the machine: its Coulomb level), smoothed over `velocity`.
  double friction_leg = 0.0, friction_arm = 0.0, friction_velocity = 0.01;
  /// The cylinders' viscous friction fed forward along the planned joint velocity, per joint-name
  /// suffix (N·m·s/rad, N·s/m on TELE), identified like the Coulomb level (a velocity sweep per
  /// joint); a joint no suffix names gets none.
  std::vector<std::pair<std::string, double>> viscous_friction;
  /// A pushing cylinder's valve needs a pressure drop for its flow: at the joint speed v it
  /// holds only 1 − (v / v_max)² of the pressure asked for (v_max: the joint's velocity limit,
  /// its flow-limited speed). Torques along the planned motion are divided by that, by at most
  /// this gain (1: no compensation).
  double flow_max_gain = 1.0;
  double ik_gain = 2.0;
  /// A swinging leg's STEER follows its plan at the hub's level of the IK, its radian weighted as
  /// this many metres of hub position (0: the hub alone, STEER wherever the hub puts it).
  double ik_swing_steer_lever = 0.0;
  double wheel_kp = 1.0, wheel_ki = 0.2, wheel_integral_limit = 0.5;
  /// The drive valves' dead band (fraction of the full command) pushed past, and the command
  /// below which that push fades (rad/s); 0: no push (WheelSpeedController).
  double wheel_dead_band = 0.0, wheel_dead_band_width = 0.05;
  double wheel_slip_freeze = 0.0;  ///< m/s; 0: off (wheel_speed_controller.hpp)
  PaceConfig pace;                 ///< the reference clock (reference_pace)
  TaskGain joint_pd;
  double joint_pd_integral_omega = 1.0;
};

ControllerConfig parseControllerConfig(const std::string& yaml_text, const std::string& source);
ControllerConfig loadControllerConfig(const std::string& path);
/// assets/heap/controller.yaml
std::string defaultControllerPath();

}  // namespace walkex::control
