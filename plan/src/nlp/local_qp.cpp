#include "walkex/plan/nlp/local_qp.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace walkex::plan::nlp {
namespace {

/// Every row of a problem at once, linear: J·x within the rows' bounds shifted by g(x*) − J·x*.
class Linearized : public ConstraintSet {
 public:
  Linearized(std::vector<Nonzero> nz, std::vector<double> values, Eigen::VectorXd lower,
             Eigen::VectorXd upper)
      : ConstraintSet("linearized"),
        nz_(std::move(nz)),
        values_(std::move(values)),
        lower_(std::move(lower)),
        upper_(std::move(upper)) {}
  int rows() const override { return static_cast<int>(lower_.size()); }
  void bounds(Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) const override {
    lower = lower_;
    upper = upper_;
  }
  void jacobianStructure(const std::vector<VariableSet>&, std::vector<Nonzero>& nz) const override {
    nz = nz_;
  }
  void evaluate(const Variables& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g.setZero();
    for (size_t k = 0; k < nz_.size(); ++k)
      g[nz_[k].row] += values_[k] * x.segment(nz_[k].set)[nz_[k].index];
  }
  void jacobian(const Variables&, double* values) const override {
    std::copy(values_.begin(), values_.end(), values);
  }
  bool hasHessian() const override { return true; }  // linear: no entries

 private:
  std::vector<Nonzero> nz_;
  std::vector<double> values_;
  Eigen::VectorXd lower_, upper_;
};

/// One of the problem's costs, used as it is.
class Borrowed : public CostTerm {
 public:
  explicit Borrowed(const CostTerm& c) : CostTerm(c.name()), c_(c) {}
  double evaluate(const Variables& x) const override { return c_.evaluate(x); }
  void addGradient(const Variables& x, Eigen::Ref<Eigen::VectorXd> gradient) const override {
    c_.addGradient(x, gradient);
  }
  bool hasHessian() const override { return c_.hasHessian(); }
  void hessianStructure(const std::vector<VariableSet>& sets,
                        std::vector<std::pair<int, int>>& entries) const override {
    c_.hessianStructure(sets, entries);
  }
  void hessianValues(const Variables& x, double* values) const override {
    c_.hessianValues(x, values);
  }

 private:
  const CostTerm& c_;
};

}  // namespace

Problem localQp(Problem& problem, const Eigen::VectorXd& at) {
  const int n = problem.variableCount(), m = problem.constraintCount(),
            nnz = problem.jacobianNonzeros();
  if (at.size() != n)
    throw std::invalid_argument("nlp: localQp: the point has " + std::to_string(at.size()) +
                                " entries, the problem " + std::to_string(n));
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz);
  problem.jacobianStructure(rows.data(), cols.data());
  problem.jacobianValues(at.data(), values.data());
  Eigen::VectorXd xl(n), xu(n), gl(m), gu(m), g(m);
  problem.bounds(xl, xu, gl, gu);
  problem.constraintValues(at.data(), g);

  // g(x*) + J(x − x*) within [gl, gu]  ⇔  J·x within [gl, gu] − (g(x*) − J·x*).
  Eigen::VectorXd shift = g;
  std::vector<int> set_of(n), index_in(n);
  int o = 0;
  for (size_t s = 0; s < problem.variableSets().size(); ++s)
    for (int i = 0; i < problem.variableSets()[s].size(); ++i, ++o)
      set_of[o] = static_cast<int>(s), index_in[o] = i;
  std::vector<Nonzero> nz(nnz);
  for (int k = 0; k < nnz; ++k) {
    shift[rows[k]] -= values[k] * at[cols[k]];
    nz[k] = {rows[k], set_of[cols[k]], index_in[cols[k]]};
  }
  for (int r = 0; r < m; ++r) {
    if (gl[r] > -kInfinity) gl[r] -= shift[r];
    if (gu[r] < kInfinity) gu[r] -= shift[r];
  }

  Problem qp;
  for (const VariableSet& s : problem.variableSets()) qp.addVariables(s);
  qp.addConstraints(
      std::make_unique<Linearized>(std::move(nz), std::move(values), std::move(gl), std::move(gu)));
  for (const auto& c : problem.costs()) qp.addCost(std::make_unique<Borrowed>(*c));
  return qp;
}

}  // namespace walkex::plan::nlp
