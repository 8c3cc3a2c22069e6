// Bilinear height and normal against analytic surfaces; bounds.
#include <cmath>

#include <gtest/gtest.h>

#include "walkex/terrain/height_field.hpp"

namespace walkex::terrain {
namespace {

template <typename F>
HeightField sampled(F f, double res) {
  HeightField h(-2.0, -1.0, res, static_cast<int>(4.0 / res) + 1, static_cast<int>(2.0 / res) + 1);
  for (int j = 0; j < h.ny(); ++j)
    for (int i = 0; i < h.nx(); ++i) h.at(i, j) = f(h.x0() + i * res, h.y0() + j * res);
  return h;
}

TEST(HeightField, PlaneIsExactInHeightAndNormal) {
  const auto plane = [](double x, double y) { return 0.3 * x - 0.2 * y + 1.0; };
  const HeightField h = sampled(plane, 0.1);
  const Eigen::Vector3d n = Eigen::Vector3d(-0.3, 0.2, 1.0).normalized();
  for (double x = -2.0; x <= 2.0; x += 0.137)
    for (double y = -1.0; y <= 1.0; y += 0.091) {
      EXPECT_NEAR(h.height(x, y), plane(x, y), 1e-12);
      EXPECT_LE((h.normal(x, y) - n).norm(), 1e-12);
    }
}

TEST(HeightField, CurvedSurfaceWithinTheBilinearErrorBound) {
  // h = a x² + b y²: the bilinear error is at most res²/8 · (|h_xx| + |h_yy|) = res²/4 · (a + b).
  const double a = 0.7, b = 0.4, res = 0.2;
  const HeightField h = sampled([&](double x, double y) { return a * x * x + b * y * y; }, res);
  double worst = 0.0, worst_normal = 0.0;
  for (double x = -1.93; x <= 1.95; x += 0.071)
    for (double y = -0.97; y <= 0.97; y += 0.053) {
      worst = std::max(worst, std::abs(h.height(x, y) - (a * x * x + b * y * y)));
      const Eigen::Vector3d n = Eigen::Vector3d(-2 * a * x, -2 * b * y, 1).normalized();
      worst_normal = std::max(worst_normal, (h.normal(x, y) - n).norm());
    }
  EXPECT_LE(worst, res * res / 4 * (a + b) + 1e-12);
  EXPECT_GT(worst, 0.0);                       // it is an approximation
  EXPECT_LE(worst_normal, 2 * (a + b) * res);  // the gradient error is O(res)
}

TEST(HeightField, BoundsAreChecked) {
  const HeightField h = sampled([](double, double) { return 0.5; }, 0.5);
  EXPECT_TRUE(h.contains(2.0, 1.0));  // the last vertex belongs to the grid
  EXPECT_NEAR(h.height(2.0, 1.0), 0.5, 1e-15);
  EXPECT_FALSE(h.contains(2.0001, 0.0));
  EXPECT_THROW(h.height(2.0001, 0.0), std::out_of_range);
  EXPECT_THROW(h.normal(0.0, -1.5), std::out_of_range);
  EXPECT_FALSE(h.tryHeight(-3.0, 0.0).has_value());
  EXPECT_EQ(h.tryHeight(0.0, 0.0).value(), 0.5);
  EXPECT_THROW(HeightField(0, 0, -0.1, 10, 10), std::invalid_argument);
}

}  // namespace
}  // namespace walkex::terrain
