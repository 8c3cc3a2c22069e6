// Ipopt as an independent oracle for dense QPs (interior point, exact Hessian):
//   min ½xᵀGx + gᵀx  s.t.  Cx = d, lower ≤ Ax ≤ upper, lb ≤ x ≤ ub.
#pragma once

#include <Eigen/Core>

namespace walkex::test {

struct IpoptQpResult {
  bool solved = false;      ///< Ipopt reported Solve_Succeeded
  bool infeasible = false;  ///< Ipopt reported Infeasible_Problem_Detected
  Eigen::VectorXd x;
};

IpoptQpResult solveQpWithIpopt(const Eigen::MatrixXd& G, const Eigen::VectorXd& g,
                               const Eigen::MatrixXd& C, const Eigen::VectorXd& d,
                               const Eigen::MatrixXd& A, const Eigen::VectorXd& lower,
                               const Eigen::VectorXd& upper, const Eigen::VectorXd& lb,
                               const Eigen::VectorXd& ub);

}  // namespace walkex::test
