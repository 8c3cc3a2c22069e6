#include "walkex/plan/nlp/ipopt_solver.hpp"

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <optional>
#include <sstream>

#include <IpIpoptApplication.hpp>
#include <IpJournalist.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

namespace walkex::plan::nlp {
namespace {

using Ipopt::Index;
using Ipopt::Number;

/// Adds the scope's wall time to a total.
class Timed {
 public:
  explicit Timed(double& total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
  ~Timed() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point t0_;
};

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(Problem& p, bool hessian, bool with_constraints, const ProgressFn& progress)
      : p_(p), hessian_(hessian), progress_(progress), t0_(std::chrono::steady_clock::now()) {
    p_.setHessianWithConstraints(with_constraints);
  }
  Eigen::VectorXd x_final;
  double cost_final = 0.0;
  double evaluation_s = 0.0;  ///< in the problem's callbacks: costs, constraints, derivatives

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = p_.variableCount();
    m = p_.constraintCount();
    nnz_jac = p_.jacobianNonzeros();
    nnz_h = hessian_ ? p_.hessianNonzeros() : 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    p_.bounds(Eigen::Map<Eigen::VectorXd>(xl, n), Eigen::Map<Eigen::VectorXd>(xu, n), Eigen::Map<Eigen::VectorXd>(gl, m),
              Eigen::Map<Eigen::VectorXd>(gu, m));
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) p_.start(Eigen::Map<Eigen::VectorXd>(x, n));
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    const Timed t(evaluation_s);
    f = p_.cost(x);
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    const Timed t(evaluation_s);
    p_.costGradient(x, Eigen::Map<Eigen::VectorXd>(g, n));
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    const Timed t(evaluation_s);
    p_.constraintValues(x, Eigen::Map<Eigen::VectorXd>(g, m));
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    const Timed t(evaluation_s);
    if (values == nullptr) {
      p_.jacobianStructure(rows, cols);
    } else {
      p_.jacobianValues(x, values);
    }
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* rows, Index* cols,
              Number* values) override {
    if (!hessian_) return false;
    const Timed t(evaluation_s);
    if (values == nullptr) {
      p_.hessianStructure(rows, cols);
    } else {
      p_.hessianValues(x, obj_factor, lambda, values);
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj, Number inf_pr, Number inf_du, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (progress_)
      progress_({iter, obj, inf_pr, inf_du, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count()});
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index, const Number*,
                         const Number*, Number obj, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_final = Eigen::Map<const Eigen::VectorXd>(x, n);
    cost_final = obj;
  }

 private:
  Problem& p_;
  bool hessian_;
  ProgressFn progress_;
  std::chrono::steady_clock::time_point t0_;
};

/// Collects Ipopt's output (the derivative checker's verdict is printed, not returned).
class StringJournal : public Ipopt::Journal {
 public:
  StringJournal() : Ipopt::Journal("walkex", Ipopt::J_ITERSUMMARY) {}
  std::string text;

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* s) override { text += s; }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* fmt, va_list ap) override {
    char buf[4096];
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    text += buf;
  }
  void FlushBufferImpl() override {}
};

std::string statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return "Ipopt_Error_" + std::to_string(static_cast<int>(s));
  }
}

}  // namespace

SolveReport solve(Problem& problem, const IpoptOptions& o, const ProgressFn& progress) {
  const bool cost_hessian = o.hessian == "cost", exact = o.hessian == "exact";
  // Our normal-equations solver is Ipopt's MA27 (normal_equations.hpp): it needs the diagonal
  // primal block of a limited-memory Hessian with Sherman–Morrison.
  const bool normal_equations = o.linear_solver == "normal-equations";
  if (normal_equations && (o.hessian != "limited-memory" || o.limited_memory_aug_solver != "sherman-morrison"))
    throw std::invalid_argument("nlp: linear_solver normal-equations needs hessian limited-memory with limited_memory_aug_solver sherman-morrison");
  if (cost_hessian && !problem.costHessianAvailable()) throw std::invalid_argument("nlp: hessian 'cost' needs every cost's Hessian");
  if (exact && !problem.lagrangianHessianAvailable())
    throw std::invalid_argument("nlp: hessian 'exact' needs every cost's and every constraint set's Hessian");
  if (!cost_hessian && !exact && o.hessian != "limited-memory")
    throw std::invalid_argument("nlp: hessian: expected limited-memory, cost or exact, got '" + o.hessian + "'");
  Ipopt::SmartPtr<Adapter> nlp = new Adapter(problem, cost_hessian || exact, exact, progress);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();  // fresh per solve
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", o.print_level);
  app->Options()->SetNumericValue("tol", o.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", o.constraint_tolerance);
  app->Options()->SetIntegerValue("max_iter", o.derivative_test ? 0 : o.max_iterations);
  app->Options()->SetNumericValue("acceptable_tol", o.acceptable_tolerance);
  app->Options()->SetNumericValue("acceptable_constr_viol_tol", o.acceptable_constraint_tolerance);
  app->Options()->SetIntegerValue("acceptable_iter", o.acceptable_iterations);
  app->Options()->SetNumericValue("acceptable_obj_change_tol", o.acceptable_objective_change);
  // The algorithm's choices: a value Ipopt does not know would otherwise be dropped with a warning
  // and the solve run on its default.
  const auto choose = [&](const char* option, const std::string& value) {
    if (!app->Options()->SetStringValue(option, value))
      throw std::invalid_argument(std::string("nlp: Ipopt has no ") + option + " '" + value + "'");
  };
  if (o.mehrotra) {
    app->Options()->SetStringValue("mehrotra_algorithm", "yes");  // it sets the μ strategy and oracle itself
  } else {
    choose("mu_strategy", o.mu_strategy);
    choose("mu_oracle", o.mu_oracle);
  }
  choose("alpha_for_y", o.alpha_for_y);
  if (normal_equations) {
    choose("linear_solver", "ma27");
    choose("linear_system_scaling", "none");
  } else {
    choose("linear_solver", o.linear_solver);
  }
  app->Options()->SetStringValue("hessian_approximation", cost_hessian || exact ? "exact" : "limited-memory");
  app->Options()->SetIntegerValue("limited_memory_max_history", o.limited_memory_history);
  choose("limited_memory_aug_solver", o.limited_memory_aug_solver);
  if (o.quadratic_problem)
    for (const char* option : {"jac_c_constant", "jac_d_constant", "hessian_constant"}) app->Options()->SetStringValue(option, "yes");
  Ipopt::SmartPtr<StringJournal> journal;
  if (o.derivative_test) {
    app->Options()->SetStringValue("derivative_test", exact ? "second-order" : "first-order");
    app->Options()->SetNumericValue("derivative_test_tol", o.derivative_test_tolerance);
    app->Options()->SetNumericValue("derivative_test_perturbation", o.derivative_test_perturbation);
    // At the point given, not at Ipopt's random perturbation of it (radius 10 by default): there
    // the step problem's cost gradient showed ~1.1e-4 errors on many entries that grew tenfold at
    // h = 1e-8 — forward-difference round-off, ε·|f|/h, of a large cost — not wrong derivatives.
    app->Options()->SetNumericValue("point_perturbation_radius", 0.0);
    journal = new StringJournal();
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt: initialisation failed");
  if (Ipopt::IsValid(journal)) {
    journal->SetAllPrintLevels(Ipopt::J_NONE);
    journal->SetPrintLevel(Ipopt::J_NLP, Ipopt::J_WARNING);  // the checker's lines and verdict
    app->Jnlst()->AddJournal(Ipopt::GetRawPtr(journal));
  }
  std::optional<KktScope> kkt;
  if (normal_equations) kkt.emplace(problem.constraintCount());
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  SolveReport r;
  r.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.evaluation_time_s = nlp->evaluation_s;
  r.status = statusName(status);
  r.linear_solver = o.linear_solver;
  if (kkt) {
    const KktStats& k = kkt->stats();
    r.linear_solver_s = k.analysis_s + k.factorization_s + k.solve_s;
    r.kkt = k;
    if (*k.refused) r.status += std::string(" (normal equations: ") + k.refused + ")";
  }
  r.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::IsValid(app->Statistics())) r.iterations = app->Statistics()->IterationCount();
  if (nlp->x_final.size() == problem.variableCount()) {
    r.final_cost = nlp->cost_final;
    r.max_constraint_violation = problem.maxViolation(nlp->x_final.data());
    if (!o.derivative_test) problem.setValues(nlp->x_final.data());
  }
  if (Ipopt::IsValid(journal)) {
    // The checker marks each entry beyond its tolerance with '*' at the line start and ends with
    // "Derivative checker detected N error(s)."
    std::istringstream in(journal->text);
    r.derivative_errors = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("* ", 0) == 0) r.derivative_report += line + "\n";
      const auto at = line.find("Derivative checker detected");
      if (at != std::string::npos) r.derivative_errors = std::stoi(line.substr(at + 28));
    }
  }
  return r;
}

}  // namespace walkex::plan::nlp
