// One step of the two-state filter at 100 Hz: IMU propagation, four stance wheels, and two GNSS
// antennas on every tenth step (as RTK arrives at 10 Hz), the cabin gyro.
#include <benchmark/benchmark.h>

#include "walkex/control/estimation/two_state_filter.hpp"

namespace {

using namespace walkex::control::estimation;

void BM_EstimatorTick(benchmark::State& state) {
  BaseState truth;
  truth.r = Eigen::Vector3d(1.0, 2.0, 0.9);
  Eigen::Matrix<double, kErrorDim, kErrorDim> P =
      Eigen::Matrix<double, kErrorDim, kErrorDim>::Identity() * 1e-2;
  TwoStateFilter f(truth, P);
  ImuPropagation imu;
  imu.dt = 0.01;
  imu.gyro = Eigen::Vector3d(1e-3, -5e-4, 2e-4);
  imu.specific_force = Eigen::Vector3d(0.02, -0.01, 9.81);
  std::vector<GnssPosition> gnss(2), none;
  gnss[0].lever_B = Eigen::Vector3d(-1.8, 0.9, 1.9);
  gnss[1].lever_B = Eigen::Vector3d(-1.8, -0.9, 1.9);
  for (auto& g : gnss) g.measured = truth.r + g.lever_B;
  std::vector<WheelKinematics> wheels(4);
  const Eigen::Vector3d p[4] = {
      {2.48, 1.62, -0.94}, {2.48, -1.62, -0.94}, {-2.28, 1.26, -0.95}, {-2.28, -1.26, -0.95}};
  for (int k = 0; k < 4; ++k) wheels[k].point_B = p[k];
  CabinGyro cabin;
  cabin.chassis_gyro = cabin.cabin_gyro = imu.gyro;
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.step(imu, (k++ % 10 == 0) ? gnss : none, wheels, &cabin));
  }
}
BENCHMARK(BM_EstimatorTick)->Unit(benchmark::kMicrosecond);

}  // namespace
