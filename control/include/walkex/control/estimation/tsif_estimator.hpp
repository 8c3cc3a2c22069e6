// The base state estimator the controller consumes: the two-state filter fed from a Measurement —
// the chassis IMU every tick, the RTK-GNSS antennas (lever arms from sensors.yaml through the
// model's kinematics, TURN included) when a new fix arrives (moved forward by the base velocity
// over its age), the stance wheels' kinematic constraints from the joint encoders, and the cabin
// IMU's gyro through TURN. Started while standing: position and heading from the antennas, tilt
// from the accelerometer. Noise figures and gates come from sensors.yaml (its `estimator` part).
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "walkex/control/estimation/two_state_filter.hpp"
#include "walkex/interface/estimated_state.hpp"
#include "walkex/interface/reference.hpp"
#include "walkex/interface/robot_interface.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/model.hpp"
#include "walkex/model/sensor_config.hpp"

namespace walkex::control {

class TsifEstimator {
 public:
  TsifEstimator(const model::Model& model, const model::SensorConfig& sensors);
  /// One control tick; `stance` from the reference's schedule. The state is the filter's at the
  /// sensors' sample time m.stamp, moved forward to `now` (the controller's clock; NaN: not moved)
  /// over their latency at constant acceleration, its covariance grown by what that cannot know
  /// (the acceleration's recent one-step spread). Allocates nothing after the first ticks (its
  /// buffers are reused).
  const interface::EstimatedState& update(const interface::Measurement& m,
                                          const std::array<bool, interface::kLegs>& stance,
                                          double now = std::numeric_limits<double>::quiet_NaN());
  bool initialised() const { return filter_ != nullptr; }
  /// The last step's use of its measurements (what was gated out).
  const estimation::StepReport& lastStep() const { return report_; }
  const estimation::TwoStateFilter* filter() const { return filter_.get(); }
  /// Whether the start-up alignment saw a still machine (and so learned the gyro biases).
  bool alignedStill() const { return aligned_still_; }

 private:
  void kinematics(const interface::Measurement& m);
  void align(const interface::Measurement& m, bool fresh_fix);
  struct Alignment {  // sums over the start-up window
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero(),
                    w_cabin = Eigen::Vector3d::Zero();
    std::array<Eigen::Vector3d, 2> lever{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    std::array<Eigen::Vector3d, 2> measured{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    int samples = 0, cabin_samples = 0, fixes = 0;
    double max_rate = 0.0;
    /// Per joint with an encoder: its smallest and largest position over the window.
    Eigen::VectorXd q_low, q_high;
  } align_;
  bool aligned_still_ = false;

  const model::Model& model_;
  model::SensorConfig sensors_;
  double radius_;
  model::Data data_;
  Eigen::VectorXd q_, u_;
  std::vector<int> antenna_frames_;
  std::array<int, interface::kLegs> wheel_frames_{};
  int cabin_frame_ = -1, turn_joint_ = -1;
  Eigen::Vector3d cabin_axis_C_ = Eigen::Vector3d::UnitZ();  // TURN's axis in the CABIN frame
  estimation::StepReport report_;
  std::unique_ptr<estimation::TwoStateFilter> filter_;
  double last_stamp_ = -1.0, last_gnss_ = -1.0, last_gnss_used_ = -1.0;
  interface::EstimatedState out_;
  // The one-step spread of the base's acceleration, for the latency move's covariance.
  static constexpr double kAccelSpreadWindow = 0.2;  // s
  inline static const Eigen::Vector3d kGravity{0.0, 0.0, -9.81};
  Eigen::Vector3d accel_last_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d accel_spread_ = Eigen::Matrix3d::Zero();
  double accel_stamp_ = -1.0;
  std::vector<estimation::GnssPosition> fixes_;  // reused every tick
  std::vector<estimation::WheelKinematics> wheels_;
};

}  // namespace walkex::control
