// Small dense kernels on caller-owned storage, so that the QP and the hierarchical solver can
// run without allocating: Cholesky, inverse of an upper-triangular matrix, Givens rotations and
// Householder QR (plain and column-pivoted) in place.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace walkex::control::detail {

using MatRef = Eigen::Ref<Eigen::MatrixXd>;
using VecRef = Eigen::Ref<Eigen::VectorXd>;

/// Lower Cholesky factor in place (strict upper part left untouched). False if A is not
/// numerically positive definite.
inline bool choleskyInPlace(MatRef A) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = A(j, j) - A.row(j).head(j).squaredNorm();
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    A(j, j) = d;
    for (Eigen::Index i = j + 1; i < n; ++i)
      A(i, j) = (A(i, j) - A.row(i).head(j).dot(A.row(j).head(j))) / d;
  }
  return true;
}

/// X = U⁻¹ for upper-triangular U (only its upper triangle is read; U may be an expression such
/// as L.transpose(), which is not copied). X may not alias U. Column-oriented back substitution:
/// the inner loop is an axpy on a contiguous column of X.
template <typename Upper>
void invertUpper(const Upper& U, MatRef X) {
  const Eigen::Index n = U.rows();
  X.setZero();
  for (Eigen::Index j = 0; j < n; ++j) {
    auto x = X.col(j);
    x[j] = 1.0;
    for (Eigen::Index k = j; k >= 0; --k) {
      if (x[k] == 0.0) continue;  // block-diagonal factors: most of X stays zero
      x[k] /= U(k, k);
      if (k > 0) x.head(k) -= x[k] * U.col(k).head(k);
    }
  }
}

/// Rotation [c s; −s c] with [c s; −s c]·[a; b] = [h; 0], h ≥ 0 when b ≠ 0.
inline void givens(double a, double b, double& c, double& s, double& h) {
  if (b == 0.0) {
    c = 1.0;
    s = 0.0;
    h = a;
    return;
  }
  h = std::hypot(a, b);
  c = a / h;
  s = b / h;
}

/// Applies the rotation to columns (i, j) of M: M_i ← c M_i + s M_j, M_j ← −s M_i + c M_j.
inline void rotateColumns(MatRef M, Eigen::Index i, Eigen::Index j, double c, double s) {
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    const double a = M(r, i), b = M(r, j);
    M(r, i) = c * a + s * b;
    M(r, j) = -s * a + c * b;
  }
}

/// Householder QR in place: on return R is in the upper triangle of A, the reflectors below
/// it (with implicit unit leading entry) and their coefficients in tau (size min(m, n)).
/// With pivoting (perm non-null, size n), columns are chosen by largest remaining norm and the
/// factorisation stops once that norm falls below tol · (largest initial column norm); the
/// number of steps taken, the numerical rank, is returned. colnorm is scratch of size n.
inline Eigen::Index householderQr(MatRef A, VecRef tau, int* perm = nullptr, double tol = 0.0,
                                  VecRef* colnorm = nullptr) {
  const Eigen::Index m = A.rows(), n = A.cols(), kmax = std::min(m, n);
  double ref = 0.0;
  if (perm) {
    for (Eigen::Index j = 0; j < n; ++j) {
      perm[j] = static_cast<int>(j);
      (*colnorm)[j] = A.col(j).squaredNorm();
      ref = std::max(ref, (*colnorm)[j]);
    }
  }
  for (Eigen::Index k = 0; k < kmax; ++k) {
    if (perm) {
      Eigen::Index best = k;
      for (Eigen::Index j = k + 1; j < n; ++j)
        if ((*colnorm)[j] > (*colnorm)[best]) best = j;
      // Recompute the chosen norm exactly: the downdated values drift.
      const double exact = A.col(best).tail(m - k).squaredNorm();
      if (!(exact > tol * tol * ref) || ref == 0.0) return k;
      if (best != k) {
        A.col(k).swap(A.col(best));
        std::swap((*colnorm)[k], (*colnorm)[best]);
        std::swap(perm[k], perm[best]);
      }
    }
    auto x = A.col(k).tail(m - k);
    const double normx = x.norm();
    if (normx == 0.0) {
      tau[k] = 0.0;
      continue;
    }
    const double alpha = x[0] > 0 ? -normx : normx;
    const double v0 = x[0] - alpha;
    // v = x − α e₁ scaled so that v₀ = 1; H = I − τ v vᵀ with τ = −v₀/α.
    x.tail(m - k - 1) /= v0;
    tau[k] = -v0 / alpha;
    x[0] = alpha;
    for (Eigen::Index j = k + 1; j < n; ++j) {
      auto col = A.col(j).tail(m - k);
      const double w = tau[k] * (col[0] + x.tail(m - k - 1).dot(col.tail(m - k - 1)));
      col[0] -= w;
      col.tail(m - k - 1) -= w * x.tail(m - k - 1);
      if (perm) (*colnorm)[j] -= col[0] * col[0];
    }
  }
  return kmax;
}

/// y ← H_0 H_1 … H_{k−1} y, with the reflectors left by householderQr in A (applies Q).
inline void applyQ(const Eigen::Ref<const Eigen::MatrixXd>& A,
                   const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Index k, VecRef y) {
  const Eigen::Index m = A.rows();
  for (Eigen::Index j = k - 1; j >= 0; --j) {
    const auto v = A.col(j).tail(m - j - 1);
    const double w = tau[j] * (y[j] + v.dot(y.tail(m - j - 1)));
    y[j] -= w;
    y.tail(m - j - 1) -= w * v;
  }
}

}  // namespace walkex::control::detail
