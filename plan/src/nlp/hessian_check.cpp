#include "walkex/plan/nlp/hessian_check.hpp"

#include <cmath>
#include <sstream>
#include <vector>

namespace walkex::plan::nlp {
namespace {

/// ∇f + Jᵀλ at x.
Eigen::VectorXd lagrangianGradient(Problem& p, const Eigen::VectorXd& x,
                                   const Eigen::VectorXd& lambda, const std::vector<int>& rows,
                                   const std::vector<int>& cols, std::vector<double>& values) {
  Eigen::VectorXd g(x.size());
  p.costGradient(x.data(), g);
  p.jacobianValues(x.data(), values.data());
  for (size_t k = 0; k < values.size(); ++k) g[cols[k]] += values[k] * lambda[rows[k]];
  return g;
}

}  // namespace

std::string HessianCheck::describe() const {
  std::ostringstream s;
  s << beyond << " entries beyond the tolerance (" << undeclared << " not declared); worst "
    << worst << " at (" << row << ", " << col << ")";
  return s.str();
}

HessianCheck checkLagrangianHessian(Problem& p, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& lambda, bool with_constraints, double h,
                                    double tolerance) {
  const int n = p.variableCount();
  p.setHessianWithConstraints(with_constraints);
  const int nnz_h = p.hessianNonzeros();
  std::vector<int> hr(nnz_h), hc(nnz_h);
  std::vector<double> hv(nnz_h);
  p.hessianStructure(hr.data(), hc.data());
  p.hessianValues(x.data(), 1.0, lambda.data(), hv.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::Matrix<char, Eigen::Dynamic, Eigen::Dynamic> declared =
      Eigen::Matrix<char, Eigen::Dynamic, Eigen::Dynamic>::Zero(n, n);
  for (int k = 0; k < nnz_h; ++k) {
    H(hr[k], hc[k]) += hv[k];
    declared(hr[k], hc[k]) = 1;
  }

  const int nnz_j = p.jacobianNonzeros();
  std::vector<int> jr(nnz_j), jc(nnz_j);
  std::vector<double> jv(nnz_j);
  p.jacobianStructure(jr.data(), jc.data());
  Eigen::MatrixXd H_fd(n, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    H_fd.col(i) = (lagrangianGradient(p, xp, lambda, jr, jc, jv) -
                   lagrangianGradient(p, xm, lambda, jr, jc, jv)) /
                  (2 * h);
  }
  HessianCheck c;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      const double fd = 0.5 * (H_fd(i, j) + H_fd(j, i));
      const double e = std::abs(H(i, j) - fd) / (1.0 + std::abs(fd));
      if (e > c.worst) c.worst = e, c.row = i, c.col = j;
      if (e > tolerance) {
        ++c.beyond;
        c.undeclared += !declared(i, j);
      }
    }
  return c;
}

}  // namespace walkex::plan::nlp
