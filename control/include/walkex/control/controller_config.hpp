// controller.yaml: task priorities and gains of the whole-body controller, its impedance, IK,
// wheel-speed loop and the joint-pd baseline. Strict parser: errors name file, line and field.
#pragma once

#include <string>
#include <vector>

#include "walkex/control/reference/pace_config.hpp"

namespace walkex::control {

/// Second-order error dynamics ë + 2ζω ė + ω² e = 0: the stiffness ω² and damping 2ζω.
struct SecondOrder {
  double omega = 1.0;  ///< rad/s
  double zeta = 1.0;
  double kp() const { return omega * omega; }
  double kd() const { return 2.0 * zeta * omega; }
};

/// A task-space gain, with optional integral action.
struct TaskGain : SecondOrder {
  /// 1/s: integral action ω²·integral·∫e (0: none). Against seal stiction: a hydraulic machine's
  /// small corrections stay inside its joints' breakaway band without it.
  double integral = 0.0;
  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(omega).in(0.0, 100.0).units("rad/s"));
    a(WALKEX_FIELD(zeta).in(0.0, 10.0));
    a(WALKEX_FIELD(integral).in(0.0, 100.0).optional().units("1/s").doc("integral action"));
  }
};

struct ControllerConfig {
  std::string source;
  /// Table I's levels: 1 is solved first, a deeper level only in the nullspace of those above.
  struct Priorities {
    int physics = 1, base_roll_pitch_height = 2, base_yaw_xy = 3, wheel_yaw = 3, wheel_xy = 3,
        swing = 4, regularization = 5;
    int deepest() const;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(physics).in(1, 10).doc("EoM, contacts and limits: must be 1"));
      a(WALKEX_FIELD(base_roll_pitch_height).in(1, 10).doc("eq. 9–10"));
      a(WALKEX_FIELD(base_yaw_xy).in(1, 10).doc("eq. 12–14 (base part)"));
      a(WALKEX_FIELD(wheel_yaw).in(1, 10).doc("stance-wheel heading"));
      a(WALKEX_FIELD(wheel_xy).in(1, 10).doc("eq. 11"));
      a(WALKEX_FIELD(swing).in(1, 10).doc("the shovel and a lifted wheel's hub"));
      a(WALKEX_FIELD(regularization).in(1, 10).doc("joint accelerations and contact forces"));
    }
    void validate(const config::Validation& v) const {
      v.require(physics == 1, "physics",
                "expected 1: the equations of motion, contacts and limits must stay on top");
    }
  } priorities;
  struct Base {
    TaskGain roll_pitch, height, xy, yaw;
    /// The base's origin kept at least this above the mean of its stance wheels' contact points
    /// (0: the plan's height alone): a body the clay has let down towards the ground.
    double min_clearance_m = 0.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(roll_pitch));
      a(WALKEX_FIELD(height));
      a(WALKEX_FIELD(xy));
      a(WALKEX_FIELD(yaw));
      a(WALKEX_FIELD(min_clearance_m)
            .in(0.0, 10.0)
            .optional()
            .doc("base kept this high over its stance wheels' contacts (0: the plan's height)"));
    }
  } base;
  struct Wheels {
    TaskGain xy, yaw;
    double normal_damping = 5.0;  ///< 1/s on the contact point's normal velocity
    /// Eq. 12–14: K_pe at and above `full_speed` (rad/s of planned wheel spin), falling linearly
    /// to 0 at standstill.
    struct Pursuit {
      double gain = 0.0, full_speed = 1.0;
      template <class A>
      void serialize(A& a) {
        a(WALKEX_FIELD(gain).in(0.0, 1000.0).doc("K_pe, eq. 12–14"));
        a(WALKEX_FIELD(full_speed)
              .in(1e-3, 100.0)
              .units("rad/s")
              .doc("planned wheel spin from which the full gain applies"));
      }
    } pursuit;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(xy));
      a(WALKEX_FIELD(yaw));
      a(WALKEX_FIELD(normal_damping)
            .in(0.0, 1000.0)
            .units("1/s")
            .doc("damps the contact point's normal velocity"));
      a(WALKEX_FIELD(pursuit));
    }
  } wheels;
  struct Shovel {
    TaskGain position, orientation;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(position));
      a(WALKEX_FIELD(orientation));
    }
  } shovel;
  struct Contact {
    double friction_coefficient = 0.5;
    double min_normal_force = 3000.0;  ///< N
    /// The terrain normal from the plane through the stance wheels' centres (ground_normal.hpp);
    /// false: +z under every wheel.
    bool normal_from_stance = false;
    double normal_filter_s = 0.2;
    double max_normal_tilt_deg = 35.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(friction_coefficient).in(0.01, 2.0).doc("of the friction pyramid"));
      a(WALKEX_FIELD(min_normal_force)
            .in(0.0, 1e6)
            .units("N")
            .doc("a stance wheel keeps at least this"));
      a(WALKEX_FIELD(normal_from_stance)
            .optional()
            .doc("the terrain normal from the stance wheels' plane (false: +z)"));
      a(WALKEX_FIELD(normal_filter_s)
            .in(0.0, 100.0)
            .optional()
            .units("s")
            .doc("its low-pass time constant"));
      a(WALKEX_FIELD(max_normal_tilt_deg)
            .in(1.0, 89.0)
            .optional()
            .doc("a steeper fitted plane is not believed (the last normal kept)"));
    }
  } contact;
  struct Limits {
    double horizon_s = 0.2;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(horizon_s)
            .in(0.001, 10.0)
            .doc("joint limits as accelerations that stop within this time"));
    }
  } limits;
  struct Regularization {
    double acceleration_weight = 1.0, force_weight = 1e-4;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(acceleration_weight).in(1e-9, 1e9).doc("on u̇"));
      a(WALKEX_FIELD(force_weight).in(1e-12, 1e9).doc("on λ / the machine's weight"));
    }
  } regularization;
  /// PD impedance of the stance legs. Stiffness floors, per joint-name suffix, as a fraction of
  /// the joint's effort limit per radian (1/rad), and the damping time D/K: what holds a stance
  /// leg against ground forces the model does not know (ω²·I_j alone is ≈ 2.5 kN·m/rad on HAA
  /// against a 17 kN·m drag). HFE is left out so that a leg can give up height over a bump.
  struct Impedance : SecondOrder {
    std::vector<std::pair<std::string, double>> stiffness_per_effort;
    double damping_time_s = 0.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(omega).in(0.0, 100.0).units("rad/s"));
      a(WALKEX_FIELD(zeta).in(0.0, 10.0));
      a(WALKEX_FIELD(stiffness_per_effort)
            .in(0.0, 1000.0)
            .units("1/rad")
            .doc("stiffness floor per joint-name suffix, a fraction of the effort limit per "
                 "radian"));
      a(WALKEX_FIELD(damping_time_s).in(0.0, 10.0).doc("damping floor = stiffness floor × this"));
    }
  } impedance;
  /// Seal friction fed forward on the torque joints along the planned joint velocity (N·m or N,
  /// identified on the machine: its Coulomb level), smoothed over `velocity`; and the cylinders'
  /// viscous friction per joint-name suffix (N·m·s/rad, N·s/m on TELE); a joint no suffix names
  /// gets none.
  struct FrictionFeedforward {
    double legs = 0.0, arm = 0.0, velocity = 0.01;
    std::vector<std::pair<std::string, double>> viscous;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(legs).in(0.0, 1e6).units("N·m").doc("Coulomb level of the leg joints"));
      a(WALKEX_FIELD(arm).in(0.0, 1e6).units("N·m or N").doc("Coulomb level of the arm joints"));
      a(WALKEX_FIELD(velocity).in(1e-6, 10.0).units("rad/s").doc("tanh smoothing velocity"));
      a(WALKEX_FIELD(viscous)
            .in(0.0, 1e7)
            .optional()
            .units("N·m·s/rad")
            .doc("viscous friction per joint-name suffix"));
    }
  } friction_feedforward;
  /// A pushing cylinder's valve needs a pressure drop for its flow: at the joint speed v it
  /// holds only 1 − (v / v_max)² of the pressure asked for (v_max: the joint's velocity limit,
  /// its flow-limited speed). Torques along the planned motion are divided by that, by at most
  /// `max_gain` (1: no compensation).
  struct FlowCompensation {
    double max_gain = 1.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(max_gain).in(1.0, 100.0).doc("1: no compensation"));
    }
  } flow_compensation;
  struct Ik {
    double gain = 2.0;  ///< 1/s
    /// A swinging leg's STEER follows its plan at the hub's level of the IK, its radian weighted
    /// as this many metres of hub position (0: the hub alone, STEER wherever the hub puts it).
    double swing_steer_lever_m = 0.0;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(gain).in(0.0, 100.0).units("1/s"));
      a(WALKEX_FIELD(swing_steer_lever_m)
            .in(0.0, 100.0)
            .optional()
            .units("m/rad")
            .doc("a swinging leg's STEER weighted as this many metres of hub position"));
    }
  } ik;
  /// The wheel-speed loop without wheel encoders (WheelSpeedController).
  struct WheelSpeed {
    double kp = 1.0, ki = 0.2, integral_limit = 0.5;
    /// The drive valves' dead band (fraction of the full command) pushed past, and the command
    /// below which that push fades (rad/s); 0: no push.
    double dead_band = 0.0, dead_band_width = 0.05;
    double slip_freeze_mps = 0.0;  ///< 0: off (wheel_speed_controller.hpp)
    double slip_limit_mps = std::numeric_limits<double>::infinity();  ///< traction control
    double slip_limit_ratio = 0.0;
    /// m/s: the estimator's ground slip above which the machine slides (the slip limit applies)
    double slide_mps = 0.05;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(kp).in(0.0, 100.0).units("1/s"));
      a(WALKEX_FIELD(ki).in(0.0, 100.0).units("1/s²"));
      a(WALKEX_FIELD(integral_limit).in(0.0, 100.0).units("m·s").doc("anti-windup clamp"));
      a(WALKEX_FIELD(dead_band).in(0.0, 0.5).optional().doc(
          "the drive valves' dead band pushed past (fraction of full command)"));
      a(WALKEX_FIELD(dead_band_width)
            .in(1e-4, 10.0)
            .optional()
            .units("rad/s")
            .doc("the command below which that push fades"));
      a(WALKEX_FIELD(slip_freeze_mps).in(0.0, 10.0).optional().doc("0: off"));
      a(WALKEX_FIELD(slip_limit_mps)
            .in(0.0, 10.0)
            .optional()
            .units("m/s")
            .doc("a stance rim's speed within this of its ground speed (absent: no limit)"));
      a(WALKEX_FIELD(slip_limit_ratio)
            .in(0.0, 10.0)
            .optional()
            .doc("plus this fraction of the reference rim speed"));
      a(WALKEX_FIELD(slide_mps).in(0.0, 10.0).optional().units("m/s").doc(
          "the ground slip above which the machine slides and the slip limit applies"));
    }
  } wheel_speed;
  /// Lateral-slip compensation of the stance wheels' steering (SteeringCompensation); absent:
  /// off.
  struct Steering {
    double gain = 0.0, integral = 0.0, max_angle_deg = 10.0, full_speed_mps = 0.2;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(gain).in(0.0, 100.0).units("rad/m").doc("heading per metre off the track"));
      a(WALKEX_FIELD(integral)
            .in(0.0, 100.0)
            .units("rad/(m·s)")
            .doc("integral action: finds the slip angle"));
      a(WALKEX_FIELD(max_angle_deg).in(0.0, 45.0).units("°").doc("the correction's limit"));
      a(WALKEX_FIELD(full_speed_mps)
            .in(1e-3, 10.0)
            .units("m/s")
            .doc("planned wheel speed from which the full correction applies"));
    }
  } steering_compensation;
  PaceConfig reference_pace;  ///< the reference clock; absent: the plan's own clock
  /// The joint-pd baseline controller: ω and ζ on each joint's own inertia; the legs' joints,
  /// which carry the machine rather than only themselves, have their own.
  struct JointPd : SecondOrder {
    double integral_omega = 1.0;  ///< 1/s
    struct Legs : SecondOrder {
      Legs() {
        omega = 28.0;
        zeta = 2.8;
      }
      template <class A>
      void serialize(A& a) {
        a(WALKEX_FIELD(omega).in(0.0, 100.0).units("rad/s"));
        a(WALKEX_FIELD(zeta).in(0.0, 10.0));
      }
    } legs;
    template <class A>
    void serialize(A& a) {
      a(WALKEX_FIELD(omega).in(0.0, 100.0).units("rad/s"));
      a(WALKEX_FIELD(zeta).in(0.0, 10.0));
      a(WALKEX_FIELD(integral_omega).in(0.0, 100.0).units("1/s").doc("integral action"));
      a(WALKEX_FIELD(legs).optional().doc("the leg joints' ω and ζ (default 28 rad/s, 2.8)"));
    }
  } joint_pd;

  template <class A>
  void serialize(A& a) {
    a(WALKEX_FIELD(priorities));
    a(WALKEX_FIELD(base));
    a(WALKEX_FIELD(wheels));
    a(WALKEX_FIELD(shovel));
    a(WALKEX_FIELD(contact));
    a(WALKEX_FIELD(limits));
    a(WALKEX_FIELD(regularization));
    a(WALKEX_FIELD(impedance));
    a(WALKEX_FIELD(friction_feedforward));
    a(WALKEX_FIELD(flow_compensation).optional());
    a(WALKEX_FIELD(ik));
    a(WALKEX_FIELD(wheel_speed));
    a(WALKEX_FIELD(steering_compensation).optional());
    a(WALKEX_FIELD(reference_pace).optional());
    a(WALKEX_FIELD(joint_pd));
  }
};

ControllerConfig parseControllerConfig(const std::string& yaml_text, const std::string& source,
                                       const std::vector<config::Override>& overrides = {});
ControllerConfig loadControllerConfig(const std::string& path,
                                      const std::vector<config::Override>& overrides = {});
/// assets/heap/controller.yaml
std::string defaultControllerPath();

}  // namespace walkex::control
