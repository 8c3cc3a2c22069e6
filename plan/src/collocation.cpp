#include "walkex/plan/collocation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace walkex::plan {
namespace {

Sample splineAt(int k, double tau, double dt, double t) {
  Sample s;
  s.k = k;
  s.t = t;
  const double t2 = tau * tau, t3 = t2 * tau;
  s.c[0] = 2 * t3 - 3 * t2 + 1;
  s.c[1] = (t3 - 2 * t2 + tau) * dt;
  s.c[2] = -2 * t3 + 3 * t2;
  s.c[3] = (t3 - t2) * dt;
  s.d[0] = (6 * t2 - 6 * tau) / dt;
  s.d[1] = 3 * t2 - 4 * tau + 1;
  s.d[2] = (-6 * t2 + 6 * tau) / dt;
  s.d[3] = 3 * t2 - 2 * tau;
  s.node = tau == 0.0 || tau == 1.0;
  return s;
}

/// Per entry of the Hessian's structure, the sample's coordinates it joins; in runs of one pair
/// of node blocks (0–3: x_k, ẋ_k, x_k+1, ẋ_k+1), whose spline coefficients weigh the run. The
/// values are the sample's Hessian mapped through them.
struct HessianEntry {
  std::int16_t i, j;
};
struct HessianRun {
  std::int8_t a, b;
  int count;
};

}  // namespace

/// What the structure declarations work out once, and the differences' matrices.
struct SampleConstraint::Layout {
  std::vector<std::vector<int>> columns;  // per row, set once when the structure is declared
  // The Hessian's structure, set once by hessianStructure: the coordinates any row depends on,
  // which pairs of them share a row (nx × nx), the rates' offset, the entries per sample.
  std::vector<int> hess_columns;
  std::vector<char> hess_pair;
  std::vector<std::pair<int, int>> hess_pairs;        // those pairs, (i, j) and (j, i)
  std::vector<std::pair<int, int>> hess_pairs_lower;  // of them, i ≥ j
  // Those coordinates in groups no row depends on two of (a leg's rows see none of the other
  // legs' joints), differenced together; per group and row, the one column the row sees or −1.
  std::vector<std::vector<int>> hess_groups;
  std::vector<std::vector<int>> hess_group_row_column;
  int xd_offset = 0;
  std::vector<HessianEntry> hess_entries;
  std::vector<HessianRun> hess_runs;
  std::vector<int> hess_run_first;  // per sample, its first run; and the end
  // The forward differences' vectors and matrices (allocated at the first sample).
  struct {
    Eigen::VectorXd xp, g, steps;
    Eigen::MatrixXd Hvx, Gx_plus, Gxd_plus, Gx_at, Gxd_at;
  } difference;
};

SampleConstraint::SampleConstraint(std::string name, const Grid& grid, PlanKinematics& kin)
    : ConstraintSet(std::move(name)),
      grid_(grid),
      kin_(kin),
      samples_(grid.samples()),
      layout_(std::make_unique<Layout>()) {}

SampleConstraint::~SampleConstraint() = default;

Grid::Grid(int intervals, double duration, int nx, int points_per_interval)
    : n_(intervals), nx_(nx), dt_(duration / intervals) {
  if (intervals < 1 || !(duration > 0) || points_per_interval < 1)
    throw std::invalid_argument(
        "plan: a grid needs ≥ 1 interval, a positive duration and ≥ 1 point per interval");
  for (int k = 0; k < n_; ++k) {
    Sample node;
    node.k = k;
    node.t = k * dt_;
    samples_.push_back(node);
    for (int i = 1; i < points_per_interval; ++i) {
      const double tau = static_cast<double>(i) / points_per_interval;
      samples_.push_back(splineAt(k, tau, dt_, (k + tau) * dt_));
    }
  }
  Sample last;  // the final node, as the end of the last interval
  last.k = n_ - 1;
  last.t = duration;
  last.c[0] = 0, last.c[2] = 1, last.d[1] = 0, last.d[3] = 1;
  samples_.push_back(last);
}

Sample Grid::at(double t) const {
  const double u = std::clamp(t / dt_, 0.0, static_cast<double>(n_));
  const int k = std::min(n_ - 1, static_cast<int>(std::floor(u)));
  return splineAt(k, u - k, dt_, t);
}

void Grid::evaluate(const Sample& s, const Eigen::Ref<const Eigen::VectorXd>& X,
                    const Eigen::Ref<const Eigen::VectorXd>& XD, Eigen::Ref<Eigen::VectorXd> x,
                    Eigen::Ref<Eigen::VectorXd> xd) const {
  const auto x0 = X.segment(s.k * nx_, nx_), x1 = X.segment((s.k + 1) * nx_, nx_);
  const auto v0 = XD.segment(s.k * nx_, nx_), v1 = XD.segment((s.k + 1) * nx_, nx_);
  x = s.c[0] * x0 + s.c[1] * v0 + s.c[2] * x1 + s.c[3] * v1;
  xd = s.d[0] * x0 + s.d[1] * v0 + s.d[2] * x1 + s.d[3] * v1;
}

void SampleConstraint::interiorOnly() {
  std::erase_if(samples_, [](const Sample& s) { return s.node; });
}

void SampleConstraint::omitStart() {
  if (!samples_.empty() && samples_.front().node && samples_.front().t == 0.0)
    samples_.erase(samples_.begin());
}

void SampleConstraint::omitEnd() {
  if (!samples_.empty() && samples_.back().node && samples_.back().t == grid_.duration())
    samples_.pop_back();
}

void SampleConstraint::bounds(Eigen::Ref<Eigen::VectorXd> lower,
                              Eigen::Ref<Eigen::VectorXd> upper) const {
  const int r = rowsPerSample();
  for (size_t s = 0; s < samples_.size(); ++s)
    rowBounds(samples_[s], lower.segment(s * r, r), upper.segment(s * r, r));
}

void SampleConstraint::rowColumns(int, std::vector<int>& columns) const {
  columns.resize(grid_.nx());
  for (int i = 0; i < grid_.nx(); ++i) columns[i] = i;
}

void SampleConstraint::jacobianStructure(const std::vector<nlp::VariableSet>& sets,
                                         std::vector<nlp::Nonzero>& nz) const {
  if (sets.size() < 2 || sets[0].name != "x" || sets[1].name != "xd")
    throw std::logic_error("plan: " + name() + " expects the variable sets x and xd first");
  const int r = rowsPerSample(), nx = grid_.nx();
  layout_->columns.assign(r, {});
  for (int row = 0; row < r; ++row) rowColumns(row, layout_->columns[row]);
  for (size_t s = 0; s < samples_.size(); ++s) {
    const Sample& sm = samples_[s];
    for (int row = 0; row < r; ++row) {
      for (int b = 0; b < 4; ++b) {
        if (sm.c[b] == 0.0 && sm.d[b] == 0.0)
          continue;  // structural: the sample's kind, not a value
        const int node = sm.k + (b >= 2 ? 1 : 0);
        const int set = (b % 2 == 0) ? x_set_ : xd_set_;
        for (int i : layout_->columns[row])
          nz.push_back({static_cast<int>(s) * r + row, set, node * nx + i});
      }
    }
  }
}

void SampleConstraint::evaluate(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const int r = rowsPerSample(), nx = grid_.nx();
  Eigen::VectorXd x(nx), xd(nx);
  for (size_t s = 0; s < samples_.size(); ++s) {
    grid_.evaluate(samples_[s], v.segment(x_set_), v.segment(xd_set_), x, xd);
    evaluateSample(samples_[s], x, xd, g.segment(s * r, r), nullptr, nullptr);
  }
}

void SampleConstraint::jacobian(const nlp::Variables& v, double* values) const {
  const int r = rowsPerSample(), nx = grid_.nx();
  Eigen::VectorXd x(nx), xd(nx), g(r);
  Eigen::MatrixXd Gx(r, nx), Gxd(r, nx);
  int k = 0;
  for (size_t s = 0; s < samples_.size(); ++s) {
    const Sample& sm = samples_[s];
    grid_.evaluate(sm, v.segment(x_set_), v.segment(xd_set_), x, xd);
    Gx.setZero();
    Gxd.setZero();
    evaluateSample(sm, x, xd, g, &Gx, &Gxd);
    for (int row = 0; row < r; ++row) {
      for (int b = 0; b < 4; ++b) {
        if (sm.c[b] == 0.0 && sm.d[b] == 0.0) continue;
        for (int i : layout_->columns[row])
          values[k++] = Gx(row, i) * sm.c[b] + Gxd(row, i) * sm.d[b];
      }
    }
  }
}

bool SampleConstraint::blockInHessian(const Sample& s, int block) const {
  // Structural: which of the sample's node blocks x(s), ẋ(s) are made of — its kind, not a value.
  if (curvature() == Curvature::kPositionsOnly) return s.c[block] != 0.0;
  return s.c[block] != 0.0 || s.d[block] != 0.0;
}

template <class F>
void SampleConstraint::forEachHessianEntry(const Sample& s, F&& f) const {
  const int nx = grid_.nx();
  const auto global = [&](int block, int i) {
    return (block % 2 == 0 ? 0 : layout_->xd_offset) + (s.k + (block >= 2 ? 1 : 0)) * nx + i;
  };
  for (int a = 0; a < 4; ++a) {
    if (!blockInHessian(s, a)) continue;
    for (int b = 0; b < 4; ++b) {
      if (!blockInHessian(s, b)) continue;
      // Each unordered pair once, the lower triangle: blocks of other variables are all below or
      // all above each other; a block with itself, its pairs with i ≥ j.
      const int oa = global(a, 0), ob = global(b, 0);
      if (oa < ob) continue;
      for (const auto& [i, j] : oa == ob ? layout_->hess_pairs_lower : layout_->hess_pairs)
        f(oa + i, ob + j, a, i, b, j);
    }
  }
}

void SampleConstraint::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                        std::vector<std::pair<int, int>>& entries) const {
  layout_->hess_entries.clear();
  layout_->hess_runs.clear();
  layout_->hess_run_first.assign(1, 0);
  if (curvature() == Curvature::kLinear) return;
  if (sets.size() < 2 || sets[0].name != "x" || sets[1].name != "xd")
    throw std::logic_error("plan: " + name() + " expects the variable sets x and xd first");
  const int nx = grid_.nx();
  layout_->xd_offset = sets[0].size();
  layout_->hess_pair.assign(static_cast<size_t>(nx) * nx, 0);
  std::vector<char> used(nx, 0);
  std::vector<std::vector<int>> row_columns(rowsPerSample());
  for (int row = 0; row < rowsPerSample(); ++row) {
    rowColumns(row, row_columns[row]);
    for (int i : row_columns[row]) {
      used[i] = 1;
      for (int j : row_columns[row]) layout_->hess_pair[i * nx + j] = 1;
    }
  }
  layout_->hess_columns.clear();
  for (int i = 0; i < nx; ++i)
    if (used[i]) layout_->hess_columns.push_back(i);
  layout_->hess_pairs.clear();
  for (int i : layout_->hess_columns)
    for (int j : layout_->hess_columns)
      if (layout_->hess_pair[i * nx + j]) layout_->hess_pairs.emplace_back(i, j);
  layout_->hess_pairs_lower.clear();
  for (const auto& [i, j] : layout_->hess_pairs)
    if (i >= j) layout_->hess_pairs_lower.emplace_back(i, j);
  groupHessianColumns(row_columns);
  for (size_t s = 0; s < samples_.size(); ++s) {
    const size_t runs = layout_->hess_runs.size();
    forEachHessianEntry(samples_[s], [&](int ga, int gb, int a, int i, int b, int j) {
      entries.emplace_back(ga, gb);
      layout_->hess_entries.push_back({static_cast<std::int16_t>(i), static_cast<std::int16_t>(j)});
      if (layout_->hess_runs.size() == runs || layout_->hess_runs.back().a != a ||
          layout_->hess_runs.back().b != b)
        layout_->hess_runs.push_back({static_cast<std::int8_t>(a), static_cast<std::int8_t>(b), 0});
      ++layout_->hess_runs.back().count;
    });
    layout_->hess_run_first.push_back(static_cast<int>(layout_->hess_runs.size()));
  }
}

void SampleConstraint::groupHessianColumns(const std::vector<std::vector<int>>& row_columns) const {
  // Greedy colouring: a column joins the first group in which none of its rows has a column yet.
  const int r = rowsPerSample();
  layout_->hess_groups.clear();
  layout_->hess_group_row_column.clear();
  for (int j : layout_->hess_columns) {
    size_t g = 0;
    for (; g < layout_->hess_groups.size(); ++g) {
      bool clash = false;
      for (int row = 0; row < r && !clash; ++row)
        clash = layout_->hess_group_row_column[g][row] >= 0 &&
                std::find(row_columns[row].begin(), row_columns[row].end(), j) !=
                    row_columns[row].end();
      if (!clash) break;
    }
    if (g == layout_->hess_groups.size()) {
      layout_->hess_groups.emplace_back();
      layout_->hess_group_row_column.emplace_back(r, -1);
    }
    layout_->hess_groups[g].push_back(j);
    for (int row = 0; row < r; ++row)
      if (std::find(row_columns[row].begin(), row_columns[row].end(), j) != row_columns[row].end())
        layout_->hess_group_row_column[g][row] = j;
  }
}

void SampleConstraint::hessianValues(const nlp::Variables& v, const double* lambda,
                                     double* values) const {
  if (curvature() == Curvature::kLinear) return;
  const int r = rowsPerSample(), nx = grid_.nx();
  Eigen::VectorXd x(nx), xd(nx);
  // ∂²(λᵀg) at the sample: Hxx = ∂²/∂x², Hxv(i, j) = ∂²/∂x_i∂ẋ_j, Hvv = ∂²/∂ẋ².
  // Zeroed per sample only where the rows have curvature: ∂²/∂x∂ẋ unless g is g(x), ∂²/∂ẋ² only
  // when g is not affine in ẋ; the others stay zero from here.
  Eigen::MatrixXd Hxx = Eigen::MatrixXd::Zero(nx, nx), Hxv = Eigen::MatrixXd::Zero(nx, nx),
                  Hvv = Eigen::MatrixXd::Zero(nx, nx);
  const bool mixed = curvature() != Curvature::kPositionsOnly,
             rates = curvature() == Curvature::kGeneral;
  double* out = values;
  const HessianEntry* entry = layout_->hess_entries.data();
  for (size_t s = 0; s < samples_.size(); ++s) {
    const Sample& sm = samples_[s];
    const Eigen::Map<const Eigen::VectorXd> l(lambda + s * r, r);
    // Rows whose multipliers are all at or below the floor add no curvature: an inactive
    // inequality's multiplier goes to zero with the barrier parameter, and so would its term.
    if (l.cwiseAbs().maxCoeff() <= hessianMultiplierFloor()) {
      for (int run = layout_->hess_run_first[s]; run < layout_->hess_run_first[s + 1]; ++run) {
        out = std::fill_n(out, layout_->hess_runs[run].count, 0.0);
        entry += layout_->hess_runs[run].count;
      }
      continue;
    }
    grid_.evaluate(sm, v.segment(x_set_), v.segment(xd_set_), x, xd);
    // Only the coordinates the rows see: nothing else is written or read.
    const auto zero = [&](Eigen::MatrixXd& H) {
      for (int j : layout_->hess_columns)
        for (int i : layout_->hess_columns) H(i, j) = 0.0;
    };
    zero(Hxx);
    if (mixed) zero(Hxv);
    if (rates) zero(Hvv);
    if (by_differences_ || !sampleHessian(sm, x, xd, l, Hxx, Hxv, Hvv))
      differenced(sm, x, xd, l, Hxx, Hxv, Hvv);
    const double *xx = Hxx.data(), *xv = Hxv.data(), *vv = Hvv.data();
    for (int run = layout_->hess_run_first[s]; run < layout_->hess_run_first[s + 1]; ++run) {
      const int a = layout_->hess_runs[run].a, b = layout_->hess_runs[run].b;
      const double k_xx = sm.c[a] * sm.c[b], k_xv = sm.c[a] * sm.d[b], k_vx = sm.d[a] * sm.c[b],
                   k_vv = sm.d[a] * sm.d[b];
      for (const HessianEntry *e = entry, *end = entry + layout_->hess_runs[run].count; e != end;
           ++e) {
        const int ij = e->i + e->j * nx, ji = e->j + e->i * nx;
        double value = k_xx * xx[ij];
        if (mixed) value += k_xv * xv[ij] + k_vx * xv[ji];
        if (rates) value += k_vv * vv[ij];
        *out++ = value;
      }
      entry += layout_->hess_runs[run].count;
    }
  }
}

void SampleConstraint::differenced(const Sample& sample, const Eigen::VectorXd& x,
                                   const Eigen::VectorXd& xd,
                                   const Eigen::Ref<const Eigen::VectorXd>& l, Eigen::MatrixXd& Hxx,
                                   Eigen::MatrixXd& Hxv, Eigen::MatrixXd& Hvv) const {
  const int r = rowsPerSample(), nx = grid_.nx();
  const Curvature kind = curvature();
  // ∂g/∂x and ∂g/∂ẋ, row by row, at the sample and at a step from it (scratch sized once).
  auto& d = layout_->difference;
  if (d.Hvx.rows() != nx || d.g.size() != r) {
    d.xp.resize(nx);
    d.steps.resize(nx);
    d.g.resize(r);
    d.Hvx.resize(nx, nx);
    for (Eigen::MatrixXd* G : {&d.Gx_plus, &d.Gxd_plus, &d.Gx_at, &d.Gxd_at}) G->resize(r, nx);
  }
  d.Hvx.setZero();
  Eigen::VectorXd &xp = d.xp, &g = d.g, &steps = d.steps;
  Eigen::MatrixXd &Hvx = d.Hvx, &Gx_plus = d.Gx_plus, &Gxd_plus = d.Gxd_plus, &Gx_at = d.Gx_at,
                  &Gxd_at = d.Gxd_at;
  const auto jacobians = [&](const Eigen::VectorXd& px, const Eigen::VectorXd& pv,
                             Eigen::MatrixXd& Gx, Eigen::MatrixXd& Gxd) {
    Gx.setZero();
    Gxd.setZero();
    evaluateSample(sample, px, pv, g, &Gx, &Gxd);
  };
  // Forward differences along a group of the sample's coordinates (rates: of ẋ) at once: each
  // row sees at most one of them, so its change is that column's ∂(∂g_row/∂·)/∂x_j, weighed by
  // its multiplier into the columns of ∂(λᵀ∂g/∂x)/∂· and ∂(λᵀ∂g/∂ẋ)/∂·. One evaluation per
  // group and one at the sample, where central ones took two per group: the drive 0.33 → 0.27 s,
  // the step turn 2.36 → 2.23 s, the same iterations (docs/plan-decisions.md "Forward
  // differences").
  jacobians(x, xd, Gx_at, Gxd_at);
  const auto differentiate = [&](bool rates, Eigen::MatrixXd& dx, Eigen::MatrixXd& dv) {
    const Eigen::VectorXd& base = rates ? xd : x;
    for (size_t grp = 0; grp < layout_->hess_groups.size(); ++grp) {
      xp = base;
      for (int j : layout_->hess_groups[grp]) {
        steps[j] = kHessianStep * std::max(1.0, std::abs(base[j]));
        xp[j] = base[j] + steps[j];
      }
      jacobians(rates ? x : xp, rates ? xp : xd, Gx_plus, Gxd_plus);
      for (int j : layout_->hess_groups[grp]) {
        dx.col(j).setZero();
        dv.col(j).setZero();
      }
      for (int row = 0; row < r; ++row) {
        const int j = layout_->hess_group_row_column[grp][row];
        if (j < 0 || l[row] == 0.0) continue;
        const double w = l[row] / steps[j];
        dx.col(j) += w * (Gx_plus.row(row) - Gx_at.row(row)).transpose();
        dv.col(j) += w * (Gxd_plus.row(row) - Gxd_at.row(row)).transpose();
      }
    }
  };
  differentiate(false, Hxx, Hvx);
  if (kind == Curvature::kGeneral) {
    differentiate(true, Hxv, Hvv);
    Hxv = 0.5 * (Hxv + Hvx.transpose());  // the two differences of the same mixed partials
    Hvv = 0.5 * (Hvv + Hvv.transpose()).eval();
  } else {
    Hxv = Hvx.transpose();  // ∂²g/∂ẋ² = 0: the mixed partials from the position steps alone
  }
  Hxx = 0.5 * (Hxx + Hxx.transpose()).eval();
}

}  // namespace walkex::plan
