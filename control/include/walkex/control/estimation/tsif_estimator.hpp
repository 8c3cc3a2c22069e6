// The base state estimator the controller consumes: the two-state filter fed from a Measurement —
// the chassis IMU every tick, the RTK-GNSS antennas (lever arms from sensors.yaml through the
// model's kinematics, TURN included) when a new fix arrives (moved forward by the base velocity
// over its age), and the stance wheels' kinematic constraints from the joint encoders. Started
// while standing: position and heading from the antennas, tilt from the accelerometer.
//
// Part of issue [estimation]: the cabin IMU is not used yet.
#pragma once

#include <array>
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
  TsifEstimator(const model::Model& model, const model::SensorConfig& sensors, double wheel_radius = 0.6296);
  /// One control tick; `stance` from the reference's schedule.
  const interface::EstimatedState& update(const interface::Measurement& m, const std::array<bool, interface::kLegs>& stance);
  bool initialised() const { return filter_ != nullptr; }

 private:
  void kinematics(const interface::Measurement& m);

  const model::Model& model_;
  model::SensorConfig sensors_;
  double radius_;
  model::Data data_;
  Eigen::VectorXd q_, u_;
  std::vector<int> antenna_frames_;
  std::array<int, interface::kLegs> wheel_frames_{};
  std::unique_ptr<estimation::TwoStateFilter> filter_;
  double last_stamp_ = -1.0, last_gnss_ = -1.0;
  interface::EstimatedState out_;
  std::vector<estimation::GnssPosition> fixes_;    // reused every tick
  std::vector<estimation::WheelKinematics> wheels_;
};

}  // namespace walkex::control
