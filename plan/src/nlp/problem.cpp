#include "walkex/plan/nlp/problem.hpp"

#include <algorithm>

namespace walkex::plan::nlp {

int Variables::index(const std::string& name) const {
  for (size_t k = 0; k < sets_.size(); ++k)
    if (sets_[k].name == name) return static_cast<int>(k);
  throw std::invalid_argument("nlp: no variable set '" + name + "'");
}

int Variables::offset(int set) const {
  int o = 0;
  for (int k = 0; k < set; ++k) o += sets_[k].size();
  return o;
}

Eigen::Map<const Eigen::VectorXd> Variables::segment(int set) const {
  return {x_ + offset(set), sets_.at(set).size()};
}

int Problem::addVariables(VariableSet set) {
  for (const auto& s : sets_)
    if (s.name == set.name)
      throw std::invalid_argument("nlp: variable set '" + set.name + "' added twice");
  if (set.lower.size() != set.size() || set.upper.size() != set.size())
    throw std::invalid_argument("nlp: variable set '" + set.name + "': bounds of the wrong size");
  sets_.push_back(std::move(set));
  built_ = false;
  return static_cast<int>(sets_.size()) - 1;
}

void Problem::addConstraints(std::unique_ptr<ConstraintSet> c) {
  constraints_.push_back(std::move(c));
  built_ = false;
}

void Problem::addCost(std::unique_ptr<CostTerm> c) {
  costs_.push_back(std::move(c));
  hess_built_ = false;
}

int Problem::variableCount() const {
  int n = 0;
  for (const auto& s : sets_) n += s.size();
  return n;
}

int Problem::constraintCount() const {
  int m = 0;
  for (const auto& c : constraints_) m += c->rows();
  return m;
}

void Problem::buildStructure() {
  if (built_) return;
  structure_.assign(constraints_.size(), {});
  nnz_offset_.assign(constraints_.size() + 1, 0);
  for (size_t k = 0; k < constraints_.size(); ++k) {
    constraints_[k]->jacobianStructure(sets_, structure_[k]);
    for (const Nonzero& z : structure_[k]) {
      if (z.row < 0 || z.row >= constraints_[k]->rows() || z.set < 0 ||
          z.set >= static_cast<int>(sets_.size()) || z.index < 0 || z.index >= sets_[z.set].size())
        throw std::logic_error("nlp: constraint set '" + constraints_[k]->name() +
                               "' declares a nonzero outside its block");
    }
    nnz_offset_[k + 1] = nnz_offset_[k] + static_cast<int>(structure_[k].size());
  }
  built_ = true;
}

int Problem::jacobianNonzeros() {
  buildStructure();
  return nnz_offset_.back();
}

void Problem::bounds(Eigen::Ref<Eigen::VectorXd> xl, Eigen::Ref<Eigen::VectorXd> xu,
                     Eigen::Ref<Eigen::VectorXd> gl, Eigen::Ref<Eigen::VectorXd> gu) const {
  int o = 0;
  for (const auto& s : sets_) {
    xl.segment(o, s.size()) = s.lower;
    xu.segment(o, s.size()) = s.upper;
    o += s.size();
  }
  int r = 0;
  for (const auto& c : constraints_) {
    c->bounds(gl.segment(r, c->rows()), gu.segment(r, c->rows()));
    r += c->rows();
  }
}

void Problem::start(Eigen::Ref<Eigen::VectorXd> x) const {
  int o = 0;
  for (const auto& s : sets_) {
    x.segment(o, s.size()) = s.values;
    o += s.size();
  }
}

double Problem::cost(const double* x) const {
  const Variables v(sets_, x);
  double f = 0.0;
  for (const auto& c : costs_) f += c->evaluate(v);
  return f;
}

void Problem::costGradient(const double* x, Eigen::Ref<Eigen::VectorXd> gradient) const {
  const Variables v(sets_, x);
  gradient.setZero();
  for (const auto& c : costs_) c->addGradient(v, gradient);
}

void Problem::constraintValues(const double* x, Eigen::Ref<Eigen::VectorXd> g) const {
  const Variables v(sets_, x);
  int r = 0;
  for (const auto& c : constraints_) {
    c->evaluate(v, g.segment(r, c->rows()));
    r += c->rows();
  }
}

void Problem::jacobianStructure(int* rows, int* cols) {
  buildStructure();
  const Variables v(sets_, nullptr);
  int r = 0, k = 0;
  for (size_t c = 0; c < constraints_.size(); ++c) {
    for (const Nonzero& z : structure_[c]) {
      rows[k] = r + z.row;
      cols[k] = v.offset(z.set) + z.index;
      ++k;
    }
    r += constraints_[c]->rows();
  }
}

void Problem::jacobianValues(const double* x, double* values) {
  buildStructure();
  const Variables v(sets_, x);
  for (size_t c = 0; c < constraints_.size(); ++c)
    constraints_[c]->jacobian(v, values + nnz_offset_[c]);
}

bool Problem::costHessianAvailable() const {
  for (const auto& c : costs_)
    if (!c->hasHessian()) return false;
  return true;
}

bool Problem::lagrangianHessianAvailable() const {
  if (!costHessianAvailable()) return false;
  for (const auto& c : constraints_)
    if (!c->hasHessian()) return false;
  return true;
}

void Problem::setHessianWithConstraints(bool with_constraints) {
  if (with_constraints != hess_constraints_) hess_built_ = false;
  hess_constraints_ = with_constraints;
}

void Problem::setHessianDiagonal(bool every) {
  if (every != hess_diagonal_) hess_built_ = false;
  hess_diagonal_ = every;
}

void Problem::addToHessianDiagonal(double delta, double* values) {
  buildHessian();
  if (!hess_diagonal_)
    throw std::logic_error("nlp: addToHessianDiagonal needs setHessianDiagonal(true)");
  for (int slot : hess_diagonal_slot_) values[slot] += delta;
}

void Problem::setHessianWithout(const std::vector<std::string>& names) {
  if (names != hess_without_) hess_built_ = false;
  hess_without_ = names;
}

void Problem::buildHessian() {
  if (hess_built_) return;
  const size_t parts = costs_.size() + (hess_constraints_ ? constraints_.size() : 0);
  std::vector<std::vector<std::pair<int, int>>> per(parts);
  const int n = variableCount();
  // Every declared entry as (row, col, where it came from: part k's i-th, flattened; −1 for the
  // diagonal's own), bucketed by row, then each row's sorted by column: the merged entries in
  // (row, col) order and each declaration's slot in one pass.
  std::vector<size_t> first(parts + 1, 0);
  for (size_t k = 0; k < parts; ++k) {
    const bool cost = k < costs_.size();
    if (cost) {
      costs_[k]->hessianStructure(sets_, per[k]);
    } else {
      const ConstraintSet& c = *constraints_[k - costs_.size()];
      if (std::find(hess_without_.begin(), hess_without_.end(), c.name()) == hess_without_.end())
        c.hessianStructure(sets_, per[k]);
    }
    for (const auto& e : per[k])
      if (e.first < e.second || e.second < 0 || e.first >= n)
        throw std::logic_error(
            "nlp: " +
            (cost ? "cost '" + costs_[k]->name()
                  : "constraint set '" + constraints_[k - costs_.size()]->name()) +
            "' declares a Hessian entry outside the lower triangle");
    first[k + 1] = first[k] + per[k].size();
  }
  std::vector<int> row_start(n + 2, 0);
  for (const auto& entries : per)
    for (const auto& e : entries) ++row_start[e.first + 2];
  if (hess_diagonal_)
    for (int i = 0; i < n; ++i) ++row_start[i + 2];
  for (int r = 0; r < n; ++r) row_start[r + 2] += row_start[r + 1];
  std::vector<std::pair<int, long>> by_row(
      row_start[n + 1]);  // (col, origin), rows one after another
  for (size_t k = 0; k < parts; ++k)
    for (size_t i = 0; i < per[k].size(); ++i)
      by_row[row_start[per[k][i].first + 1]++] = {per[k][i].second,
                                                  static_cast<long>(first[k] + i)};
  if (hess_diagonal_)
    for (int i = 0; i < n; ++i) by_row[row_start[i + 1]++] = {i, -1};
  std::vector<int> slot_of(first[parts]);
  hess_entries_.clear();
  hess_diagonal_slot_.assign(hess_diagonal_ ? n : 0, -1);
  for (int r = 0, begin = 0; r < n; begin = row_start[++r]) {
    const auto b = by_row.begin() + begin, e = by_row.begin() + row_start[r + 1];
    std::sort(b, e);
    for (auto it = b; it != e; ++it) {
      if (it == b || it->first != (it - 1)->first) hess_entries_.emplace_back(r, it->first);
      const int slot = static_cast<int>(hess_entries_.size()) - 1;
      if (it->second >= 0) {
        slot_of[static_cast<size_t>(it->second)] = slot;
      } else {
        hess_diagonal_slot_[r] = slot;
      }
    }
  }
  hess_slot_.assign(parts, {});
  size_t most = 0;
  for (size_t k = 0; k < parts; ++k) {
    hess_slot_[k].assign(slot_of.begin() + static_cast<long>(first[k]),
                         slot_of.begin() + static_cast<long>(first[k + 1]));
    most = std::max(most, per[k].size());
  }
  hess_scratch_.resize(most);
  hess_built_ = true;
}

int Problem::hessianNonzeros() {
  buildHessian();
  return static_cast<int>(hess_entries_.size());
}

void Problem::hessianStructure(int* rows, int* cols) {
  buildHessian();
  for (size_t i = 0; i < hess_entries_.size(); ++i)
    rows[i] = hess_entries_[i].first, cols[i] = hess_entries_[i].second;
}

void Problem::hessianValues(const double* x, double factor, const double* lambda, double* values) {
  buildHessian();
  const Variables v(sets_, x);
  std::fill(values, values + hess_entries_.size(), 0.0);
  for (size_t k = 0; k < costs_.size(); ++k) {
    costs_[k]->hessianValues(v, hess_scratch_.data());
    for (size_t i = 0; i < hess_slot_[k].size(); ++i)
      values[hess_slot_[k][i]] += factor * hess_scratch_[i];
  }
  if (!hess_constraints_) return;
  if (lambda == nullptr)
    throw std::logic_error("nlp: the Lagrangian's Hessian needs the multipliers");
  int row = 0;
  for (size_t c = 0; c < constraints_.size(); ++c) {
    const std::vector<int>& slots = hess_slot_[costs_.size() + c];
    if (!slots.empty()) {
      constraints_[c]->hessianValues(v, lambda + row, hess_scratch_.data());
      for (size_t i = 0; i < slots.size(); ++i) values[slots[i]] += hess_scratch_[i];
    }
    row += constraints_[c]->rows();
  }
}

void Problem::setHessianMultiplierFloor(double floor,
                                        const std::map<std::string, double>& per_set) {
  for (auto& c : constraints_) {
    const auto own = per_set.find(c->name());
    c->setHessianMultiplierFloor(own != per_set.end() ? own->second : floor);
  }
}

double Problem::maxViolation(const double* x) const {
  const int n = variableCount(), m = constraintCount();
  Eigen::VectorXd xl(n), xu(n), gl(m), gu(m), g(m);
  bounds(xl, xu, gl, gu);
  constraintValues(x, g);
  double worst = 0.0;
  for (int i = 0; i < m; ++i) worst = std::max({worst, gl[i] - g[i], g[i] - gu[i]});
  for (int i = 0; i < n; ++i) worst = std::max({worst, xl[i] - x[i], x[i] - xu[i]});
  return worst;
}

std::vector<std::pair<std::string, double>> Problem::costBreakdown(const double* x) const {
  const Variables v(sets_, x);
  std::vector<std::pair<std::string, double>> out;
  for (const auto& c : costs_) out.emplace_back(c->name(), c->evaluate(v));
  return out;
}

void Problem::setValues(const double* x) {
  int o = 0;
  for (auto& s : sets_) {
    s.values = Eigen::Map<const Eigen::VectorXd>(x + o, s.size());
    o += s.size();
  }
}

}  // namespace walkex::plan::nlp
