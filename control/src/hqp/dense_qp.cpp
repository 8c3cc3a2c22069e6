// Goldfarb–Idnani dual active-set QP. Notation follows the paper: G = LLᵀ, J = L⁻ᵀQ and
// L⁻¹N_A = Q[R; 0] for the active normals N_A. For a candidate normal n, d = Jᵀn splits into
// d₁ (active part) and d₂; the primal step direction is z = J₂d₂ and the change of the active
// multipliers per unit step is r = R⁻¹d₁. Constraints are kept in the form nᵀx ≥ b.
#include "walkex/control/hqp/dense_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dense_linalg.hpp"

namespace walkex::control {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

const char* toString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kRedundantEqualities:
      return "optimal (redundant equalities skipped)";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration limit";
    case QpStatus::kNumericalFailure:
      return "numerical failure";
    case QpStatus::kInvalidInput:
      return "invalid input";
  }
  return "?";
}

DenseQp::DenseQp(int max_variables, int max_equalities, int max_rows, QpOptions options)
    : options_(options),
      max_n_(max_variables),
      max_eq_(max_equalities),
      max_rows_(max_rows),
      L_(Eigen::MatrixXd::Zero(max_variables, max_variables)),
      J_(Eigen::MatrixXd::Zero(max_variables, max_variables)),
      R_(Eigen::MatrixXd::Zero(max_variables, max_variables)),
      x_(Eigen::VectorXd::Zero(max_variables)),
      x0_(Eigen::VectorXd::Zero(max_variables)),
      step_d_(Eigen::VectorXd::Zero(max_variables)),
      z_(Eigen::VectorXd::Zero(max_variables)),
      r_(Eigen::VectorXd::Zero(max_variables)),
      u_(Eigen::VectorXd::Zero(max_variables)),
      tmp_(Eigen::VectorXd::Zero(max_variables)),
      row_norm_(Eigen::VectorXd::Zero(max_rows)),
      lambda_eq_(Eigen::VectorXd::Zero(max_equalities)),
      lambda_rows_(Eigen::VectorXd::Zero(max_rows)),
      lambda_bounds_(Eigen::VectorXd::Zero(max_variables)),
      ax_(Eigen::VectorXd::Zero(max_rows)) {
  active_.resize(max_variables);
  previous_active_.reserve(max_variables);
  is_active_.resize(max_equalities + 2 * max_rows + 2 * max_variables);
}

bool DenseQp::checkSizes(Eigen::Index n, const MatrixRef& C, const VectorRef& d, const MatrixRef& A,
                         const VectorRef& lower, const VectorRef& upper, const VectorRef& lb,
                         const VectorRef& ub) {
  if (n <= 0 || n > max_n_ || C.rows() > max_eq_ || A.rows() > max_rows_) return false;
  if ((C.rows() > 0 && C.cols() != n) || d.size() != C.rows()) return false;
  if ((A.rows() > 0 && A.cols() != n) || lower.size() != A.rows() || upper.size() != A.rows())
    return false;
  if (lb.size() != ub.size() || (lb.size() != 0 && lb.size() != n)) return false;
  if (!C.allFinite() || !d.allFinite() || !A.allFinite()) return false;
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    if (!(lower[i] <= upper[i])) return false;
  for (Eigen::Index i = 0; i < lb.size(); ++i)
    if (!(lb[i] <= ub[i])) return false;
  return true;
}

QpStatus DenseQp::solve(const MatrixRef& G, const VectorRef& g, const MatrixRef& C,
                        const VectorRef& d, const MatrixRef& A, const VectorRef& lower,
                        const VectorRef& upper, const VectorRef& lb, const VectorRef& ub) {
  const Eigen::Index n = g.size();
  if (!checkSizes(n, C, d, A, lower, upper, lb, ub) || G.rows() != n || G.cols() != n ||
      !G.allFinite() || !g.allFinite())
    return status_ = QpStatus::kInvalidInput;
  auto L = L_.topLeftCorner(n, n);
  L = G;
  if (!detail::choleskyInPlace(L)) return status_ = QpStatus::kInvalidInput;
  detail::invertUpper(L.transpose(), J_.topLeftCorner(n, n));
  return run(g, C, d, A, lower, upper, lb, ub);
}

QpStatus DenseQp::solveFactored(const MatrixRef& R, const VectorRef& g, const MatrixRef& C,
                                const VectorRef& d, const MatrixRef& A, const VectorRef& lower,
                                const VectorRef& upper, const VectorRef& lb, const VectorRef& ub) {
  const Eigen::Index n = g.size();
  if (!checkSizes(n, C, d, A, lower, upper, lb, ub) || R.rows() != n || R.cols() != n ||
      !R.allFinite() || !g.allFinite())
    return status_ = QpStatus::kInvalidInput;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(std::abs(R(i, i)) > 0.0)) return status_ = QpStatus::kInvalidInput;
  L_.topLeftCorner(n, n) = R.transpose();
  detail::invertUpper(R, J_.topLeftCorner(n, n));
  return run(g, C, d, A, lower, upper, lb, ub);
}

double DenseQp::normalDot(int id, const Eigen::Ref<const Eigen::VectorXd>& v) const {
  if (id < me_) return C_->row(id).dot(v);
  int j = id - me_;
  if (j < 2 * mi_) {
    const double s = A_->row(j / 2).dot(v);
    return (j % 2 == 0) ? s : -s;
  }
  j -= 2 * mi_;
  return (j % 2 == 0) ? v[j / 2] : -v[j / 2];
}

double DenseQp::rhs(int id) const {
  if (id < me_) return (*d_rhs_)[id];
  int j = id - me_;
  if (j < 2 * mi_) return (j % 2 == 0) ? (*lower_)[j / 2] : -(*upper_)[j / 2];
  j -= 2 * mi_;
  return (j % 2 == 0) ? (*lb_)[j / 2] : -(*ub_)[j / 2];
}

void DenseQp::computeStep(int id, bool with_direction) {
  const Eigen::Index n = n_;
  auto J = J_.topLeftCorner(n, n);
  auto d = step_d_.head(n);
  if (id >= me_ + 2 * mi_) {  // a bound: Jᵀe_v is a row of J
    const int j = id - me_ - 2 * mi_;
    d = J.row(j / 2).transpose();
    if (j % 2) d = -d;
  } else {
    auto nv = tmp_.head(n);
    if (id < me_) {
      nv = C_->row(id).transpose();
    } else {
      const int j = id - me_;
      nv = A_->row(j / 2).transpose();
      if (j % 2) nv = -nv;
    }
    d.noalias() = J.transpose() * nv;
  }
  if (!with_direction) return;
  z_.head(n).noalias() = J.rightCols(n - q_) * d.tail(n - q_);
  // r = R⁻¹ d₁ by back substitution.
  for (int i = q_ - 1; i >= 0; --i) {
    double s = d[i];
    for (int k = i + 1; k < q_; ++k) s -= R_(i, k) * r_[k];
    r_[i] = s / R_(i, i);
  }
}

bool DenseQp::addToActiveSet(int id) {
  const Eigen::Index n = n_, m = n - q_;
  auto J = J_.topLeftCorner(n, n);
  auto d = step_d_.head(n);
  // One Householder reflection H with H d₂ = (α, 0, …, 0), applied to J₂'s columns (J₂ ← J₂H):
  // any orthogonal change of J₂ keeps J = L⁻ᵀQ, and one reflection costs less than m − 1
  // Givens rotations.
  auto d2 = d.tail(m);
  const double norm2 = d2.norm();
  if (!(norm2 > options_.dependence_tolerance * d.norm())) return false;
  if (m > 1) {
    const double alpha = d2[0] > 0 ? -norm2 : norm2;
    auto v = r_.segment(q_, m);  // r_ beyond q_ is free scratch here
    v = d2;
    v[0] -= alpha;
    const double tau = 1.0 / (-alpha * v[0]);  // 2 / vᵀv, since vᵀv = −2αv₀
    auto w = tmp_.head(n);
    w.noalias() = J.rightCols(m) * v;
    J.rightCols(m).noalias() -= (tau * w) * v.transpose();
    d2.setZero();
    d2[0] = alpha;
  }
  R_.col(q_).head(q_ + 1) = d.head(q_ + 1);
  active_[q_] = id;
  is_active_[id] = 1;
  ++q_;
  return true;
}

void DenseQp::dropFromActiveSet(int position) {
  const Eigen::Index n = n_;
  auto J = J_.topLeftCorner(n, n);
  is_active_[active_[position]] = 0;
  for (int j = position; j < q_ - 1; ++j) {
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    active_[j] = active_[j + 1];
    u_[j] = u_[j + 1];
  }
  --q_;
  // R is now upper Hessenberg from `position` on: restore it with rotations of rows (j, j+1).
  for (int j = position; j < q_; ++j) {
    double c, s, h;
    detail::givens(R_(j, j), R_(j + 1, j), c, s, h);
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int k = j + 1; k < q_; ++k) {
      const double a = R_(j, k), b = R_(j + 1, k);
      R_(j, k) = c * a + s * b;
      R_(j + 1, k) = -s * a + c * b;
    }
    detail::rotateColumns(J, j, j + 1, c, s);
  }
}

void DenseQp::solveFace() {
  // x = x₀ + J₁w, u = R⁻¹w with w = R⁻ᵀ(b_A − N_Aᵀx₀): the optimum on the active face.
  auto w = tmp_.head(q_);
  for (int j = 0; j < q_; ++j) {
    double s = rhs(active_[j]) - normalDot(active_[j], x0_.head(n_));
    for (int i = 0; i < j; ++i) s -= R_(i, j) * w[i];
    w[j] = s / R_(j, j);
  }
  for (int i = q_ - 1; i >= 0; --i) {
    double s = w[i];
    for (int k = i + 1; k < q_; ++k) s -= R_(i, k) * u_[k];
    u_[i] = s / R_(i, i);
  }
  x_.head(n_) = x0_.head(n_);
  x_.head(n_).noalias() += J_.topLeftCorner(n_, q_) * w;
}

double DenseQp::violation(int id) const {
  const double b = rhs(id);
  if (!std::isfinite(b)) return -kInf;
  if (id < me_) return b - normalDot(id, x_.head(n_));
  const int j = id - me_;
  if (j < 2 * mi_) {  // uses ax_ = A x, refreshed by refreshRowValues()
    const double v = (j % 2 == 0) ? ax_[j / 2] : -ax_[j / 2];
    return (b - v) / row_norm_[j / 2];
  }
  return b - normalDot(id, x_.head(n_));
}

void DenseQp::refreshRowValues() {
  if (mi_ > 0) ax_.head(mi_).noalias() = (*A_) * x_.head(n_);
}

int DenseQp::mostViolated() {
  // Plain loops over rows and bounds (no per-id dispatch): this scan runs every iteration.
  refreshRowValues();
  int best = -1;
  double worst = 0.0;
  const double tol = options_.feasibility_tolerance;
  const auto consider = [&](int id, double excess, double bound, double scale) {
    const double t = tol * std::max(1.0, std::abs(bound) / scale);
    if (excess > t && excess - t > worst) {
      worst = excess - t;
      best = id;
    }
  };
  for (int i = 0; i < mi_; ++i) {
    const int id = me_ + 2 * i;
    const double norm = row_norm_[i];
    if (norm == 0.0 || is_active_[id] || is_active_[id + 1]) continue;
    const double v = ax_[i], lo = (*lower_)[i], up = (*upper_)[i];
    if (v < lo) consider(id, (lo - v) / norm, lo, norm);
    if (v > up) consider(id + 1, (v - up) / norm, up, norm);
  }
  const int first_bound = me_ + 2 * mi_;
  for (int i = 0; i < nb_; ++i) {
    const int id = first_bound + 2 * i;
    if (is_active_[id] || is_active_[id + 1]) continue;
    const double v = x_[i], lo = (*lb_)[i], up = (*ub_)[i];
    if (v < lo) consider(id, lo - v, lo, 1.0);
    if (v > up) consider(id + 1, v - up, up, 1.0);
  }
  return best;
}

// Warm start: put the previous active inequalities on as equalities, take the face optimum,
// then release those whose multipliers came out negative.
void DenseQp::warmStart() {
  const Eigen::Index n = n_;
  const int id_end = me_ + 2 * mi_ + 2 * nb_;
  for (int id : previous_active_) {
    if (id < me_ || id >= id_end) continue;
    const int partner = ((id - me_) % 2 == 0) ? id + 1 : id - 1;
    if (is_active_[id] || is_active_[partner] || q_ >= n_) continue;
    if (!std::isfinite(rhs(id))) continue;
    computeStep(id, /*with_direction=*/false);  // the face is solved afresh below
    if (step_d_.segment(q_, n - q_).norm() <=
        options_.dependence_tolerance * step_d_.head(n).norm())
      continue;
    addToActiveSet(id);
  }
  solveFace();
  for (;;) {
    int worst = -1;
    double most = -options_.feasibility_tolerance;
    for (int j = 0; j < q_; ++j)
      if (!isEquality(active_[j]) && u_[j] < most) most = u_[worst = j];
    if (worst < 0) break;
    dropFromActiveSet(worst);
    solveFace();
  }
}

QpStatus DenseQp::run(const VectorRef& g, const MatrixRef& C, const VectorRef& d,
                      const MatrixRef& A, const VectorRef& lower, const VectorRef& upper,
                      const VectorRef& lb, const VectorRef& ub) {
  n_ = static_cast<int>(g.size());
  me_ = static_cast<int>(C.rows());
  mi_ = static_cast<int>(A.rows());
  nb_ = static_cast<int>(lb.size());
  C_ = &C;
  A_ = &A;
  d_rhs_ = &d;
  lower_ = &lower;
  upper_ = &upper;
  lb_ = &lb;
  ub_ = &ub;
  iterations_ = 0;
  redundant_ = 0;
  q_ = 0;
  std::fill(is_active_.begin(), is_active_.begin() + me_ + 2 * mi_ + 2 * nb_, 0);
  const Eigen::Index n = n_;
  auto J = J_.topLeftCorner(n, n);

  // A zero row constrains nothing but its own right-hand side.
  for (int i = 0; i < mi_; ++i) {
    row_norm_[i] = A.row(i).norm();
    if (row_norm_[i] == 0.0 &&
        (lower[i] > options_.feasibility_tolerance || upper[i] < -options_.feasibility_tolerance))
      return finish(QpStatus::kInfeasible, g);
  }

  // Unconstrained minimum x₀ = −G⁻¹g = −JJᵀg.
  tmp_.head(n).noalias() = J.transpose() * g;
  x0_.head(n).noalias() = -J * tmp_.head(n);
  x_.head(n) = x0_.head(n);

  // Equalities first, each with a full step.
  for (int k = 0; k < me_; ++k) {
    computeStep(k);
    const double dn = step_d_.head(n).norm();
    if (step_d_.segment(q_, n - q_).norm() <= options_.dependence_tolerance * dn || dn == 0.0) {
      const double res = C.row(k).dot(x_.head(n)) - d[k];
      const double cn = C.row(k).norm();
      if (cn == 0.0 ? std::abs(d[k]) <= options_.feasibility_tolerance
                    : std::abs(res) / cn <=
                          options_.feasibility_tolerance * std::max(1.0, std::abs(d[k]) / cn)) {
        ++redundant_;
        continue;
      }
      return finish(QpStatus::kInfeasible, g);
    }
    const double t = (d[k] - C.row(k).dot(x_.head(n))) / normalDot(k, z_.head(n));
    x_.head(n) += t * z_.head(n);
    u_.head(q_) -= t * r_.head(q_);
    u_[q_] = t;
    if (!addToActiveSet(k)) return finish(QpStatus::kNumericalFailure, g);
  }

  const bool same_shape = prev_n_ == n_ && prev_me_ == me_ && prev_mi_ == mi_ && prev_nb_ == nb_;
  if (warm_start_ && same_shape) warmStart();

  for (;;) {
    const int p = mostViolated();
    if (p < 0) return finish(QpStatus::kOptimal, g);
    double u_plus = 0.0;
    bool refined = false;
    for (;;) {
      if (++iterations_ > options_.max_iterations) return finish(QpStatus::kIterationLimit, g);
      computeStep(p);
      // Partial step: the first active inequality whose multiplier would reach zero.
      double t1 = kInf;
      int leaving = -1;
      for (int j = 0; j < q_; ++j) {
        if (isEquality(active_[j]) || r_[j] <= 0.0) continue;
        const double t = u_[j] / r_[j];
        if (t < t1) {
          t1 = t;
          leaving = j;
        }
      }
      // Full step: onto constraint p, unless its normal depends on the active ones.
      const double dn = step_d_.head(n).norm();
      const bool dependent =
          step_d_.segment(q_, n - q_).norm() <= options_.dependence_tolerance * dn;
      const double s_p = normalDot(p, x_.head(n)) - rhs(p);
      const double t2 = dependent ? kInf : -s_p / normalDot(p, z_.head(n));
      if (t1 == kInf && t2 == kInf) {
        // No primal or dual step. At a vertex of many nearly dependent rows that can be
        // roundoff on the face rather than a contradiction: refine once, then judge again.
        if (provesInfeasibility(p)) return finish(QpStatus::kInfeasible, g);
        if (refined || u_plus > 0.0) return finish(QpStatus::kNumericalFailure, g);
        refineOnFace();
        refined = true;
        refreshRowValues();
        if (!isViolated(p)) break;
        continue;
      }
      if (t2 == kInf) {  // step in the dual only
        u_.head(q_) -= t1 * r_.head(q_);
        u_plus += t1;
        dropFromActiveSet(leaving);
        continue;
      }
      const double t = std::min(t1, t2);
      x_.head(n) += t * z_.head(n);
      u_.head(q_) -= t * r_.head(q_);
      u_plus += t;
      if (t2 <= t1) {
        u_[q_] = u_plus;
        if (!addToActiveSet(p)) return finish(QpStatus::kNumericalFailure, g);
        break;
      }
      dropFromActiveSet(leaving);
    }
  }
}

double DenseQp::normOf(int id) const {
  if (id < me_) return C_->row(id).norm();
  if (id < me_ + 2 * mi_) return row_norm_[(id - me_) / 2];
  return 1.0;  // a bound's normal
}

double DenseQp::allowance(int id, double factor) const {
  return factor * options_.feasibility_tolerance * std::max(1.0, std::abs(rhs(id)) / normOf(id));
}

bool DenseQp::allConstraintsMet() {
  const Eigen::Index n = n_;
  refreshRowValues();
  const double slack = 10.0 * options_.feasibility_tolerance;
  for (int k = 0; k < me_; ++k) {
    const double cn = std::max(normOf(k), 1e-300);
    if (std::abs(C_->row(k).dot(x_.head(n)) - (*d_rhs_)[k]) / cn >
        slack * std::max(1.0, std::abs((*d_rhs_)[k]) / cn))
      return false;
  }
  for (int id = me_; id < me_ + 2 * mi_ + 2 * nb_; ++id) {
    if (normOf(id) == 0.0) continue;  // a zero row: its bounds were checked at the start
    if (violation(id) > allowance(id, 10.0)) return false;
  }
  return true;
}

double DenseQp::scaleOf(int id) const { return std::max(normOf(id), std::abs(rhs(id))); }

bool DenseQp::isViolated(int id) const { return violation(id) > allowance(id, 1.0); }

bool DenseQp::provesInfeasibility(int p) const {
  // With r = R⁻¹d₁ ≤ 0 on the inequalities, n_p = N_A r, so every feasible x has
  // n_pᵀx ≤ Σ r_j b_j: b_p beyond that is a contradiction. It proves one only beyond the
  // tolerance within which the rows of the certificate themselves count as met.
  double bound = 0.0, tolerance = scaleOf(p);
  for (int j = 0; j < q_; ++j) {
    bound += r_[j] * rhs(active_[j]);
    tolerance += std::abs(r_[j]) * scaleOf(active_[j]);
  }
  return rhs(p) - bound > 10.0 * options_.feasibility_tolerance * tolerance;
}

void DenseQp::refineOnFace() {
  // N_Aᵀ J₁ = Rᵀ, so x += J₁w with Rᵀw = b_A − N_Aᵀx puts x back on the face, by the shortest
  // step in the metric of G; the multipliers are left as they are.
  auto w = tmp_.head(q_);
  for (int j = 0; j < q_; ++j) {
    double s = rhs(active_[j]) - normalDot(active_[j], x_.head(n_));
    for (int i = 0; i < j; ++i) s -= R_(i, j) * w[i];
    w[j] = s / R_(j, j);
  }
  x_.head(n_).noalias() += J_.topLeftCorner(n_, q_) * w;
}

QpStatus DenseQp::finish(QpStatus candidate, const VectorRef& g) {
  const Eigen::Index n = n_;
  if (candidate == QpStatus::kOptimal) {
    // Never call an x optimal that violates a constraint: check them all once more. The steps
    // that reached a vertex of many nearly dependent rows can leave one of its own rows off by
    // more than the tolerance (measured: 1.2e-8 at a 14-row vertex of a WBC-shaped level); one
    // refinement on the face removes that, and is taken only then.
    if (!allConstraintsMet()) {
      refineOnFace();
      if (!allConstraintsMet()) candidate = QpStatus::kNumericalFailure;
    }
    if (candidate == QpStatus::kOptimal && redundant_ > 0)
      candidate = QpStatus::kRedundantEqualities;
  }
  lambda_eq_.head(me_).setZero();
  lambda_rows_.head(mi_).setZero();
  lambda_bounds_.head(nb_).setZero();
  previous_active_.clear();
  for (int j = 0; j < q_; ++j) {
    const int id = active_[j];
    if (id < me_) {
      lambda_eq_[id] = u_[j];
      continue;
    }
    previous_active_.push_back(id);
    int k = id - me_;
    if (k < 2 * mi_) {
      lambda_rows_[k / 2] = (k % 2 == 0) ? u_[j] : -u_[j];
    } else {
      k -= 2 * mi_;
      lambda_bounds_[k / 2] = (k % 2 == 0) ? u_[j] : -u_[j];
    }
  }
  prev_n_ = n_;
  prev_me_ = me_;
  prev_mi_ = mi_;
  prev_nb_ = nb_;
  // ½‖Lᵀx‖² + gᵀx with L lower-triangular.
  double quad = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    double s = 0.0;
    for (Eigen::Index i = j; i < n; ++i) s += L_(i, j) * x_[i];
    quad += s * s;
  }
  objective_ = 0.5 * quad + g.dot(x_.head(n));
  status_ = candidate;
  return candidate;
}

}  // namespace walkex::control
