// A linear solver of our own for Ipopt's KKT systems, plugged in through the MA27 interface that
// Debian's Ipopt 3.11.9 lets an application supply (HSLLoader.h's LSL_setMA27; no HSL code is
// involved). It solves the augmented system by its normal equations:
//
//   K = [D  Bᵀ]   D: the primal block (x, then the slacks), diagonal and positive under a
//       [B  E ]   limited-memory Hessian with Sherman–Morrison; E: the dual block, diagonal ≤ 0
//
//   S = B D⁻¹ Bᵀ − E is positive definite exactly when K has |D| positive and |E| negative
//   eigenvalues (Haynsworth: inertia(K) = inertia(D) + inertia(E − B D⁻¹ Bᵀ)), the inertia Ipopt
//   asks for. S is formed from A = B D^−½ (its pattern and index map built once) and factored by
//   CHOLMOD's supernodal Cholesky.
//   A failed Cholesky is a singular K (Ipopt then regularizes E). A solve is u = D⁻¹(r₁ − Bᵀv)
//   after S v = B D⁻¹ r₁ − r₂. A slack of a row without bounds has D = 0 and one B entry: that
//   pair is solved exactly (v from its primal row, u from its dual row), outside S. Any other
//   D entry ≤ 0 leaves K's inertia unknown to this method: it reports |E| + their count, which
//   Ipopt rejects and answers by adding δ to D — never the case with a limited-memory Hessian,
//   whose D is its positive scalar plus barrier terms.
//
// Which rows are dual is known to the caller, not to the interface: `KktScope` names the count
// (Ipopt orders the system primal first) for the solves of its thread while it lives; the
// analysis checks that both blocks have no off-diagonal entry and refuses the matrix otherwise.
#pragma once

#include <cstdint>

namespace walkex::plan::nlp {

/// What the solver did in a scope: its factorizations and solves, and the seconds in each.
struct KktStats {
  std::int64_t analyses = 0, factorizations = 0, singular = 0, wrong_inertia = 0, solves = 0;
  int most_free_pairs = 0;  ///< the most slacks of rows without bounds in one factorization
  double analysis_s = 0.0, factorization_s = 0.0, solve_s = 0.0;
  /// Why the last analysis refused its matrix (empty: none refused).
  const char* refused = "";
  /// Another scope's counts and seconds added to these (the first refusal kept).
  KktStats& operator+=(const KktStats& o) {
    analyses += o.analyses;
    factorizations += o.factorizations;
    singular += o.singular;
    wrong_inertia += o.wrong_inertia;
    solves += o.solves;
    most_free_pairs = most_free_pairs > o.most_free_pairs ? most_free_pairs : o.most_free_pairs;
    analysis_s += o.analysis_s;
    factorization_s += o.factorization_s;
    solve_s += o.solve_s;
    if (*refused == '\0') refused = o.refused;
    return *this;
  }
};

/// Installs the solver as Ipopt's MA27 (once per process) and, while it lives, tells it that the
/// last `dual_rows` rows of this thread's KKT systems are the dual block.
class KktScope {
 public:
  explicit KktScope(int dual_rows);
  ~KktScope();
  KktScope(const KktScope&) = delete;
  KktScope& operator=(const KktScope&) = delete;
  const KktStats& stats() const;
};

}  // namespace walkex::plan::nlp
