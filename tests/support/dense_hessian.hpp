// The Lagrangian's Hessian a Problem gives Ipopt, as a dense lower triangle: for tests that
// compare two ways of computing it entry by entry.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "walkex/plan/nlp/problem.hpp"

namespace walkex::test {

/// factor·∇²f + Σ λ_i ∇²g_i at x (the constraints' as the problem is set), plus `delta` on the
/// diagonal through Problem::addToHessianDiagonal when it is not 0.
inline Eigen::MatrixXd denseHessian(plan::nlp::Problem& problem, const Eigen::VectorXd& x,
                                    double factor, const Eigen::VectorXd& lambda,
                                    double delta = 0.0) {
  const int nnz = problem.hessianNonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz);
  problem.hessianStructure(rows.data(), cols.data());
  problem.hessianValues(x.data(), factor, lambda.data(), values.data());
  if (delta != 0.0) problem.addToHessianDiagonal(delta, values.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(x.size(), x.size());
  for (int k = 0; k < nnz; ++k) H(rows[k], cols[k]) += values[k];
  return H;
}

}  // namespace walkex::test
