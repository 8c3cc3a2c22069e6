// A scripted reference's memory is that of its motion, not of the run's duration: a stand holds
// two points, a drive is held once stopped, a posture sine repeats one period; sampled at any
// time they give what a reference sampled to its end would.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "walkex/control/reference/scripted_reference.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/plan_file.hpp"

namespace walkex::control {
namespace {

const model::Model& heap() {
  static const model::Model m =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return m;
}

Eigen::VectorXd standing() {
  Eigen::VectorXd q = heap().nominalConfiguration();
  q[2] = 0.86;
  return q;
}

void expectSamePoint(const interface::ReferencePoint& a, const interface::ReferencePoint& b,
                     double tol, const char* what) {
  EXPECT_LE((a.q - b.q).cwiseAbs().maxCoeff(), tol) << what;
  EXPECT_LE((a.u - b.u).cwiseAbs().maxCoeff(), tol) << what;
  for (int l = 0; l < interface::kLegs; ++l)
    EXPECT_LE((a.wheel_position[l] - b.wheel_position[l]).norm(), tol) << what << " leg " << l;
}

TEST(LongReference, AnHourOfStandingIsTwoPointsHeld) {
  const interface::Reference hour = standReference(heap(), standing(), 3600.0, 0.01);
  EXPECT_LE(hour.points().size(), 2u);
  EXPECT_DOUBLE_EQ(hour.endTime(), 3600.0);
  EXPECT_FALSE(hour.ended(3599.0));
  EXPECT_TRUE(hour.ended(3600.0));
  const interface::Reference short_one = standReference(heap(), standing(), 5.0, 0.01);
  interface::ReferencePoint a(heap()), b(heap());
  hour.sample(2345.678, a);
  short_one.sample(2.678, b);
  expectSamePoint(a, b, 1e-12, "stand");  // interpolated between two copies: to rounding
}

TEST(LongReference, ADriveIsHeldOnceStoppedAndMatchesOneSampledToItsEnd) {
  StraightDrive d;
  d.distance = 4.0;
  d.curvature = 1.0 / 15.0;  // its legs' IK runs every sample
  const double stop = straightDriveEndTime(d);
  const interface::Reference hour = straightDriveReference(heap(), standing(), d, 3600.0, 0.01);
  EXPECT_LE(hour.points().size(), static_cast<size_t>(std::lround((stop + 1.0) / 0.01)) + 1);
  EXPECT_DOUBLE_EQ(hour.endTime(), 3600.0);
  // One that ends half a second after the stop has every point computed: the same up to there,
  // and an hour on the held drive is where that one ends.
  const interface::Reference whole =
      straightDriveReference(heap(), standing(), d, stop + 0.5, 0.01);
  ASSERT_EQ(whole.points().size(), static_cast<size_t>(std::lround((stop + 0.5) / 0.01)) + 1);
  interface::ReferencePoint a(heap()), b(heap());
  for (const double t : {0.5 * stop, stop, stop + 0.3}) {
    hour.sample(t, a);
    whole.sample(t, b);
    expectSamePoint(a, b, 1e-9, "drive");
  }
  hour.sample(3599.0, a);
  whole.sample(stop + 0.5, b);
  expectSamePoint(a, b, 1e-9, "an hour on");
  EXPECT_LT(a.u.norm(), 1e-9);  // stopped
}

TEST(LongReference, APostureSineRepeatsOnePeriod) {
  PostureSine s;
  s.height_amplitude = 0.05;
  s.pitch_amplitude = 0.03;
  s.frequency = 0.1;  // 1 000 samples at 100 Hz
  const Eigen::VectorXd q0 = standing();
  const interface::Reference hour = postureSineReference(heap(), q0, s, 3600.0, 0.01);
  EXPECT_EQ(hour.points().size(), 1001u);
  EXPECT_DOUBLE_EQ(hour.endTime(), 3600.0);
  interface::ReferencePoint a(heap()), b(heap());
  for (const double t : {3.37, 9.995, 0.004}) {
    hour.sample(t, a);
    hour.sample(t + 2340.0, b);
    expectSamePoint(a, b, 1e-9, "a period on");
    // The base height is the sine's, whatever the period it is sampled in.
    EXPECT_NEAR(b.q[2] - hour.points().front().q[2],
                s.height_amplitude * std::sin(2.0 * M_PI * s.frequency * t), 1e-6)
        << "t " << t;
  }
  // The first and the repeated last point are one point: the same rates, from one central
  // difference across the wrap (one-sided at each end they would differ).
  const interface::ReferencePoint& first = hour.points().front();
  const interface::ReferencePoint& again = hour.points().back();
  EXPECT_EQ(first.q, again.q);
  EXPECT_EQ(first.u, again.u);
  EXPECT_NEAR(first.u[2], 2.0 * M_PI * s.frequency * s.height_amplitude, 1e-6);
  // A period that is no whole number of samples: the whole duration is sampled.
  s.frequency = 0.3;
  EXPECT_EQ(postureSineReference(heap(), q0, s, 20.0, 0.01).points().size(), 2001u);
}

TEST(LongReference, WrittenAsAPlanEverySampleOfItsGridIsARow) {
  const interface::Reference stand = standReference(heap(), standing(), 5.0, 0.01);
  ASSERT_EQ(stand.sampleCount(), 501);
  const auto path = std::filesystem::temp_directory_path() /
                    ("walkex_long_ref_" + std::to_string(::getpid()) + ".csv");
  plan::writePlanCsv(path.string(), heap(), stand);
  const interface::Reference back = plan::readPlanCsv(path.string(), heap());
  std::filesystem::remove(path);
  ASSERT_EQ(back.points().size(), 501u);
  EXPECT_DOUBLE_EQ(back.endTime(), 5.0);
  interface::ReferencePoint a(heap()), b(heap());
  for (const double t : {0.0, 2.5, 5.0}) {
    stand.sample(t, a);
    back.sample(t, b);
    expectSamePoint(a, b, 1e-12, "read back");
  }
  EXPECT_THROW(stand.sampleAt(501), std::out_of_range);
}

TEST(LongReference, AnEndBeforeTheLastPointOrAPeriodWithoutItsPointsIsRefused) {
  std::vector<interface::ReferencePoint> pts(5, interface::ReferencePoint(heap()));
  EXPECT_THROW(interface::Reference(0.0, 0.01, pts, 3), std::invalid_argument);
  EXPECT_THROW(interface::Reference(0.0, 0.01, pts, 100, 5), std::invalid_argument);
  EXPECT_NO_THROW(interface::Reference(0.0, 0.01, pts, 100, 4));
}

}  // namespace
}  // namespace walkex::control
