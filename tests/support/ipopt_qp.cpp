#include "ipopt_qp.hpp"

#include <limits>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace walkex::test {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class QpNlp : public Ipopt::TNLP {
 public:
  QpNlp(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const Eigen::MatrixXd& C,
        const Eigen::VectorXd& d, const Eigen::MatrixXd& A, const Eigen::VectorXd& lower,
        const Eigen::VectorXd& upper, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub)
      : G_(G), g_(g), C_(C), d_(d), A_(A), lower_(lower), upper_(upper), lb_(lb), ub_(ub) {
    rows_.resize(C.rows() + A.rows(), G.rows());
    rows_ << C, A;
  }
  Eigen::VectorXd x;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Index>(G_.rows());
    m = static_cast<Index>(rows_.rows());
    nnz_jac = m * n;  // dense, declared from the sizes alone
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    const double big = 1e19;  // Ipopt's "no bound"
    for (Index i = 0; i < n; ++i) {
      xl[i] = lb_.size() ? std::max(lb_[i], -big) : -big;
      xu[i] = ub_.size() ? std::min(ub_[i], big) : big;
    }
    for (Index i = 0; i < m; ++i) {
      if (i < C_.rows()) {
        gl[i] = gu[i] = d_[i];
      } else {
        gl[i] = std::max(lower_[i - C_.rows()], -big);
        gu[i] = std::min(upper_[i - C_.rows()], big);
      }
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x0, bool, Number*, Number*, Index, bool,
                          Number*) override {
    for (Index i = 0; i < n; ++i) x0[i] = 0.0;
    return true;
  }
  bool eval_f(Index n, const Number* xp, bool, Number& f) override {
    Eigen::Map<const Eigen::VectorXd> xv(xp, n);
    f = 0.5 * xv.dot(G_ * xv) + g_.dot(xv);
    return true;
  }
  bool eval_grad_f(Index n, const Number* xp, bool, Number* grad) override {
    Eigen::Map<const Eigen::VectorXd> xv(xp, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = G_ * xv + g_;
    return true;
  }
  bool eval_g(Index n, const Number* xp, bool, Index m, Number* gv) override {
    Eigen::Map<const Eigen::VectorXd> xv(xp, n);
    Eigen::Map<Eigen::VectorXd>(gv, m) = rows_ * xv;
    return true;
  }
  bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    Index k = 0;
    for (Index i = 0; i < m; ++i)
      for (Index j = 0; j < n; ++j, ++k) {
        if (values) {
          values[k] = rows_(i, j);
        } else {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
    return true;
  }
  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) {
        if (values) {
          values[k] = obj_factor * G_(i, j);
        } else {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn s, Index n, const Number* xp, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status = s;
    x = Eigen::Map<const Eigen::VectorXd>(xp, n);
  }

 private:
  const Eigen::MatrixXd& G_;
  const Eigen::VectorXd& g_;
  const Eigen::MatrixXd& C_;
  const Eigen::VectorXd& d_;
  const Eigen::MatrixXd& A_;
  const Eigen::VectorXd& lower_;
  const Eigen::VectorXd& upper_;
  const Eigen::VectorXd& lb_;
  const Eigen::VectorXd& ub_;
  Eigen::MatrixXd rows_;
};

}  // namespace

IpoptQpResult solveQpWithIpopt(const Eigen::MatrixXd& G, const Eigen::VectorXd& g,
                               const Eigen::MatrixXd& C, const Eigen::VectorXd& d,
                               const Eigen::MatrixXd& A, const Eigen::VectorXd& lower,
                               const Eigen::VectorXd& upper, const Eigen::VectorXd& lb,
                               const Eigen::VectorXd& ub) {
  Ipopt::SmartPtr<QpNlp> nlp = new QpNlp(G, g, C, d, A, lower, upper, lb, ub);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();  // fresh per solve
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-13);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-12);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);  // solve the QP as stated
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetIntegerValue("max_iter", 3000);
  IpoptQpResult out;
  if (app->Initialize() != Ipopt::Solve_Succeeded) return out;
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  out.solved = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
  out.infeasible = st == Ipopt::Infeasible_Problem_Detected;
  out.x = nlp->x;
  return out;
}

}  // namespace walkex::test
