#include "walkex/plan/nlp/ipopt_solver.hpp"

#include <algorithm>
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
  ~Timed() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point t0_;
};

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(Problem& p, bool hessian, bool with_constraints, const ProgressFn& progress,
          const std::function<bool()>& stop, const Duals* start, int iteration_offset,
          double carry_until)
      : p_(p),
        hessian_(hessian),
        progress_(progress),
        stop_(stop),
        start_(start),
        iteration_offset_(iteration_offset),
        carry_until_(carry_until),
        t0_(std::chrono::steady_clock::now()) {
    p_.setHessianWithConstraints(with_constraints);
    if (carry_until_ > 0.0) p_.setHessianDiagonal(true);
  }
  Eigen::VectorXd x_final;
  Duals duals_final;
  double cost_final = 0.0;
  double evaluation_s = 0.0;  ///< in the problem's callbacks: costs, constraints, derivatives
  int regularized = 0;        ///< iterations whose step had δ_x > 0
  bool stopped = false;       ///< the stop predicate ended the solve

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = p_.variableCount();
    m = p_.constraintCount();
    nnz_jac = p_.jacobianNonzeros();
    nnz_h = hessian_ ? p_.hessianNonzeros() : 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    p_.bounds(Eigen::Map<Eigen::VectorXd>(xl, n), Eigen::Map<Eigen::VectorXd>(xu, n),
              Eigen::Map<Eigen::VectorXd>(gl, m), Eigen::Map<Eigen::VectorXd>(gu, m));
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) p_.start(Eigen::Map<Eigen::VectorXd>(x, n));
    if ((init_z || init_lambda) && start_ == nullptr)
      return false;  // asked only with warm_start_init_point, set with a start
    if (init_z) {
      Eigen::Map<Eigen::VectorXd>(z_l, n) = start_->lower;
      Eigen::Map<Eigen::VectorXd>(z_u, n) = start_->upper;
    }
    if (init_lambda) Eigen::Map<Eigen::VectorXd>(lambda, m) = start_->constraints;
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
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    const Timed t(evaluation_s);
    if (values == nullptr) {
      p_.jacobianStructure(rows, cols);
    } else {
      p_.jacobianValues(x, values);
    }
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index, Index* rows, Index* cols, Number* values) override {
    if (!hessian_) return false;
    const Timed t(evaluation_s);
    if (values == nullptr) {
      p_.hessianStructure(rows, cols);
    } else {
      p_.hessianValues(x, obj_factor, lambda, values);
      if (carry_ > 0.0) p_.addToHessianDiagonal(carry_, values);
      carried_ = carry_;
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj, Number inf_pr,
                             Number inf_du, Number, Number, Number ipopts, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    // The step to this iterate had the carried δ (added at the last Hessian) and Ipopt's own.
    const double carried = iter > 0 ? carried_ : 0.0, regularization = carried + ipopts;
    if (regularization > 0.0) ++regularized;
    // Ipopt's restoration phase solves a problem of its own: its steps carry nothing on (its first
    // Hessian may still get what the last regular step left).
    const double next = regularization * kCarryDecrease;
    carry_ = carry_until_ > 0.0 && mode == Ipopt::RegularMode && next >= carry_until_ ? next : 0.0;
    if (progress_)
      progress_({iteration_offset_ + iter, obj, inf_pr, inf_du,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(),
                 regularization, carried});
    if (stop_ && stop_()) {
      stopped = true;
      return false;  // Ipopt ends with User_Requested_Stop at this iterate
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index m, const Number*, const Number* lambda,
                         Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_final = Eigen::Map<const Eigen::VectorXd>(x, n);
    duals_final.lower = Eigen::Map<const Eigen::VectorXd>(z_l, n);
    duals_final.upper = Eigen::Map<const Eigen::VectorXd>(z_u, n);
    duals_final.constraints = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    cost_final = obj;
  }

 private:
  Problem& p_;
  bool hessian_;
  ProgressFn progress_;
  std::function<bool()> stop_;
  const Duals* start_;
  int iteration_offset_;
  // The inertia correction carried over: what the next Hessian gets, what the last one got.
  static constexpr double kCarryDecrease = 1.0 / 3.0;  // Ipopt's perturb_dec_fact
  double carry_until_, carry_ = 0.0, carried_ = 0.0;
  std::chrono::steady_clock::time_point t0_;
};

/// Collects Ipopt's output (the derivative checker's verdict is printed, not returned).
class StringJournal : public Ipopt::Journal {
 public:
  StringJournal() : Ipopt::Journal("walkex", Ipopt::J_ITERSUMMARY) {}
  std::string text;

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* s) override {
    text += s;
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* fmt,
                  va_list ap) override {
    char buf[4096];
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    text += buf;
  }
  void FlushBufferImpl() override {}
};

std::string statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    default:
      return "Ipopt_Error_" + std::to_string(static_cast<int>(s));
  }
}

/// One Ipopt run from the sets' values (and `start`'s multipliers when set); its iterations
/// are reported to `progress` after `iteration_offset` earlier ones.
/// The options' consistency with each other and with the problem: a solve asked for what it
/// cannot do is refused before Ipopt starts.
void checkOptions(const Problem& problem, const IpoptOptions& o) {
  const bool cost_hessian = o.hessian == "cost", exact = o.hessian == "exact";
  // Our normal-equations solver is Ipopt's MA27 (normal_equations.hpp): it needs the diagonal
  // primal block of a limited-memory Hessian with Sherman–Morrison.
  const bool normal_equations = o.linear_solver == "normal-equations";
  if (normal_equations &&
      (o.hessian != "limited-memory" || o.limited_memory_aug_solver != "sherman-morrison"))
    throw std::invalid_argument(
        "nlp: linear_solver normal-equations needs hessian limited-memory with "
        "limited_memory_aug_solver sherman-morrison");
  if (cost_hessian && !problem.costHessianAvailable())
    throw std::invalid_argument("nlp: hessian 'cost' needs every cost's Hessian");
  if (exact && !problem.lagrangianHessianAvailable())
    throw std::invalid_argument(
        "nlp: hessian 'exact' needs every cost's and every constraint set's Hessian");
  if (!cost_hessian && !exact && o.hessian != "limited-memory")
    throw std::invalid_argument("nlp: hessian: expected limited-memory, cost or exact, got '" +
                                o.hessian + "'");
}

void setTolerances(Ipopt::IpoptApplication& app, const IpoptOptions& o) {
  app.Options()->SetStringValue("sb", "yes");
  app.Options()->SetIntegerValue("print_level", o.print_level);
  if (!app.Options()->SetIntegerValue("min_refinement_steps", o.min_refinement_steps))
    throw std::invalid_argument("nlp: Ipopt refuses min_refinement_steps " +
                                std::to_string(o.min_refinement_steps));
  app.Options()->SetNumericValue("tol", o.tolerance);
  app.Options()->SetNumericValue("constr_viol_tol", o.constraint_tolerance);
  app.Options()->SetIntegerValue("max_iter", o.derivative_test ? 0 : o.max_iterations);
  app.Options()->SetNumericValue("acceptable_tol", o.acceptable_tolerance);
  app.Options()->SetNumericValue("acceptable_constr_viol_tol", o.acceptable_constraint_tolerance);
  app.Options()->SetIntegerValue("acceptable_iter", o.acceptable_iterations);
  app.Options()->SetNumericValue("acceptable_obj_change_tol", o.acceptable_objective_change);
}

/// The algorithm's choices: a value Ipopt does not know would otherwise be dropped with a warning
/// and the solve run on its default.
void setAlgorithm(Ipopt::IpoptApplication& app, const IpoptOptions& o) {
  const bool second_order = o.hessian == "cost" || o.hessian == "exact";
  const bool normal_equations = o.linear_solver == "normal-equations";
  const auto choose = [&](const char* option, const std::string& value) {
    if (!app.Options()->SetStringValue(option, value))
      throw std::invalid_argument(std::string("nlp: Ipopt has no ") + option + " '" + value + "'");
  };
  if (o.mehrotra) {
    app.Options()->SetStringValue("mehrotra_algorithm",
                                  "yes");  // it sets the μ strategy and oracle itself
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
    const auto ordering =
        std::find_if(kMumpsOrderings.begin(), kMumpsOrderings.end(),
                     [&](const auto& named) { return o.mumps_ordering == named.first; });
    if (ordering == kMumpsOrderings.end())
      throw std::invalid_argument("nlp: mumps_ordering: no ordering '" + o.mumps_ordering + "'");
    app.Options()->SetIntegerValue("mumps_pivot_order", ordering->second);
  }
  app.Options()->SetStringValue("hessian_approximation", second_order ? "exact" : "limited-memory");
  const auto number = [&](const char* option, double value) {
    if (!app.Options()->SetNumericValue(option, value))
      throw std::invalid_argument(std::string("nlp: Ipopt refuses ") + option + " " +
                                  std::to_string(value));
  };
  if ((second_order) && o.hessian_perturbation_first > 0.0)
    number("first_hessian_perturbation", o.hessian_perturbation_first);
  if ((second_order) && o.hessian_perturbation_increase > 0.0)
    for (const char* option : {"perturb_inc_fact_first", "perturb_inc_fact"})
      number(option, o.hessian_perturbation_increase);
  if (o.jacobian_regularization != "always" && o.jacobian_regularization != "when-singular")
    throw std::invalid_argument(
        "nlp: jacobian_regularization: expected always or when-singular, got '" +
        o.jacobian_regularization + "'");
  app.Options()->SetStringValue("perturb_always_cd",
                                o.jacobian_regularization == "always" ? "yes" : "no");
  app.Options()->SetIntegerValue("limited_memory_max_history", o.limited_memory_history);
  choose("limited_memory_aug_solver", o.limited_memory_aug_solver);
  if (o.quadratic_problem)
    for (const char* option : {"jac_c_constant", "jac_d_constant", "hessian_constant"})
      app.Options()->SetStringValue(option, "yes");
}

/// A primal-dual start (solve()'s `start`) at the barrier parameter and push the options give.
void setWarmStart(Ipopt::IpoptApplication& app, const IpoptOptions& o) {
  app.Options()->SetStringValue("warm_start_init_point", "yes");
  app.Options()->SetNumericValue("mu_init", o.warm_start_mu);
  for (const char* option :
       {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
        "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
    app.Options()->SetNumericValue(option, o.warm_start_push);
}

/// Ipopt's first-order derivative checker instead of a solve; its report goes to the journal.
Ipopt::SmartPtr<StringJournal> setDerivativeTest(Ipopt::IpoptApplication& app,
                                                 const IpoptOptions& o) {
  // First derivatives only, whichever Hessian the options name: Ipopt's second-order checker
  // takes minutes on these problems (166 s on the drive); nlp/hessian_check.hpp checks the
  // Hessian against differences of the gradient instead.
  app.Options()->SetStringValue("derivative_test", "first-order");
  app.Options()->SetNumericValue("derivative_test_tol", o.derivative_test_tolerance);
  app.Options()->SetNumericValue("derivative_test_perturbation", o.derivative_test_perturbation);
  // At the point given, not at Ipopt's random perturbation of it (radius 10 by default): there
  // the step problem's cost gradient showed ~1.1e-4 errors on many entries that grew tenfold at
  // h = 1e-8 — forward-difference round-off, ε·|f|/h, of a large cost — not wrong derivatives.
  app.Options()->SetNumericValue("point_perturbation_radius", 0.0);
  return new StringJournal();
}

/// The checker's verdict: it marks each entry beyond its tolerance with '*' at the line start
/// and ends with "Derivative checker detected N error(s)."
void readDerivativeCheck(const StringJournal& journal, SolveReport& r) {
  std::istringstream in(journal.text);
  r.derivative_errors = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("* ", 0) == 0) r.derivative_report += line + "\n";
    const auto at = line.find("Derivative checker detected");
    if (at != std::string::npos) r.derivative_errors = std::stoi(line.substr(at + 28));
  }
}

SolveReport solveOnce(Problem& problem, const IpoptOptions& o, const ProgressFn& progress,
                      const Duals* start, int iteration_offset) {
  checkOptions(problem, o);
  const bool exact = o.hessian == "exact", second_order = o.hessian == "cost" || exact;
  const bool normal_equations = o.linear_solver == "normal-equations";
  problem.setHessianMultiplierFloor(o.hessian_multiplier_floor, o.hessian_multiplier_floors);
  problem.setHessianWithout(exact ? o.hessian_without : std::vector<std::string>{});
  Ipopt::SmartPtr<Adapter> nlp =
      new Adapter(problem, second_order, exact, progress, o.stop, start, iteration_offset,
                  exact ? o.hessian_regularization_carry_until : 0.0);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();  // fresh per solve
  setTolerances(*app, o);
  setAlgorithm(*app, o);
  if (start != nullptr) setWarmStart(*app, o);
  Ipopt::SmartPtr<StringJournal> journal;
  if (o.derivative_test) journal = setDerivativeTest(*app, o);
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    throw std::runtime_error("Ipopt: initialisation failed");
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
  r.regularized_iterations = nlp->regularized;
  r.stopped = nlp->stopped;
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
    r.duals = nlp->duals_final;
    if (!o.derivative_test) problem.setValues(nlp->x_final.data());
  }
  r.phases =
      o.hessian + "/" + o.linear_solver + " " + std::to_string(r.iterations) + " " + r.status;
  if (Ipopt::IsValid(journal)) readDerivativeCheck(*journal, r);
  return r;
}

/// `later`'s solve appended to `r`: iterations, times and phases summed, the rest `later`'s.
SolveReport then(const SolveReport& r, SolveReport later) {
  later.iterations += r.iterations;
  later.solve_time_s += r.solve_time_s;
  later.evaluation_time_s += r.evaluation_time_s;
  if (r.linear_solver_s >= 0.0) {  // our KKT solver's, in the limited-memory runs
    later.linear_solver_s = r.linear_solver_s + std::max(0.0, later.linear_solver_s);
    later.linear_solver = r.linear_solver;
    later.kkt += r.kkt;
  }
  later.newton_iterations += r.newton_iterations;
  later.regularized_iterations += r.regularized_iterations;
  later.phases = r.phases + "; " + later.phases;
  return later;
}

/// The options of the Newton phase: the Lagrangian's exact Hessian, with MUMPS (our KKT solver
/// needs a limited-memory Hessian's diagonal primal block), for at most `iterations`.
IpoptOptions newtonPhase(IpoptOptions o, int iterations) {
  o.hessian = "exact";
  o.linear_solver = "mumps";
  o.max_iterations = iterations;
  o.newton_after = 0;
  return o;
}

}  // namespace

SolveReport solve(Problem& problem, const IpoptOptions& o, const ProgressFn& progress,
                  const Duals* start) {
  if (start != nullptr && !start->fit(problem.variableCount(), problem.constraintCount()))
    throw std::invalid_argument(
        "nlp: the multipliers to start from are of " + std::to_string(start->lower.size()) +
        " variables and " + std::to_string(start->constraints.size()) +
        " constraints; the problem has " + std::to_string(problem.variableCount()) + " and " +
        std::to_string(problem.constraintCount()));
  if (o.newton_after <= 0 || o.derivative_test || o.quadratic_problem) {
    SolveReport r = solveOnce(problem, o, progress, start, 0);
    if (o.hessian == "exact" && !o.derivative_test)
      r.newton_iterations = r.iterations;  // every one Newton's
    return r;
  }
  if (o.hessian != "limited-memory")
    throw std::invalid_argument("nlp: newton_after finishes a limited-memory solve; hessian is '" +
                                o.hessian + "'");
  if (!problem.lagrangianHessianAvailable())
    throw std::invalid_argument(
        "nlp: newton_after needs every cost's and every constraint set's Hessian");
  SolveReport first;  // the limited-memory phase; none from a primal-dual start
  const Duals* from = start;
  Eigen::VectorXd x_from(problem.variableCount());  // where the Newton phase starts
  problem.start(x_from);
  if (start == nullptr) {
    IpoptOptions limited = o;
    limited.newton_after = 0;
    limited.max_iterations = std::min(o.newton_after, o.max_iterations);
    first = solveOnce(problem, limited, progress, nullptr, 0);
    if (first.success || first.stopped || first.duals.empty() ||
        first.iterations >= o.max_iterations)
      return first;
    from = &first.duals;
    problem.start(x_from);
  }
  SolveReport newton = solveOnce(problem, newtonPhase(o, o.max_iterations - first.iterations),
                                 progress, from, first.iterations);
  newton.newton_iterations = newton.iterations;
  newton = start == nullptr ? then(first, newton) : newton;
  if (newton.success || newton.stopped || newton.iterations >= o.max_iterations) return newton;
  // The Newton phase failed (the exact Hessian far from convex, a restoration that failed): the
  // limited-memory method goes on from where the Newton phase started, nothing of it lost.
  problem.setValues(x_from.data());
  IpoptOptions limited = o;
  limited.newton_after = 0;
  limited.max_iterations = o.max_iterations - newton.iterations;
  return then(newton, solveOnce(problem, limited, progress, from, newton.iterations));
}

}  // namespace walkex::plan::nlp
