#include "walkex/control/hqp/hierarchical_qp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "dense_linalg.hpp"

#include "walkex/common/check.hpp"

namespace walkex::control {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
/// The rows' widening on a retry past a degenerate vertex, in units of the QP's feasibility
/// tolerance (a first try widens a level's own relaxed rows by 10).
constexpr double kRetryMargin = 100.0;
}  // namespace

HierarchicalQp::HierarchicalQp(int n, int max_levels, int max_equality_rows,
                               int max_inequality_rows, HqpOptions options)
    : options_(options),
      n_(n),
      max_levels_(max_levels),
      max_eq_(max_equality_rows),
      max_in_(max_inequality_rows),
      E_(Eigen::MatrixXd::Zero(max_equality_rows, n)),
      D_(Eigen::MatrixXd::Zero(max_inequality_rows, n)),
      be_(Eigen::VectorXd::Zero(max_equality_rows)),
      lo_(Eigen::VectorXd::Zero(max_inequality_rows)),
      hi_(Eigen::VectorXd::Zero(max_inequality_rows)),
      lo_relaxed_(Eigen::VectorXd::Zero(max_inequality_rows)),
      hi_relaxed_(Eigen::VectorXd::Zero(max_inequality_rows)),
      slack_(Eigen::VectorXd::Zero(max_inequality_rows)),
      x_(Eigen::VectorXd::Zero(n)),
      Z_(Eigen::MatrixXd::Zero(n, n)),
      Z_next_(Eigen::MatrixXd::Zero(n, n)),
      W_(Eigen::MatrixXd::Zero(max_equality_rows + n, n)),
      T_(Eigen::MatrixXd::Zero(n, std::max(max_equality_rows, 1))),
      P_(Eigen::MatrixXd::Zero(std::max(max_inequality_rows, 1), n)),
      Rs_(Eigen::MatrixXd::Zero(n + max_inequality_rows, n + max_inequality_rows)),
      g_(Eigen::VectorXd::Zero(n)),
      bp_(Eigen::VectorXd::Zero(std::max(max_equality_rows, 1))),
      lq_(Eigen::VectorXd::Zero(std::max(max_inequality_rows, 1))),
      uq_(Eigen::VectorXd::Zero(std::max(max_inequality_rows, 1))),
      tau_(Eigen::VectorXd::Zero(std::max(n, max_equality_rows) + 1)),
      colnorm_(Eigen::VectorXd::Zero(std::max(max_equality_rows, 1))),
      col_(Eigen::VectorXd::Zero(n)),
      ex_(Eigen::VectorXd::Zero(std::max(max_equality_rows, 1))),
      dx_(Eigen::VectorXd::Zero(std::max(max_inequality_rows, 1))),
      dnorm_(Eigen::VectorXd::Zero(std::max(max_inequality_rows, 1))),
      pnorm_(Eigen::VectorXd::Zero(std::max(max_inequality_rows, 1))),
      gs_(Eigen::VectorXd::Zero(n + max_inequality_rows)),
      lqs_(Eigen::VectorXd::Zero(2 * max_inequality_rows + 1)),
      uqs_(Eigen::VectorXd::Zero(2 * max_inequality_rows + 1)),
      Ps_(Eigen::MatrixXd::Zero(2 * max_inequality_rows + 1, n + max_inequality_rows)),
      perm_(std::max(max_equality_rows, 1)),
      kept_(std::max(max_inequality_rows, 1)),
      empty_rows_(0, 0),
      empty_vec_(0),
      slack_qp_(n + max_inequality_rows, 0, 2 * max_inequality_rows + 1, options.qp) {
  eq_begin_.resize(max_levels + 1);
  in_begin_.resize(max_levels + 1);
  qp_.reserve(max_levels);
  for (int k = 0; k < max_levels; ++k)
    qp_.emplace_back(n, 0, std::max(max_inequality_rows, 1), options.qp);
  results_.resize(max_levels);
}

void HierarchicalQp::reset() {
  levels_ = 0;
  me_total_ = 0;
  mi_total_ = 0;
}

void HierarchicalQp::beginLevel() {
  WALKEX_THROW_UNLESS(levels_ < max_levels_,
                      "the solver was sized for " + std::to_string(max_levels_) + " levels");
  eq_begin_[levels_] = me_total_;
  in_begin_[levels_] = mi_total_;
  ++levels_;
  eq_begin_[levels_] = me_total_;
  in_begin_[levels_] = mi_total_;
}

void HierarchicalQp::addEquality(const MatrixRef& A, const VectorRef& b) {
  WALKEX_THROW_UNLESS(levels_ > 0, "beginLevel() first");
  WALKEX_CHECK_SIZE(A.cols(), n_);
  WALKEX_CHECK_SIZE(b.size(), A.rows());
  WALKEX_THROW_UNLESS(me_total_ + A.rows() <= max_eq_,
                      std::to_string(me_total_) + " equality rows + " + std::to_string(A.rows()) +
                          " exceed the capacity of " + std::to_string(max_eq_));
  E_.middleRows(me_total_, A.rows()) = A;
  be_.segment(me_total_, A.rows()) = b;
  me_total_ += static_cast<int>(A.rows());
  eq_begin_[levels_] = me_total_;
}

int HierarchicalQp::appendInequalityRows(const MatrixRef& D, const VectorRef& upper) {
  WALKEX_THROW_UNLESS(levels_ > 0, "beginLevel() first");
  WALKEX_CHECK_SIZE(D.cols(), n_);
  WALKEX_CHECK_SIZE(upper.size(), D.rows());
  WALKEX_THROW_UNLESS(mi_total_ + D.rows() <= max_in_,
                      std::to_string(mi_total_) + " inequality rows + " + std::to_string(D.rows()) +
                          " exceed the capacity of " + std::to_string(max_in_));
  const int at = mi_total_;
  D_.middleRows(at, D.rows()) = D;
  hi_.segment(at, D.rows()) = upper;
  mi_total_ += static_cast<int>(D.rows());
  in_begin_[levels_] = mi_total_;
  return at;
}

void HierarchicalQp::addInequality(const MatrixRef& D, const VectorRef& upper) {
  const int at = appendInequalityRows(D, upper);
  lo_.segment(at, D.rows()).setConstant(-kInf);
}

void HierarchicalQp::addInequality(const MatrixRef& D, const VectorRef& lower,
                                   const VectorRef& upper) {
  WALKEX_CHECK_SIZE(lower.size(), D.rows());  // before anything is stored
  const int at = appendInequalityRows(D, upper);
  lo_.segment(at, D.rows()) = lower;
}

Eigen::Ref<const Eigen::VectorXd> HierarchicalQp::slack(int k) const {
  return slack_.segment(in_begin_[k], in_begin_[k + 1] - in_begin_[k]);
}

bool HierarchicalQp::solve() {
  x_.setZero();
  Z_.setIdentity();
  r_ = n_;
  for (int k = 0; k < levels_; ++k) {
    if (!solveLevel(k)) {
      for (int j = k + 1; j < levels_; ++j) results_[j] = HqpLevelResult{results_[k].status};
      return false;
    }
  }
  return true;
}

// Splits the nullspace by the level's task: a column-pivoted QR of (AZ)ᵀ = Q[R̃; 0]Pᵀ with an
// explicit rank tolerance gives range((AZ)ᵀ) as Q's first `rank` columns and null(AZ) as the
// rest. Q's reflectors are applied to Z from the right (Z ← ZQ), so Z's leading columns span
// the directions the task sees and its trailing ones the nullspace handed down. Returns rank;
// R̃ (rank × me, columns in pivot order) stays in T_'s upper triangle.
int HierarchicalQp::splitNullspace(int me, int r) {
  auto T = T_.topLeftCorner(r, me);
  Eigen::Ref<Eigen::VectorXd> cn = colnorm_.head(me);
  const Eigen::Index rank = detail::householderQr(T, tau_.head(std::min(r, me)), perm_.data(),
                                                  options_.nullspace_tolerance, &cn);
  auto Z = Z_.leftCols(r);
  for (Eigen::Index j = 0; j < rank; ++j) {
    // Z[:, j:] ← Z[:, j:] (I − τ v vᵀ), v = [1; T(j+1:, j)].
    const auto v = T.col(j).tail(r - j - 1);
    auto block = Z.rightCols(r - j);
    auto w = col_.head(n_);
    w.noalias() = block.rightCols(r - j - 1) * v;
    w += block.col(0);
    w *= tau_[j];
    block.col(0) -= w;
    block.rightCols(r - j - 1).noalias() -= w * v.transpose();
  }
  return static_cast<int>(rank);
}

// Steps 1–3 of docs/hqp.md: the level's objective on the nullspace, factored (R in W_'s top
// r × r, gradient in g_), and the nullspace split. Returns the rank the task took.
int HierarchicalQp::formObjective(int eb, int me, int r) {
  // Uniform scaling of the level's equality rows keeps their relative weights and makes the
  // rank tolerance relative to the task.
  double row_max = 0.0;
  if (me > 0) {
    ex_.head(me) = E_.middleRows(eb, me).rowwise().squaredNorm();
    row_max = std::sqrt(ex_.head(me).maxCoeff());
  }
  const int me_eff = row_max > 0.0 ? me : 0;
  const double scale = row_max > 0.0 ? 1.0 / row_max : 0.0;
  auto R = W_.topLeftCorner(r, r);
  R.setZero();
  g_.head(r).setZero();
  int rank = 0;
  if (me_eff > 0) {
    auto bp = bp_.head(me_eff);
    bp = be_.segment(eb, me_eff);
    bp.noalias() -= E_.middleRows(eb, me_eff) * x_;
    bp *= scale;
    T_.topLeftCorner(r, me_eff).noalias() =
        Z_.leftCols(r).transpose() * E_.middleRows(eb, me_eff).transpose();
    T_.topLeftCorner(r, me_eff) *= scale;
    rank = splitNullspace(me_eff, r);
    if (rank > 0) {
      // In the rotated coordinates ỹ = Qᵀy the task reads ‖R̃ᵀỹ₁ − Pᵀb'‖: its factor is the R
      // of a QR of R̃ᵀ (me × rank), its gradient −R̃Pᵀb'. The nullspace part ỹ₂ only carries
      // the regularisation, so fully determined tasks come out unbiased.
      auto M = W_.block(r, 0, me_eff, rank);
      M.setZero();
      for (int j = 0; j < me_eff; ++j)
        for (int i = 0; i <= std::min(j, rank - 1); ++i) M(j, i) = T_(i, j);
      for (int i = 0; i < rank; ++i) {
        double s = 0.0;
        for (int j = i; j < me_eff; ++j) s += T_(i, j) * bp[perm_[j]];
        g_[i] = -s;
      }
      detail::householderQr(M, tau_.head(rank));
      for (int j = 0; j < rank; ++j) R.col(j).head(j + 1) = M.col(j).head(j + 1);
    }
  }
  R.diagonal().tail(r - rank).setConstant(me_eff > 0 ? std::sqrt(options_.regularization) : 1.0);
  return rank;
}

// Step 4: every inequality row of this level and the levels above, projected on the nullspace
// and scaled to unit norm there, compacted into P_'s first m rows (the hard ones first, since
// they come first in storage). Returns m; m_hard counts the rows of the levels above.
int HierarchicalQp::projectInequalities(int ib, int ie, int r, int& m_hard) {
  int m = 0;
  m_hard = 0;
  if (ie > 0) {  // one GEMM, one GEMV and column-wise norms instead of per-row work
    P_.topLeftCorner(ie, r).noalias() = D_.topRows(ie) * Z_.leftCols(r);
    dx_.head(ie).noalias() = D_.topRows(ie) * x_;
    dnorm_.head(ie) = D_.topRows(ie).rowwise().norm();
    pnorm_.head(ie) = P_.topLeftCorner(ie, r).rowwise().norm();
  }
  for (int j = 0; j < ie; ++j) {
    const double nz = pnorm_[j];
    if (!(nz > options_.zero_row_tolerance * dnorm_[j])) continue;  // constant on the nullspace
    auto p = P_.row(m).head(r);
    if (m != j) p = P_.row(j).head(r);  // compact the kept rows (m ≤ j)
    p /= nz;
    pnorm_[m] = nz;  // kept row m's scale (m ≤ j: row j's own entry is read above)
    kept_[m] = j;
    ++m;
    if (j < ib) ++m_hard;
  }
  setBounds(m, m_hard, 0.0);
  return m;
}

// The kept rows' bounds in the nullspace's scaled units: the level's own as given, the hard
// ones relaxed to contain x* and widened by hard_margin (relative, as the QP's tolerances).
void HierarchicalQp::setBounds(int m, int m_hard, double hard_margin) {
  for (int i = 0; i < m; ++i) {
    const int j = kept_[i];
    const bool hard = i < m_hard;
    const double v = dx_[j], nz = pnorm_[i];
    lq_[i] = ((hard ? lo_relaxed_[j] : lo_[j]) - v) / nz;
    uq_[i] = ((hard ? hi_relaxed_[j] : hi_[j]) - v) / nz;
    if (hard && hard_margin > 0.0) {
      lq_[i] -= hard_margin * std::max(1.0, std::abs(lq_[i]));
      uq_[i] += hard_margin * std::max(1.0, std::abs(uq_[i]));
    }
  }
}

// Step 5: the level's QP on the nullspace; when its own rows cannot all be met with the hard
// ones, phase 1 finds their least violation and phase 2 solves the objective with them widened
// by it, plus `margin` (relative, as the QP's tolerances). Leaves y in qp_[k].x().
QpStatus HierarchicalQp::solveInequalities(int k, int r, int m, int m_hard, double margin,
                                           HqpLevelResult& res) {
  const auto R = W_.topLeftCorner(r, r);
  DenseQp& qp = qp_[k];
  qp.setWarmStart(options_.warm_start);
  QpStatus status = qp.solveFactored(R, g_.head(r), empty_rows_, empty_vec_, P_.topLeftCorner(m, r),
                                     lq_.head(m), uq_.head(m), empty_vec_, empty_vec_);
  res.qp_iterations += qp.iterations();
  if (status != QpStatus::kInfeasible || m == m_hard) return status;

  // Phase 1: least violation of this level's rows, the hard rows kept hard.
  const int mc = m - m_hard, nv = r + mc;
  auto Rs = Rs_.topLeftCorner(nv, nv);
  Rs.setZero();
  Rs.diagonal().head(r).setConstant(std::sqrt(options_.regularization));
  Rs.diagonal().tail(mc).setOnes();
  gs_.head(nv).setZero();
  int rows = 0;
  for (int i = 0; i < m; ++i) {
    const bool hard = i < m_hard;
    for (int side = 0; side < (hard ? 1 : 2); ++side) {
      if (!hard && !std::isfinite(side == 0 ? lq_[i] : uq_[i])) continue;
      auto row = Ps_.row(rows).head(nv);
      row.setZero();
      row.head(r) = P_.row(i).head(r);
      if (hard) {
        lqs_[rows] = lq_[i];
        uqs_[rows] = uq_[i];
      } else if (side == 0) {  // p·y + w ≥ lower
        row[r + i - m_hard] = 1.0;
        lqs_[rows] = lq_[i];
        uqs_[rows] = kInf;
      } else {  // p·y − w ≤ upper
        row[r + i - m_hard] = -1.0;
        lqs_[rows] = -kInf;
        uqs_[rows] = uq_[i];
      }
      ++rows;
    }
  }
  const QpStatus s1 = slack_qp_.solveFactored(Rs, gs_.head(nv), empty_rows_, empty_vec_,
                                              Ps_.topLeftCorner(rows, nv), lqs_.head(rows),
                                              uqs_.head(rows), empty_vec_, empty_vec_);
  res.qp_iterations += slack_qp_.iterations();
  if (!hasSolution(s1)) return s1;

  // Phase 2: the level's objective with its rows widened by the violation found.
  for (int i = m_hard; i < m; ++i) {
    const double w = std::max(0.0, slack_qp_.x()[r + i - m_hard]);
    lq_[i] -= w + margin * std::max(1.0, std::abs(lq_[i]));
    uq_[i] += w + margin * std::max(1.0, std::abs(uq_[i]));
  }
  status = qp.solveFactored(R, g_.head(r), empty_rows_, empty_vec_, P_.topLeftCorner(m, r),
                            lq_.head(m), uq_.head(m), empty_vec_, empty_vec_);
  res.qp_iterations += qp.iterations();
  res.used_slack = true;
  return status;
}

bool HierarchicalQp::solveLevel(int k) {
  const auto t0 = std::chrono::steady_clock::now();
  HqpLevelResult& res = results_[k];
  res = HqpLevelResult{};
  const int eb = eq_begin_[k], me = eq_begin_[k + 1] - eq_begin_[k];
  const int ib = in_begin_[k], ie = in_begin_[k + 1];
  const int r = r_;
  QpStatus status = QpStatus::kOptimal;
  int rank = 0;
  const auto elapsed = [&] {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  };

  if (r > 0) {
    rank = formObjective(eb, me, r);
    int m_hard = 0;
    const int m = projectInequalities(ib, ie, r, m_hard);
    const double tol = options_.qp.feasibility_tolerance;
    status = solveInequalities(k, r, m, m_hard, 10.0 * tol, res);
    if (!hasSolution(status) && m_hard > 0) {
      // y = 0 meets the hard rows, so a failure here is the active-set method losing its way
      // on them: the levels above leave many rows active at once, often more than the nullspace
      // has dimensions, and roundoff at such a degenerate vertex reads as an infeasibility
      // proof. Widened by a margin far above roundoff (and far below any figure the controller
      // reads) the vertex is no longer degenerate. See docs/hqp.md, "Degenerate vertices".
      setBounds(m, m_hard, kRetryMargin * tol);
      res.used_slack = false;
      status = solveInequalities(k, r, m, m_hard, kRetryMargin * tol, res);
      res.widened_hard_rows = true;
    }
    if (!hasSolution(status)) {
      res.status = status;
      res.time_us = elapsed();
      return false;
    }
    x_.noalias() += Z_.leftCols(r) * qp_[k].x();
  }

  // Residuals, slacks, and the widened bounds that the levels below must keep.
  if (me > 0) {
    ex_.head(me).noalias() = E_.middleRows(eb, me) * x_;
    res.equality_residual = (ex_.head(me) - be_.segment(eb, me)).norm();
  }
  // Rows above are re-relaxed only where the margin let this level move past their bounds.
  const int from = res.widened_hard_rows ? 0 : ib;
  if (ie > from) dx_.segment(from, ie - from).noalias() = D_.middleRows(from, ie - from) * x_;
  for (int j = from; j < ib; ++j) {
    lo_relaxed_[j] = std::min(lo_relaxed_[j], dx_[j]);
    hi_relaxed_[j] = std::max(hi_relaxed_[j], dx_[j]);
  }
  double slack2 = 0.0;
  for (int j = ib; j < ie; ++j) {
    const double v = dx_[j];
    const double w = std::max({0.0, lo_[j] - v, v - hi_[j]});
    slack_[j] = w;
    slack2 += w * w;
    lo_relaxed_[j] = std::min(lo_[j], v);
    hi_relaxed_[j] = std::max(hi_[j], v);
  }
  res.slack_norm = std::sqrt(slack2);
  if (rank > 0) {  // hand down the directions the task did not see
    Z_next_.leftCols(r - rank) = Z_.middleCols(rank, r - rank);
    Z_.swap(Z_next_);
    r_ = r - rank;
  }
  res.nullspace_dim = r_;
  res.status = status;
  res.time_us = elapsed();
  return true;
}

}  // namespace walkex::control
