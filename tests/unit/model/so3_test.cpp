#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "walkex/model/so3.hpp"

namespace walkex::model {
namespace {

TEST(So3, ExpAndLogAreInverse) {
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi - 1e-6);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d phi = angle(rng) * axis;
    EXPECT_LE((quatLog(quatExp(phi)) - phi).norm(), 1e-12);
    // Same rotation as Eigen's angle-axis.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(phi.norm(), axis).toRotationMatrix();
    EXPECT_LE((quatExp(phi).toRotationMatrix() - R).norm(), 1e-12);
    EXPECT_LE((rotationLog(R) - phi).norm(), 1e-9);
  }
}

TEST(So3, SmallAnglesAreExact) {
  for (double a : {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 2e-4}) {
    const Eigen::Vector3d phi = a * Eigen::Vector3d(0.6, -0.8, 0.0);
    EXPECT_LE((quatLog(quatExp(phi)) - phi).norm(), 1e-15 + 1e-12 * a) << a;
    EXPECT_NEAR(quatExp(phi).norm(), 1.0, 1e-15);
  }
}

TEST(So3, LogIgnoresQuaternionSign) {
  const Eigen::Quaterniond q = quatExp(Eigen::Vector3d(0.3, 0.2, -0.1));
  Eigen::Quaterniond neg = q;
  neg.coeffs() = -q.coeffs();
  EXPECT_LE((quatLog(q) - quatLog(neg)).norm(), 1e-15);
}

TEST(So3, BoxMinusUndoesBoxPlusWithLocalPerturbation) {
  const Eigen::Quaterniond q = quatExp(Eigen::Vector3d(1.0, -0.5, 2.0));
  const Eigen::Vector3d d(0.1, 0.2, -0.3);
  EXPECT_LE((boxMinus(boxPlus(q, d), q) - d).norm(), 1e-14);
  // Local (right) perturbation: q ⊞ d = q ⊗ Exp(d), i.e. R·Exp(d).
  EXPECT_LE(
      ((q.toRotationMatrix() * quatExp(d).toRotationMatrix()) - boxPlus(q, d).toRotationMatrix())
          .norm(),
      1e-14);
}

TEST(So3, SkewIsCrossProduct) {
  const Eigen::Vector3d a(1, 2, 3), b(-4, 0.5, 2);
  EXPECT_LE((skew(a) * b - a.cross(b)).norm(), 1e-15);
}

}  // namespace
}  // namespace walkex::model
