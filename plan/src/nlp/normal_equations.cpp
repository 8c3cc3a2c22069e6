// The KKT solver behind Ipopt's MA27 interface (normal_equations.hpp). MA27's calling convention:
// ma27ad analyses a structure (1-based triplets of one triangle, duplicates summed), ma27bd
// factors the values Ipopt has written into A, ma27cd solves one right-hand side in place. They
// carry no user pointer, so the analysis writes its system's index into IKEEP, the factorization
// copies it into IW, and the solve reads it from there: Ipopt keeps both arrays per solver.
//
// CHOLMOD is loaded at first use, not linked: Debian's build runs its supernodal loops on four
// OpenMP threads (CHOLMOD_OMP_NUM_THREADS, compiled in), which on this project's two-core
// machines made a factorization 2–3× slower than on one (threads waiting on each other in the
// kernel). libgomp reads OMP_THREAD_LIMIT once, when it is loaded; loading CHOLMOD (and with it
// libgomp) ourselves lets us set it to 1 first, unless the user has set it.
#include "walkex/plan/nlp/normal_equations.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <cholmod.h>
#include <coin/HSLLoader.h>

#ifndef WALKEX_CHOLMOD_LIBRARY
#error "WALKEX_CHOLMOD_LIBRARY: the path of libcholmod, set by plan/CMakeLists.txt"
#endif

namespace walkex::plan::nlp {
namespace {

constexpr ipfint kMagic = 0x4b4b5453;  // tags IKEEP / IW as ours

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The CHOLMOD functions we use, typed by its own declarations.
struct Cholmod {
  decltype(&::cholmod_start) start;
  decltype(&::cholmod_finish) finish;
  decltype(&::cholmod_allocate_sparse) allocate_sparse;
  decltype(&::cholmod_free_sparse) free_sparse;
  decltype(&::cholmod_analyze) analyze;
  decltype(&::cholmod_factorize) factorize;
  decltype(&::cholmod_free_factor) free_factor;
  decltype(&::cholmod_allocate_dense) allocate_dense;
  decltype(&::cholmod_free_dense) free_dense;
  decltype(&::cholmod_solve2) solve2;
};

const Cholmod& cholmod() {
  static const Cholmod lib = [] {
    setenv("OMP_THREAD_LIMIT", "1", 0);
    void* h = dlopen(WALKEX_CHOLMOD_LIBRARY, RTLD_NOW | RTLD_LOCAL);
    if (!h)
      throw std::runtime_error(std::string("nlp: normal-equations: cannot load CHOLMOD: ") +
                               dlerror());
    const auto sym = [&](auto& f, const char* name) {
      f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(dlsym(h, name));
      if (!f)
        throw std::runtime_error(std::string("nlp: normal-equations: CHOLMOD has no ") + name);
    };
    Cholmod c{};
    sym(c.start, "cholmod_start");
    sym(c.finish, "cholmod_finish");
    sym(c.allocate_sparse, "cholmod_allocate_sparse");
    sym(c.free_sparse, "cholmod_free_sparse");
    sym(c.analyze, "cholmod_analyze");
    sym(c.factorize, "cholmod_factorize");
    sym(c.free_factor, "cholmod_free_factor");
    sym(c.allocate_dense, "cholmod_allocate_dense");
    sym(c.free_dense, "cholmod_free_dense");
    sym(c.solve2, "cholmod_solve2");
    return c;
  }();
  return lib;
}

// A primal entry with D = 0 and a single B entry (a slack of a row without bounds): the pair is
// solved exactly, v_i = r₁ₚ / b, and row i leaves the Schur complement (its inertia is one
// positive and one negative eigenvalue, as the normal case counts).
struct FreePair {
  int p, row, slot;
};

// One of Ipopt's linear systems (the main algorithm's, the restoration phase's).
struct System {
  int n = 0, np = 0, m = 0;  // order, primal block, dual block
  // Per triplet: the diagonal it adds to (primal i, or np + dual row), or −1; its slot in A, or −1.
  std::vector<int> diag_of, slot_of;
  std::vector<double> d, e;               // the blocks' diagonals
  std::vector<double> b;                  // B's values, one per slot of A's primal columns
  std::vector<int> slot_col;              // each slot's primal column
  std::vector<int> row_start, row_slots;  // the slots of each dual row
  std::vector<FreePair> pairs;
  std::vector<int> paired_row;  // per dual row: its pair's index, or −1
  cholmod_common c{};
  cholmod_sparse* A = nullptr;  // m × np: B D^−½
  cholmod_sparse* S = nullptr;  // m × m, its lower triangle: A Aᵀ − E
  std::vector<int> s_diag;      // each row's diagonal entry in S
  std::vector<int>
      s_terms;  // per primal column, per pair of its slots (a ≥ b): the entry of S it adds to
  cholmod_factor* L = nullptr;
  cholmod_dense *rhs = nullptr, *x = nullptr, *y = nullptr, *work = nullptr;
  std::vector<double> dinv_sqrt, t, pair_v, pair_r2;
  bool factored = false;

  System() {
    cholmod().start(&c);
    c.print = 0;
    c.error_handler = nullptr;
  }
  ~System() {
    const Cholmod& cm = cholmod();
    cm.free_dense(&rhs, &c);
    cm.free_dense(&x, &c);
    cm.free_dense(&y, &c);
    cm.free_dense(&work, &c);
    cm.free_factor(&L, &c);
    cm.free_sparse(&A, &c);
    cm.free_sparse(&S, &c);
    cm.finish(&c);
  }
  System(const System&) = delete;
  System& operator=(const System&) = delete;
};

struct ThreadState {
  int dual_rows = -1;
  ipfint generation = 0;
  std::vector<std::unique_ptr<System>> systems;
  KktStats stats;
};
thread_local ThreadState state;

System* lookup(const ipfint* tag) {
  if (tag[1] != kMagic || tag[2] != state.generation) return nullptr;
  if (tag[0] < 0 || tag[0] >= static_cast<ipfint>(state.systems.size())) return nullptr;
  return state.systems[tag[0]].get();
}

extern "C" void walkexMa27id(ipfint* ICNTL, double* CNTL) {
  std::fill(ICNTL, ICNTL + 30, 0);
  std::fill(CNTL, CNTL + 5, 0.0);
}

extern "C" void walkexMa27ad(ipfint* N, ipfint* NZ, const ipfint* IRN, const ipfint* ICN, ipfint*,
                             ipfint*, ipfint* IKEEP, ipfint*, ipfint* NSTEPS, ipfint*, ipfint*,
                             double*, ipfint* INFO, double* OPS) {
  const auto t0 = std::chrono::steady_clock::now();
  std::fill(INFO, INFO + 20, 0);
  const auto refuse = [&](const char* why) {
    state.stats.refused = why;
    INFO[0] = -1;
  };
  const int n = *N, m = state.dual_rows;
  if (m < 0) return refuse("no KktScope on this thread: the dual block's size is not known");
  if (m > n) return refuse("more dual rows than the system's order");
  auto sys = std::make_unique<System>();
  System& s = *sys;
  s.n = n;
  s.m = m;
  s.np = n - m;
  const int nz = *NZ, np = s.np;
  s.diag_of.assign(nz, -1);
  s.slot_of.assign(nz, -1);
  // A's pattern, column by column (one per primal index): B's entries, sorted by row, duplicates
  // merged into one slot.
  std::vector<std::vector<std::pair<int, int>>> col(np);  // (dual row, triplet)
  for (int k = 0; k < nz; ++k) {
    const int i = IRN[k] - 1, j = ICN[k] - 1;
    if (i < 0 || j < 0 || i >= n || j >= n) return refuse("an index outside the system");
    if (i == j) {
      s.diag_of[k] = i;
      continue;
    }
    const int lo = std::min(i, j), hi = std::max(i, j);
    if (hi < np)
      return refuse("an off-diagonal entry in the primal block (not a diagonal Hessian)");
    if (lo >= np) return refuse("an off-diagonal entry in the dual block");
    col[lo].push_back({hi - np, k});
  }
  std::size_t slots = 0;
  for (auto& c : col) {
    std::sort(c.begin(), c.end());
    slots += c.size();
  }
  const Cholmod& cm = cholmod();
  s.A = cm.allocate_sparse(m, np, slots, 1, 1, 0, CHOLMOD_REAL, &s.c);
  if (!s.A) return refuse("CHOLMOD could not allocate the system");
  auto* Ap = static_cast<int*>(s.A->p);
  auto* Ai = static_cast<int*>(s.A->i);
  int slot = 0;
  for (int p = 0; p < np; ++p) {
    Ap[p] = slot;
    for (std::size_t q = 0; q < col[p].size(); ++q) {
      const auto [row, k] = col[p][q];
      if (q == 0 || row != col[p][q - 1].first) {
        Ai[slot++] = row;
        s.slot_col.push_back(p);
      }
      s.slot_of[k] = slot - 1;
    }
  }
  Ap[np] = slot;
  s.row_start.assign(m + 1, 0);
  for (int q = 0; q < slot; ++q) ++s.row_start[Ai[q] + 1];
  for (int r = 0; r < m; ++r) s.row_start[r + 1] += s.row_start[r];
  s.row_slots.resize(slot);
  std::vector<int> fill(s.row_start.begin(), s.row_start.end() - 1);
  for (int q = 0; q < slot; ++q) s.row_slots[fill[Ai[q]]++] = q;
  s.b.assign(slot, 0.0);
  std::fill_n(static_cast<double*>(s.A->x), slot, 0.0);
  // S's pattern: the diagonal, and every pair of rows that share a primal column.
  std::vector<std::vector<int>> s_rows(m);  // per column of S: its rows (≥ the column)
  for (int r = 0; r < m; ++r) s_rows[r].push_back(r);
  for (int p = 0; p < np; ++p)
    for (int a = Ap[p]; a < Ap[p + 1]; ++a)
      for (int b = Ap[p]; b < a; ++b) s_rows[Ai[b]].push_back(Ai[a]);  // rows sorted: Ai[a] > Ai[b]
  std::size_t s_nz = 0;
  for (auto& rows : s_rows) {
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    s_nz += rows.size();
  }
  s.S = cm.allocate_sparse(m, m, s_nz, 1, 1, -1, CHOLMOD_REAL, &s.c);
  if (!s.S) return refuse("CHOLMOD could not allocate the Schur complement");
  auto* Sp = static_cast<int*>(s.S->p);
  auto* Si = static_cast<int*>(s.S->i);
  int e = 0;
  for (int c = 0; c < m; ++c) {
    Sp[c] = e;
    for (int r : s_rows[c]) Si[e++] = r;
  }
  Sp[m] = e;
  const auto entry = [&](int row, int column) {
    return static_cast<int>(std::lower_bound(Si + Sp[column], Si + Sp[column + 1], row) - Si);
  };
  s.s_diag.resize(m);
  for (int r = 0; r < m; ++r) s.s_diag[r] = entry(r, r);
  s.s_terms.clear();
  for (int p = 0; p < np; ++p)
    for (int a = Ap[p]; a < Ap[p + 1]; ++a)
      for (int b = Ap[p]; b <= a; ++b) s.s_terms.push_back(entry(Ai[a], Ai[b]));
  std::fill_n(static_cast<double*>(s.S->x), s_nz, 0.0);
  s.L = cm.analyze(s.S, &s.c);
  if (!s.L) return refuse("CHOLMOD's analysis failed");
  s.rhs = cm.allocate_dense(m, 1, m, CHOLMOD_REAL, &s.c);
  s.dinv_sqrt.assign(np, 0.0);
  s.t.assign(np, 0.0);
  s.paired_row.assign(m, -1);
  IKEEP[0] = static_cast<ipfint>(state.systems.size());
  IKEEP[1] = kMagic;
  IKEEP[2] = state.generation;
  state.systems.push_back(std::move(sys));
  INFO[4] = 1;  // MA27's minimum sizes of A and IW for the factorization: the tag needs 3 ints
  INFO[5] = 3;
  *NSTEPS = 1;
  *OPS = s.c.fl;
  ++state.stats.analyses;
  state.stats.analysis_s += since(t0);
}

extern "C" void walkexMa27bd(ipfint*, ipfint* NZ, const ipfint*, const ipfint*, double* A, ipfint*,
                             ipfint* IW, ipfint* LIW, ipfint* IKEEP, ipfint* NSTEPS, ipfint* MAXFRT,
                             ipfint*, ipfint*, double*, ipfint* INFO) {
  const auto t0 = std::chrono::steady_clock::now();
  std::fill(INFO, INFO + 20, 0);
  System* sp = lookup(IKEEP);
  if (!sp) {
    state.stats.refused = "a factorization of a structure this scope did not analyse";
    INFO[0] = -1;
    return;
  }
  if (*LIW < 3) {  // MA27's "IW too small", with the size it needs
    INFO[0] = -3;
    INFO[1] = 3;
    return;
  }
  std::copy(IKEEP, IKEEP + 3, IW);
  *NSTEPS = 1;
  *MAXFRT = 1;
  System& s = *sp;
  s.factored = false;
  s.d.assign(s.np, 0.0);
  s.e.assign(s.m, 0.0);
  std::fill(s.b.begin(), s.b.end(), 0.0);
  for (int k = 0; k < *NZ; ++k) {
    if (s.diag_of[k] >= 0) {
      const int i = s.diag_of[k];
      (i < s.np ? s.d[i] : s.e[i - s.np]) += A[k];
    } else {
      s.b[s.slot_of[k]] += A[k];
    }
  }
  const auto* Ap = static_cast<const int*>(s.A->p);
  const auto* Ai = static_cast<const int*>(s.A->i);
  // D's inertia is its signs. An entry ≤ 0 that is not a free pair makes the Schur complement
  // the wrong question: report the count, and Ipopt adds to D.
  s.pairs.clear();
  std::fill(s.paired_row.begin(), s.paired_row.end(), -1);
  int nonpositive = 0;
  for (int p = 0; p < s.np; ++p) {
    if (s.d[p] > 0.0) {
      s.dinv_sqrt[p] = 1.0 / std::sqrt(s.d[p]);
      continue;
    }
    s.dinv_sqrt[p] = 0.0;
    const int q = Ap[p];
    if (s.d[p] == 0.0 && Ap[p + 1] - q == 1 && s.b[q] != 0.0 && s.paired_row[Ai[q]] < 0) {
      s.paired_row[Ai[q]] = static_cast<int>(s.pairs.size());
      s.pairs.push_back({p, Ai[q], q});
    } else {
      ++nonpositive;
    }
  }
  for (double v : s.e) nonpositive += !(v <= 0.0);
  state.stats.most_free_pairs =
      std::max(state.stats.most_free_pairs, static_cast<int>(s.pairs.size()));
  if (nonpositive > 0) {
    INFO[14] = s.m + nonpositive;
    ++state.stats.wrong_inertia;
    state.stats.factorization_s += since(t0);
    return;
  }
  auto* Ax = static_cast<double*>(s.A->x);
  const int slots = static_cast<int>(s.b.size());
  for (int q = 0; q < slots; ++q) Ax[q] = s.b[q] * s.dinv_sqrt[s.slot_col[q]];
  for (const FreePair& f : s.pairs)  // row i decoupled: S_ii = 1, its v known
    for (int k = s.row_start[f.row]; k < s.row_start[f.row + 1]; ++k) Ax[s.row_slots[k]] = 0.0;
  auto* Sx = static_cast<double*>(s.S->x);
  std::fill_n(Sx, static_cast<const int*>(s.S->p)[s.m], 0.0);
  for (int r = 0; r < s.m; ++r) Sx[s.s_diag[r]] = s.paired_row[r] >= 0 ? 1.0 : -s.e[r];
  const int* term = s.s_terms.data();
  for (int p = 0; p < s.np; ++p)
    for (int a = Ap[p]; a < Ap[p + 1]; ++a) {
      const double va = Ax[a];
      for (int b = Ap[p]; b <= a; ++b) Sx[*term++] += va * Ax[b];
    }
  cholmod().factorize(s.S, s.L, &s.c);
  ++state.stats.factorizations;
  if (s.c.status == CHOLMOD_NOT_POSDEF || s.L->minor < s.L->n) {
    INFO[0] = 3;  // MA27's "rank deficient": Ipopt regularizes the dual block and tries again
    INFO[1] = static_cast<ipfint>(s.L->minor);
    ++state.stats.singular;
  } else {
    INFO[14] = s.m;  // S positive definite: |D| positive and |E| negative eigenvalues
    s.factored = true;
  }
  state.stats.factorization_s += since(t0);
}

extern "C" void walkexMa27cd(ipfint*, double*, ipfint*, ipfint* IW, ipfint*, double*, ipfint*,
                             double* RHS, ipfint*, ipfint*, ipfint*, double*) {
  const auto t0 = std::chrono::steady_clock::now();
  System* sp = lookup(IW);
  if (!sp || !sp->factored) {  // Ipopt solves only after a factorization it accepted
    std::fill(RHS, RHS + (sp ? sp->n : 0), std::nan(""));
    return;
  }
  System& s = *sp;
  const auto* Ap = static_cast<const int*>(s.A->p);
  const auto* Ai = static_cast<const int*>(s.A->i);
  const auto* Ax = static_cast<const double*>(s.A->x);
  double* r1 = RHS;
  double* r2 = RHS + s.np;
  // The free pairs first: v_i = r₁ₚ / b, and its part of the other primal rows moved to their
  // right-hand side; row i's own r₂ is kept for u_p.
  std::copy(r1, r1 + s.np, s.t.begin());
  s.pair_v.resize(s.pairs.size());
  s.pair_r2.resize(s.pairs.size());
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const FreePair& f = s.pairs[k];
    const double v = r1[f.p] / s.b[f.slot];
    s.pair_v[k] = v;
    s.pair_r2[k] = r2[f.row];
    for (int j = s.row_start[f.row]; j < s.row_start[f.row + 1]; ++j) {
      const int q = s.row_slots[j];
      if (q != f.slot) s.t[s.slot_col[q]] -= s.b[q] * v;
    }
  }
  // y = B D⁻¹ r₁ − r₂ = A (D^−½ r₁) − r₂ over A's primal columns; a pair's row: S_ii = 1, y_i = v.
  auto* y = static_cast<double*>(s.rhs->x);
  for (int r = 0; r < s.m; ++r) y[r] = -r2[r];
  for (int p = 0; p < s.np; ++p) {
    s.t[p] *= s.dinv_sqrt[p];
    for (int q = Ap[p]; q < Ap[p + 1]; ++q) y[Ai[q]] += Ax[q] * s.t[p];
  }
  for (std::size_t k = 0; k < s.pairs.size(); ++k) y[s.pairs[k].row] = s.pair_v[k];
  cholmod().solve2(CHOLMOD_A, s.L, s.rhs, nullptr, &s.x, nullptr, &s.y, &s.work, &s.c);
  const auto* v = static_cast<const double*>(s.x->x);
  // u = D⁻¹(r₁ − Bᵀ v) = D^−½ (D^−½ r₁ − Aᵀ v); a pair's u_p from its row: b u_p = r₂ᵢ − Eᵢ vᵢ − Σ
  // B u.
  for (int p = 0; p < s.np; ++p) {
    double atv = 0.0;
    for (int q = Ap[p]; q < Ap[p + 1]; ++q) atv += Ax[q] * v[Ai[q]];
    r1[p] = s.dinv_sqrt[p] * (s.t[p] - atv);
  }
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const FreePair& f = s.pairs[k];
    double rest = s.pair_r2[k] - s.e[f.row] * s.pair_v[k];
    for (int j = s.row_start[f.row]; j < s.row_start[f.row + 1]; ++j) {
      const int q = s.row_slots[j];
      if (q != f.slot) rest -= s.b[q] * r1[s.slot_col[q]];
    }
    r1[f.p] = rest / s.b[f.slot];
  }
  std::copy(v, v + s.m, r2);
  ++state.stats.solves;
  state.stats.solve_s += since(t0);
}

}  // namespace

KktScope::KktScope(int dual_rows) {
  cholmod();  // loads it, or says why not, before Ipopt starts
  static const bool installed = [] {
    LSL_setMA27(walkexMa27ad, walkexMa27bd, walkexMa27cd, walkexMa27id);
    return true;
  }();
  (void)installed;
  state.systems.clear();
  state.dual_rows = dual_rows;
  ++state.generation;
  state.stats = {};
}

KktScope::~KktScope() {
  state.systems.clear();
  state.dual_rows = -1;
  ++state.generation;
}

const KktStats& KktScope::stats() const { return state.stats; }

}  // namespace walkex::plan::nlp
