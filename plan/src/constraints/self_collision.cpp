// SelfCollision (constraints.hpp): the smooth minimum of the sphere covers' distances.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/Geometry>

#include "walkex/plan/constraints.hpp"

namespace walkex::plan {
namespace {

// Pairs farther than the nearest by more than this many 1/k weigh e^-20 ≈ 2e-9 or less in the
// smooth minimum: the broad phase skips them. Whether a pair is in moves d_s by at most that
// weight times 1/k (4e-11 m at softness 0.02), far below the constraint tolerance.
constexpr double kCutoff = 20.0;
// States whose near pairs are kept: more than a problem's samples, so that a gradient asked at
// the iterate whose values were asked last finds its own.
constexpr int kFoundStates = 256;

}  // namespace

struct SelfCollision::Near {
  int a, i, b, j;
  double d;
};

struct SelfCollision::Scratch {
  // Sized once: per cover its sphere and cluster centres in I, and per cover and cluster
  // whether its spheres are in `world` yet.
  std::vector<std::vector<Eigen::Vector3d>> world, clusters;
  std::vector<std::vector<char>> placed;
  Near seed{-1, -1, -1, -1, 0.0};  // the nearest pair at the last broad phase
  // The near pairs found at recent states, by their hash: Ipopt asks for a row's gradient at the
  // point whose values it asked for last, and the broad phase was most of a gradient's cost.
  struct Found {
    Eigen::VectorXd x;
    double m = 0.0, sum = 0.0;
    std::vector<Near> near;
    std::vector<double> weight;  // per near pair, e^(−k (d − m)); sum: theirs
  };
  std::vector<Found> found;
  std::unordered_multimap<std::uint64_t, int> found_by_hash;
  int found_used = 0;
  std::vector<Eigen::Matrix<double, 6, 1>> wrench;  // per body: Σ w u, Σ w (c − o) × u
  Eigen::Matrix3Xd Jv, Jw;
};

SelfCollision::~SelfCollision() = default;

SelfCollision::SelfCollision(const Grid& grid, PlanKinematics& kin, std::vector<SphereCover> covers,
                             std::vector<std::pair<int, int>> pairs, double min_distance,
                             double softness)
    : SampleConstraint("self_collision", grid, kin),
      covers_(std::move(covers)),
      pairs_(std::move(pairs)),
      min_distance_(min_distance),
      k_(1.0 / softness),
      scratch_(std::make_unique<Scratch>()) {
  const model::Model& model = kin.model();
  for (const SphereCover& c : covers_) {
    if (c.spheres.empty())
      throw std::invalid_argument("plan: self-collision: a shape without spheres");
    for (int b : model.bodies()[c.body].support) {
      const int u = model.bodies()[b].u_index;
      if (u >= 6 && std::find(columns_.begin(), columns_.end(), u) == columns_.end())
        columns_.push_back(u);
    }
  }
  std::sort(columns_.begin(), columns_.end());
  if (pairs_.size() > 64) throw std::invalid_argument("plan: self-collision: more than 64 pairs");
  scratch_->wrench.assign(model.bodies().size(), Eigen::Matrix<double, 6, 1>::Zero());
  scratch_->Jv.resize(3, kin.nx());
  scratch_->Jw.resize(3, kin.nx());
  scratch_->world.resize(covers_.size());
  scratch_->clusters.resize(covers_.size());
  scratch_->placed.resize(covers_.size());
  for (size_t c = 0; c < covers_.size(); ++c) {
    scratch_->world[c].resize(covers_[c].spheres.size());
    scratch_->clusters[c].resize(covers_[c].clusters.size() + 1);  // + the whole cover's bound
  }
}

void SelfCollision::rowBounds(const Sample&, Eigen::Ref<Eigen::VectorXd> lo,
                              Eigen::Ref<Eigen::VectorXd> hi) const {
  lo[0] = min_distance_;
  hi[0] = nlp::kInfinity;
}

/// The clusters' bounds in I at the kinematics' state; a cluster's spheres only once a pair of
/// clusters needs them (none placed yet).
void SelfCollision::placeClusterBounds() const {
  const model::Data& data = kin_.data();
  Scratch& sc = *scratch_;
  for (size_t c = 0; c < covers_.size(); ++c) {
    const SphereCover& cv = covers_[c];
    const Eigen::Matrix3d& R = data.R_world[cv.body];
    const Eigen::Vector3d& o = data.p_world[cv.body];
    for (size_t i = 0; i < cv.clusters.size(); ++i)
      sc.clusters[c][i] = o + R * cv.clusters[i].bound.center;
    sc.clusters[c].back() = o + R * cv.bound.center;
    sc.placed[c].assign(cv.clusters.size(), 0);
  }
}

double SelfCollision::broadPhase(std::vector<Near>& near) const {
  Scratch& sc = *scratch_;
  const model::Data& data = kin_.data();
  placeClusterBounds();
  const auto place = [&](int c, std::size_t k) {
    if (sc.placed[c][k]) return;
    const SphereCover& cv = covers_[c];
    const Eigen::Matrix3d& R = data.R_world[cv.body];
    const Eigen::Vector3d& o = data.p_world[cv.body];
    for (int i = cv.clusters[k].begin; i < cv.clusters[k].end; ++i)
      sc.world[c][i] = o + R * cv.spheres[i].center;
    sc.placed[c][k] = 1;
  };
  // Broad phase: the pairs by their bounding spheres' gap, nearest first; then cluster against
  // cluster, each by its bound; then sphere against sphere.
  std::array<std::pair<double, int>, 64> order{};
  const int np = static_cast<int>(pairs_.size());
  for (int p = 0; p < np; ++p) {
    const auto [a, b] = pairs_[p];
    order[p] = {(sc.clusters[a].back() - sc.clusters[b].back()).norm() - covers_[a].bound.radius -
                    covers_[b].bound.radius,
                p};
  }
  std::sort(order.begin(), order.begin() + np);
  const double cutoff = kCutoff / k_;
  // The minimum starts at the distance of the pair nearest at the last state (the samples come
  // in time order): a true pair's distance is never below it, and the cut is tight from the start.
  double m = std::numeric_limits<double>::infinity();
  if (sc.seed.a >= 0) {
    const SphereCover &A = covers_[sc.seed.a], &B = covers_[sc.seed.b];
    const Eigen::Vector3d ci =
        data.p_world[A.body] + data.R_world[A.body] * A.spheres[sc.seed.i].center;
    const Eigen::Vector3d cj =
        data.p_world[B.body] + data.R_world[B.body] * B.spheres[sc.seed.j].center;
    m = (ci - cj).norm() - A.spheres[sc.seed.i].radius - B.spheres[sc.seed.j].radius;
  }
  near.clear();
  for (int q = 0; q < np; ++q) {
    if (order[q].first > m + cutoff) break;
    const auto [a, b] = pairs_[order[q].second];
    const SphereCover &A = covers_[a], &B = covers_[b];
    for (size_t ka = 0; ka < A.clusters.size(); ++ka)
      for (size_t kb = 0; kb < B.clusters.size(); ++kb) {
        const SphereCover::Cluster &CA = A.clusters[ka], &CB = B.clusters[kb];
        if ((sc.clusters[a][ka] - sc.clusters[b][kb]).norm() - CA.bound.radius - CB.bound.radius >
            m + cutoff)
          continue;
        place(a, ka);
        place(b, kb);
        for (int i = CA.begin; i < CA.end; ++i) {
          const Eigen::Vector3d& ci = sc.world[a][i];
          const double ri = A.spheres[i].radius;
          if ((ci - sc.clusters[b][kb]).norm() - ri - CB.bound.radius > m + cutoff) continue;
          for (int j = CB.begin; j < CB.end; ++j) {
            // |c_i − c_j| − r_i − r_j > m + cutoff, without the square root for the many that are
            const double reach = m + cutoff + ri + B.spheres[j].radius,
                         d2 = (ci - sc.world[b][j]).squaredNorm();
            if (d2 > reach * reach) continue;
            const double d = std::sqrt(d2) - ri - B.spheres[j].radius;
            near.push_back({a, i, b, j, d});
            if (d <= m) {
              m = d;
              sc.seed = near.back();
            }
          }
        }
      }
  }
  // Pairs kept before the minimum came down to m: dropped, so that the sum is over the pairs
  // within the cut of it whatever the order they were found in (or the seed).
  std::erase_if(near, [&](const Near& n) { return n.d > m + cutoff; });
  return m;
}

double SelfCollision::smoothDistance(Eigen::RowVectorXd* gradient) const {
  Scratch& sc = *scratch_;
  const model::Data& data = kin_.data();
  const Eigen::VectorXd& x = kin_.state();
  const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(x.size());
  const Scratch::Found* f = nullptr;
  const auto [from, to] = sc.found_by_hash.equal_range(kin_.stateHash());
  for (auto it = from; it != to && !f; ++it)
    if (std::memcmp(sc.found[it->second].x.data(), x.data(), bytes) == 0) f = &sc.found[it->second];
  if (!f) {
    if (sc.found_used == kFoundStates) {  // full: start again (the entries' storage is kept)
      sc.found_used = 0;
      sc.found_by_hash.clear();
    }
    if (sc.found_used == static_cast<int>(sc.found.size())) sc.found.emplace_back();
    Scratch::Found& e = sc.found[sc.found_used];
    e.x = x;
    e.m = broadPhase(e.near);
    e.weight.resize(e.near.size());
    e.sum = 0.0;
    for (size_t p = 0; p < e.near.size(); ++p)
      e.sum += e.weight[p] = std::exp(-k_ * (e.near[p].d - e.m));
    sc.found_by_hash.emplace(kin_.stateHash(), sc.found_used++);
    f = &e;
  }
  const double m = f->m, sum = f->sum;
  const std::vector<Near>* near = &f->near;
  const double value = m - std::log(sum) / k_;
  if (gradient) {
    // ∂d_ij = uᵀ(δc_i − δc_j), u the unit vector from c_j to c_i; a sphere on body b moves by
    // δc = δo_b + δθ_b × (c − o_b). So the pairs add up to a force and a moment per body, and one
    // body Jacobian each gives the gradient: Σ_b f_bᵀ Jv_b + τ_bᵀ Jw_b.
    for (auto& wrench : sc.wrench) wrench.setZero();
    for (size_t p = 0; p < near->size(); ++p) {
      const Near& n = (*near)[p];
      const double w = f->weight[p] / sum;
      const int ba = covers_[n.a].body, bb = covers_[n.b].body;
      const Eigen::Vector3d ci =
          data.p_world[ba] + data.R_world[ba] * covers_[n.a].spheres[n.i].center;
      const Eigen::Vector3d cj =
          data.p_world[bb] + data.R_world[bb] * covers_[n.b].spheres[n.j].center;
      const Eigen::Vector3d u = (ci - cj).normalized();
      sc.wrench[ba].head<3>() += w * u;
      sc.wrench[ba].tail<3>() += w * (ci - data.p_world[ba]).cross(u);
      sc.wrench[bb].head<3>() -= w * u;
      sc.wrench[bb].tail<3>() -= w * (cj - data.p_world[bb]).cross(u);
    }
    gradient->setZero();
    for (size_t b = 0; b < sc.wrench.size(); ++b) {
      if (sc.wrench[b].isZero(0.0)) continue;
      kin_.bodyJacobian(static_cast<int>(b), sc.Jv, sc.Jw);
      gradient->noalias() +=
          sc.wrench[b].head<3>().transpose() * sc.Jv + sc.wrench[b].tail<3>().transpose() * sc.Jw;
    }
  }
  return value;
}

void SelfCollision::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                   const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                   Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  kin_.setState(x);
  if (!Gx) {
    g[0] = smoothDistance(nullptr);
    return;
  }
  Eigen::RowVectorXd grad(kin_.nx());
  g[0] = smoothDistance(&grad);
  Gx->row(0) = grad;
}

}  // namespace walkex::plan
