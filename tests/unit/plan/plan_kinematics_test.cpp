// The planner's closed-form kinematics against central finite differences at random
// configurations: point Jacobians (a wheel hub, the shovel), the configuration derivative of a
// point's velocity (the rolling constraint's), a body direction's, the CoM's; those three's
// second derivatives against differences of their first; and the rpy-rate
// map against the model's own twist; the state cache against fresh kinematics, bit for bit.
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/plan/plan_kinematics.hpp"

namespace walkex::plan {
namespace {

const model::Model& heap() {
  static const model::Model m =
      model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  return m;
}

Eigen::VectorXd randomX(const model::Model& m, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  PlanKinematics k(m);
  Eigen::VectorXd x = k.planCoordinates(m.nominalConfiguration());
  for (int i = 0; i < x.size(); ++i) x[i] += (i < 3 ? 1.0 : 0.2) * n(rng);
  x[4] = std::clamp(x[4], -1.0, 1.0);
  return x;
}

TEST(PlanKinematics, JacobiansAndVelocityDerivativesMatchFiniteDifferences) {
  const model::Model& m = heap();
  PlanKinematics k(m);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const int nx = k.nx();
  const int hub = m.frame(m.frameId("LF_WHEEL_CENTER")).body;
  const int shovel = m.frame(m.frameId("SHOVEL")).body;
  const Eigen::Vector3d offset(0.1, -0.2, 0.3);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = randomX(m, rng);
    Eigen::VectorXd xd(nx);
    for (int i = 0; i < nx; ++i) xd[i] = n(rng);
    for (int body : {hub, shovel}) {
      Eigen::Matrix3Xd J(3, nx), dv(3, nx), Jn(3, nx), dvn(3, nx), dd(3, nx), ddn(3, nx);
      Eigen::Vector3d p, v, d;
      k.setState(x);
      k.point(body, offset, p, J);
      k.pointVelocity(body, offset, xd, v, dv);
      k.direction(body, Eigen::Vector3d::UnitY(), d, dd);
      EXPECT_LT((v - J * xd).norm(), 1e-9);
      const double h = 1e-6;
      for (int c = 0; c < nx; ++c) {
        Eigen::VectorXd xp = x, xm = x;
        xp[c] += h;
        xm[c] -= h;
        Eigen::Vector3d pp, pm, vp, vm, dp, dm;
        Eigen::Matrix3Xd tmp(3, nx);
        k.setState(xp);
        k.point(body, offset, pp, tmp);
        k.pointVelocity(body, offset, xd, vp, tmp);
        k.direction(body, Eigen::Vector3d::UnitY(), dp, tmp);
        k.setState(xm);
        k.point(body, offset, pm, tmp);
        k.pointVelocity(body, offset, xd, vm, tmp);
        k.direction(body, Eigen::Vector3d::UnitY(), dm, tmp);
        Jn.col(c) = (pp - pm) / (2 * h);
        dvn.col(c) = (vp - vm) / (2 * h);
        ddn.col(c) = (dp - dm) / (2 * h);
      }
      EXPECT_LT((J - Jn).norm(), 1e-6 * (1 + J.norm())) << "trial " << trial << " body " << body;
      EXPECT_LT((dv - dvn).cwiseAbs().maxCoeff(), 1e-7 * (1 + dv.cwiseAbs().maxCoeff()))
          << "trial " << trial << " body " << body;
      EXPECT_LT((dd - ddn).norm(), 1e-6 * (1 + dd.norm())) << "trial " << trial << " body " << body;
    }
  }
}

TEST(PlanKinematics, SecondDerivativesMatchDifferencesOfTheFirst) {
  // The base alone, a leg with its parallelogram (a mimic joint) and the arm with its telescope
  // (prismatic): each contracted second derivative against central differences of the
  // contracted first one.
  const model::Model& m = heap();
  PlanKinematics k(m);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const int nx = k.nx();
  const int wheel = m.frame(m.frameId("LF_WHEEL_CENTER")).body;
  const int shovel = m.frame(m.frameId("SHOVEL")).body;
  const Eigen::Vector3d offset(0.1, -0.2, 0.3), dir = Eigen::Vector3d(0.3, 1.0, -0.2).normalized();
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::VectorXd x = randomX(m, rng);
    Eigen::VectorXd xd(nx);
    for (int i = 0; i < nx; ++i) xd[i] = n(rng);
    const Eigen::Vector3d w(n(rng), n(rng), n(rng));
    for (int body : {0, wheel, shovel}) {
      Eigen::MatrixXd Pxx = Eigen::MatrixXd::Zero(nx, nx), Vxx = Pxx, Dxx = Pxx, Pn(nx, nx),
                      Vn(nx, nx), Dn(nx, nx);
      k.setState(x);
      k.pointCurvature(body, offset, w, Pxx);
      k.pointVelocityCurvature(body, offset, xd, w, Vxx);
      k.directionCurvature(body, dir, w, Dxx);
      const auto firsts = [&](const Eigen::VectorXd& at, Eigen::RowVectorXd& pj,
                              Eigen::RowVectorXd& vj, Eigen::RowVectorXd& dj) {
        Eigen::Matrix3Xd J(3, nx), dv(3, nx), dd(3, nx);
        Eigen::Vector3d p, v, d;
        k.setState(at);
        k.point(body, offset, p, J);
        k.pointVelocity(body, offset, xd, v, dv);
        k.direction(body, dir, d, dd);
        pj = w.transpose() * J;
        vj = w.transpose() * dv;
        dj = w.transpose() * dd;
      };
      const double h = 1e-6;
      for (int c = 0; c < nx; ++c) {
        Eigen::VectorXd xp = x, xm = x;
        xp[c] += h;
        xm[c] -= h;
        Eigen::RowVectorXd pp, vp, dp, pm, vm, dm;
        firsts(xp, pp, vp, dp);
        firsts(xm, pm, vm, dm);
        Pn.col(c) = (pp - pm).transpose() / (2 * h);
        Vn.col(c) = (vp - vm).transpose() / (2 * h);
        Dn.col(c) = (dp - dm).transpose() / (2 * h);
      }
      ASSERT_GT(Vxx.cwiseAbs().maxCoeff(), 0.1);
      EXPECT_LT((Pxx - Pn).cwiseAbs().maxCoeff(), 1e-7 * (1 + Pxx.cwiseAbs().maxCoeff()))
          << "trial " << trial << " body " << body;
      EXPECT_LT((Vxx - Vn).cwiseAbs().maxCoeff(), 1e-7 * (1 + Vxx.cwiseAbs().maxCoeff()))
          << "trial " << trial << " body " << body;
      EXPECT_LT((Dxx - Dn).cwiseAbs().maxCoeff(), 1e-7 * (1 + Dxx.cwiseAbs().maxCoeff()))
          << "trial " << trial << " body " << body;
      EXPECT_LT((Pxx - Pxx.transpose()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((Vxx - Vxx.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(PlanKinematics, CenterOfMassJacobianMatchesFiniteDifferences) {
  const model::Model& m = heap();
  PlanKinematics k(m);
  std::mt19937 rng(8);
  const Eigen::VectorXd x = randomX(m, rng);
  Eigen::Matrix3Xd J(3, k.nx()), tmp(3, k.nx()), Jn(3, k.nx());
  Eigen::Vector3d c, cp, cm;
  k.setState(x);
  k.centerOfMass(c, J);
  for (int i = 0; i < k.nx(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += 1e-6;
    xm[i] -= 1e-6;
    k.setState(xp);
    k.centerOfMass(cp, tmp);
    k.setState(xm);
    k.centerOfMass(cm, tmp);
    Jn.col(i) = (cp - cm) / 2e-6;
  }
  EXPECT_LT((J - Jn).norm(), 1e-6 * (1 + J.norm()));
}

TEST(PlanKinematics, AStateSeenBeforeGivesTheSameNumbersWithoutRecomputing) {
  // The cache must be invisible: every query after a revisit equals, bit for bit, what a fresh
  // PlanKinematics computes at that state — also after more states than it keeps, and it must
  // not confuse states that differ in one coordinate's last bit.
  const model::Model& m = heap();
  PlanKinematics cached(m);
  std::mt19937 rng(9);
  const int n_states = PlanKinematics::kCachedStates + 40;
  std::vector<Eigen::VectorXd> xs;
  for (int i = 0; i < n_states; ++i) xs.push_back(randomX(m, rng));
  Eigen::VectorXd twin = xs[3];
  twin[7] = std::nextafter(twin[7], 1e9);
  xs.push_back(twin);
  const int shovel = m.frame(m.frameId("SHOVEL")).body;
  const Eigen::Vector3d offset(0.1, -0.2, 0.3), xd = Eigen::VectorXd::LinSpaced(m.nu(), -1.0, 1.0);
  const auto queries = [&](PlanKinematics& k) {
    Eigen::Matrix3Xd J(3, k.nx()), dv(3, k.nx()), Jc(3, k.nx());
    Eigen::Vector3d p, v, c;
    k.point(shovel, offset, p, J);
    k.pointVelocity(shovel, offset, xd, v, dv);
    k.centerOfMass(c, Jc);
    Eigen::VectorXd all(3 * 3 + 3 * 3 * k.nx() + 9);
    all << p, v, c, J.reshaped(), dv.reshaped(), Jc.reshaped(), k.data().R_world[shovel].reshaped();
    return all;
  };
  const std::int64_t before = cached.kinematicsComputed();
  // Two passes over the same states, as every constraint set visits the same samples; then the
  // first states again, which the cache no longer holds.
  for (int pass = 0; pass < 2; ++pass)
    for (int i : {0, 1, 2, 3, n_states}) {
      cached.setState(xs[i]);
      PlanKinematics fresh(m);
      fresh.setState(xs[i]);
      const Eigen::VectorXd a = queries(cached), b = queries(fresh);
      ASSERT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * a.size()))
          << "pass " << pass << " state " << i;
    }
  EXPECT_EQ(5, cached.kinematicsComputed() - before);  // the twin of state 3 is its own state
  EXPECT_EQ(5, cached.kinematicsReused());
  for (const Eigen::VectorXd& x : xs) cached.setState(x);  // past the cache's size: it starts again
  for (int i : {0, 1}) {
    cached.setState(xs[i]);
    PlanKinematics fresh(m);
    fresh.setState(xs[i]);
    const Eigen::VectorXd a = queries(cached), b = queries(fresh);
    EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * a.size()))
        << "after the overflow, state " << i;
  }
}

TEST(PlanKinematics, RpyRatesGiveTheModelsTwist) {
  // The model's own frame velocity (its u from modelVelocity) equals J ẋ of the plan kinematics.
  const model::Model& m = heap();
  PlanKinematics k(m);
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::VectorXd x = randomX(m, rng);
  Eigen::VectorXd xd(k.nx());
  for (int i = 0; i < k.nx(); ++i) xd[i] = n(rng);
  const int f = m.frameId("RH_WHEEL_CENTER");
  model::Data data(m);
  model::forwardKinematics(m, data, k.modelConfiguration(x), k.modelVelocity(x, xd));
  const Eigen::Vector3d v_model =
      model::frameVelocity(m, data, f, model::ReferenceFrame::kWorldAligned).head<3>();
  Eigen::Matrix3Xd J(3, k.nx());
  Eigen::Vector3d p;
  k.setState(x);
  k.point(m.frame(f).body, m.frame(f).p_body_frame, p, J);
  EXPECT_LT((p - data.p_frame[f]).norm(), 1e-9);
  EXPECT_LT((J * xd - v_model).norm(), 1e-9 * (1 + v_model.norm()));
  EXPECT_LT((k.planCoordinates(k.modelConfiguration(x)) - x).norm(), 1e-9);
}

}  // namespace
}  // namespace walkex::plan
