#include "walkex/plan/costs.hpp"

namespace walkex::plan {
namespace {

constexpr int kX = 0, kXd = 1;  // the planner's first two sets

int setOffset(const std::vector<nlp::VariableSet>& sets, int set) {
  int o = 0;
  for (int k = 0; k < set; ++k) o += sets[k].size();
  return o;
}

/// (a, b) ordered into the lower triangle.
std::pair<int, int> lower(int a, int b) { return a >= b ? std::pair{a, b} : std::pair{b, a}; }

}  // namespace

TerminalPosture::TerminalPosture(const Grid& grid, const Eigen::VectorXd& nominal,
                                 std::vector<int> joints, double weight)
    : CostTerm("terminal_posture"),
      grid_(grid),
      nominal_(nominal),
      joints_(std::move(joints)),
      w_(weight) {}

double TerminalPosture::evaluate(const nlp::Variables& v) const {
  const auto x = v.segment(kX).segment(grid_.intervals() * grid_.nx(), grid_.nx());
  double f = 0.0;
  for (int j : joints_) f += w_ * (x[j] - nominal_[j]) * (x[j] - nominal_[j]);
  return f;
}

void TerminalPosture::addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const int o = v.offset(kX) + grid_.intervals() * grid_.nx();
  const auto x = v.segment(kX).segment(grid_.intervals() * grid_.nx(), grid_.nx());
  for (int j : joints_) g[o + j] += 2.0 * w_ * (x[j] - nominal_[j]);
}

WheelSpeedDifference::WheelSpeedDifference(const Grid& grid, std::vector<std::array<int, 2>> pairs,
                                           double radius, double weight)
    : CostTerm("wheel_speed_difference"),
      grid_(grid),
      pairs_(std::move(pairs)),
      r_(radius),
      w_(weight) {}

double WheelSpeedDifference::evaluate(const nlp::Variables& v) const {
  const auto x = v.segment(kX), xd = v.segment(kXd);
  const int nx = grid_.nx();
  double f = 0.0;
  for (const Sample& s : grid_.samples()) {
    const double* vec[4] = {x.data() + s.k * nx, xd.data() + s.k * nx, x.data() + (s.k + 1) * nx,
                            xd.data() + (s.k + 1) * nx};
    for (const auto& p : pairs_) {
      double d = 0.0;
      for (int b = 0; b < 4; ++b) d += s.d[b] * (vec[b][p[0]] - vec[b][p[1]]);
      f += w_ * r_ * r_ * d * d;
    }
  }
  return f;
}

void WheelSpeedDifference::addGradient(const nlp::Variables& v,
                                       Eigen::Ref<Eigen::VectorXd> g) const {
  const auto x = v.segment(kX), xd = v.segment(kXd);
  const int nx = grid_.nx();
  for (const Sample& s : grid_.samples()) {
    const double* vec[4] = {x.data() + s.k * nx, xd.data() + s.k * nx, x.data() + (s.k + 1) * nx,
                            xd.data() + (s.k + 1) * nx};
    const int off[4] = {v.offset(kX) + s.k * nx, v.offset(kXd) + s.k * nx,
                        v.offset(kX) + (s.k + 1) * nx, v.offset(kXd) + (s.k + 1) * nx};
    for (const auto& p : pairs_) {
      double d = 0.0;
      for (int b = 0; b < 4; ++b) d += s.d[b] * (vec[b][p[0]] - vec[b][p[1]]);
      for (int b = 0; b < 4; ++b) {
        g[off[b] + p[0]] += 2.0 * w_ * r_ * r_ * d * s.d[b];
        g[off[b] + p[1]] -= 2.0 * w_ * r_ * r_ * d * s.d[b];
      }
    }
  }
}

Smoothness::Smoothness(const Grid& grid, Eigen::VectorXd weights)
    : CostTerm("smoothness"), grid_(grid), w_(std::move(weights)) {}

double Smoothness::evaluate(const nlp::Variables& v) const {
  const auto x = v.segment(kX), xd = v.segment(kXd);
  const int nx = grid_.nx();
  const double h = grid_.dt();
  double f = 0.0;
  for (int k = 0; k < grid_.intervals(); ++k) {
    const Eigen::ArrayXd d = x.segment((k + 1) * nx, nx) - x.segment(k * nx, nx);
    const Eigen::ArrayXd v0 = xd.segment(k * nx, nx), v1 = xd.segment((k + 1) * nx, nx);
    const Eigen::ArrayXd e = 12.0 * d.square() / (h * h * h) - 12.0 * d * (v0 + v1) / (h * h) +
                             4.0 * (v0 * v0 + v0 * v1 + v1 * v1) / h;
    f += (w_.array() * e).sum();
  }
  return f;
}

void Smoothness::addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const auto x = v.segment(kX), xd = v.segment(kXd);
  const int nx = grid_.nx(), ox = v.offset(kX), ov = v.offset(kXd);
  const double h = grid_.dt();
  for (int k = 0; k < grid_.intervals(); ++k) {
    const Eigen::ArrayXd d = x.segment((k + 1) * nx, nx) - x.segment(k * nx, nx);
    const Eigen::ArrayXd v0 = xd.segment(k * nx, nx), v1 = xd.segment((k + 1) * nx, nx);
    const Eigen::ArrayXd w = w_.array();
    const Eigen::ArrayXd gd = w * (24.0 * d / (h * h * h) - 12.0 * (v0 + v1) / (h * h));
    g.segment(ox + (k + 1) * nx, nx) += gd.matrix();
    g.segment(ox + k * nx, nx) -= gd.matrix();
    g.segment(ov + k * nx, nx) += (w * (-12.0 * d / (h * h) + 4.0 * (2.0 * v0 + v1) / h)).matrix();
    g.segment(ov + (k + 1) * nx, nx) +=
        (w * (-12.0 * d / (h * h) + 4.0 * (v0 + 2.0 * v1) / h)).matrix();
  }
}

BaseHold::BaseHold(std::string name, const Grid& grid, std::vector<std::pair<int, double>> targets,
                   double weight)
    : CostTerm(std::move(name)), grid_(grid), targets_(std::move(targets)), w_(weight) {}

double BaseHold::evaluate(const nlp::Variables& v) const {
  const auto x = v.segment(kX);
  double f = 0.0;
  for (int k = 0; k < grid_.nodes(); ++k)
    for (const auto& [i, target] : targets_)
      f += w_ * std::pow(x[k * grid_.nx() + i] - target, 2) * grid_.dt();
  return f;
}

void BaseHold::addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const auto x = v.segment(kX);
  const int o = v.offset(kX);
  for (int k = 0; k < grid_.nodes(); ++k)
    for (const auto& [i, target] : targets_)
      g[o + k * grid_.nx() + i] += 2.0 * w_ * (x[k * grid_.nx() + i] - target) * grid_.dt();
}

RateEffort::RateEffort(std::string name, const Grid& grid, std::vector<int> joints, double weight)
    : CostTerm(std::move(name)), grid_(grid), joints_(std::move(joints)), w_(weight) {}

double RateEffort::evaluate(const nlp::Variables& v) const {
  const auto xd = v.segment(kXd);
  double f = 0.0;
  for (int k = 0; k < grid_.nodes(); ++k)
    for (int j : joints_) f += w_ * std::pow(xd[k * grid_.nx() + j], 2) * grid_.dt();
  return f;
}

void RateEffort::addGradient(const nlp::Variables& v, Eigen::Ref<Eigen::VectorXd> g) const {
  const auto xd = v.segment(kXd);
  const int o = v.offset(kXd);
  for (int k = 0; k < grid_.nodes(); ++k)
    for (int j : joints_)
      g[o + k * grid_.nx() + j] += 2.0 * w_ * xd[k * grid_.nx() + j] * grid_.dt();
}

}  // namespace walkex::plan

namespace walkex::plan {

void TerminalPosture::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                       std::vector<std::pair<int, int>>& e) const {
  const int o = setOffset(sets, kX) + grid_.intervals() * grid_.nx();
  for (int j : joints_) e.emplace_back(o + j, o + j);
}
void TerminalPosture::hessianValues(const nlp::Variables&, double* values) const {
  for (size_t i = 0; i < joints_.size(); ++i) values[i] = 2.0 * w_;
}

namespace {
/// The variables a wheel-pair term at sample s touches, with their coefficients in the difference.
int pairTerms(const Sample& s, const std::array<int, 2>& p, int nx, int ox, int ov, int* idx,
              double* coef) {
  const int off[4] = {ox + s.k * nx, ov + s.k * nx, ox + (s.k + 1) * nx, ov + (s.k + 1) * nx};
  int n = 0;
  for (int b = 0; b < 4; ++b) {
    if (s.d[b] == 0.0) continue;  // structural: the sample's kind
    idx[n] = off[b] + p[0], coef[n++] = s.d[b];
    idx[n] = off[b] + p[1], coef[n++] = -s.d[b];
  }
  return n;
}
}  // namespace

void WheelSpeedDifference::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                            std::vector<std::pair<int, int>>& e) const {
  const int ox = setOffset(sets, kX), ov = setOffset(sets, kXd);
  int idx[8];
  double coef[8];
  for (const Sample& s : grid_.samples())
    for (const auto& p : pairs_) {
      const int n = pairTerms(s, p, grid_.nx(), ox, ov, idx, coef);
      for (int a = 0; a < n; ++a)
        for (int b = 0; b <= a; ++b) e.push_back(lower(idx[a], idx[b]));
    }
}
void WheelSpeedDifference::hessianValues(const nlp::Variables& v, double* values) const {
  int idx[8], k = 0;
  double coef[8];
  for (const Sample& s : grid_.samples())
    for (const auto& p : pairs_) {
      const int n = pairTerms(s, p, grid_.nx(), v.offset(kX), v.offset(kXd), idx, coef);
      for (int a = 0; a < n; ++a)
        for (int b = 0; b <= a; ++b) values[k++] = 2.0 * w_ * r_ * r_ * coef[a] * coef[b];
    }
}

void Smoothness::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                  std::vector<std::pair<int, int>>& e) const {
  const int ox = setOffset(sets, kX), ov = setOffset(sets, kXd), nx = grid_.nx();
  for (int k = 0; k < grid_.intervals(); ++k)
    for (int i = 0; i < nx; ++i) {
      const int v[4] = {ox + k * nx + i, ox + (k + 1) * nx + i, ov + k * nx + i,
                        ov + (k + 1) * nx + i};
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b <= a; ++b) e.push_back(lower(v[a], v[b]));
    }
}
void Smoothness::hessianValues(const nlp::Variables&, double* values) const {
  const double h = grid_.dt();
  // ∂² of 12Δ²/h³ − 12Δ(v0 + v1)/h² + 4(v0² + v0 v1 + v1²)/h over (x0, x1, v0, v1), Δ = x1 − x0.
  const double H[4][4] = {{24 / (h * h * h), -24 / (h * h * h), 12 / (h * h), 12 / (h * h)},
                          {-24 / (h * h * h), 24 / (h * h * h), -12 / (h * h), -12 / (h * h)},
                          {12 / (h * h), -12 / (h * h), 8 / h, 4 / h},
                          {12 / (h * h), -12 / (h * h), 4 / h, 8 / h}};
  int k = 0;
  for (int s = 0; s < grid_.intervals(); ++s)
    for (int i = 0; i < grid_.nx(); ++i)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b <= a; ++b) values[k++] = w_[i] * H[a][b];
}

void RateEffort::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                  std::vector<std::pair<int, int>>& e) const {
  const int o = setOffset(sets, kXd);
  for (int k = 0; k < grid_.nodes(); ++k)
    for (int j : joints_) e.emplace_back(o + k * grid_.nx() + j, o + k * grid_.nx() + j);
}
void RateEffort::hessianValues(const nlp::Variables&, double* values) const {
  const size_t n = static_cast<size_t>(grid_.nodes()) * joints_.size();
  for (size_t i = 0; i < n; ++i) values[i] = 2.0 * w_ * grid_.dt();
}

void BaseHold::hessianStructure(const std::vector<nlp::VariableSet>& sets,
                                std::vector<std::pair<int, int>>& e) const {
  const int o = setOffset(sets, kX);
  for (int k = 0; k < grid_.nodes(); ++k)
    for (const auto& [i, target] : targets_)
      e.emplace_back(o + k * grid_.nx() + i, o + k * grid_.nx() + i);
}
void BaseHold::hessianValues(const nlp::Variables&, double* values) const {
  for (size_t i = 0; i < targets_.size() * static_cast<size_t>(grid_.nodes()); ++i)
    values[i] = 2.0 * w_ * grid_.dt();
}

}  // namespace walkex::plan
