// SPDX-License-Identifier: MIT
#include "dda/linear_solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <optional>
#include <sstream>

#include <dlfcn.h>

#include "dda/errors.h"
#include "group_by_key.h"

#ifdef DDA_HAVE_CHOLMOD
#include <cholmod.h>

#include "supernodal_factor.h"
#endif

namespace dda {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
long long pair_key(int i, int j) { return static_cast<long long>(i) << 32 | static_cast<unsigned>(j); }

}  // namespace

bool cholmod_available() {
#ifdef DDA_HAVE_CHOLMOD
  return true;
#else
  return false;
#endif
}

namespace {
// OpenBLAS's thread calls, looked up in the process (RTLD_DEFAULT) so that libdda links only
// libblas.so.3, whichever BLAS it is. All null for a BLAS without them.
struct BlasThreadCalls {
  void (*set)(int) = nullptr;
  int (*get)() = nullptr;
  char* (*config)() = nullptr;
};
const BlasThreadCalls& blas_thread_calls() {
  static const BlasThreadCalls calls = [] {
    BlasThreadCalls c;
    c.set = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    c.get = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    c.config = reinterpret_cast<char* (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
    if (!c.set || !c.get) c = BlasThreadCalls{};
    return c;
  }();
  return calls;
}
}  // namespace

std::string blas_description() {
  const BlasThreadCalls& c = blas_thread_calls();
  if (!c.set) return "a BLAS without thread control (taken as single-threaded)";
  return c.config ? c.config() : "OpenBLAS";
}

bool blas_thread_control() { return blas_thread_calls().set != nullptr; }

int blas_threads() {
  const BlasThreadCalls& c = blas_thread_calls();
  return c.get ? c.get() : 1;
}

std::string solver_threads_problem(int threads) {
  if (threads >= 1 && threads <= kMaxSolverThreads) return "";
  return "settings.solver_threads = " + std::to_string(threads) + ": must be 1 to " + std::to_string(kMaxSolverThreads) +
         " (threads of the supernodal factorisation)";
}

void use_blas_threads(int threads) {
  const std::string head = "BLAS threads " + std::to_string(threads) + ": ";
  if (threads < 1) throw InputError(head + "must be at least 1");
  const BlasThreadCalls& c = blas_thread_calls();
  if (!c.set) {
    if (threads > 1) throw InputError(head + "the BLAS (" + blas_description() + ") offers no thread control");
    return;
  }
  if (c.get() == threads) return;
  c.set(threads);
  if (c.get() != threads)
    throw InputError(head + "the BLAS (" + blas_description() + ") runs at most " + std::to_string(c.get()) + " threads");
}

LinearSolverKind available_solver(LinearSolverKind requested) {
  if (!cholmod_available()) return LinearSolverKind::EigenLdlt;
#ifdef DDA_DEFAULT_SOLVER_LDLT
  if (requested == LinearSolverKind::Auto) return LinearSolverKind::EigenLdlt;
#endif
  return requested;
}

const char* to_string(LinearSolverKind k) {
  switch (k) {
    case LinearSolverKind::Auto: return "auto";
    case LinearSolverKind::EigenLdlt: return "ldlt";
    case LinearSolverKind::CholmodSupernodal: return "cholmod";
  }
  return "?";
}

bool parse_linear_solver(const std::string& name, LinearSolverKind& out) {
  for (LinearSolverKind k : {LinearSolverKind::Auto, LinearSolverKind::EigenLdlt, LinearSolverKind::CholmodSupernodal})
    if (name == to_string(k)) {
      out = k;
      return true;
    }
  return false;
}

const char* to_string(FillOrdering o) {
  switch (o) {
    case FillOrdering::BlockMetis: return "metis";
    case FillOrdering::BlockAmd: return "amd";
    case FillOrdering::BlockNesdis: return "nesdis";
    case FillOrdering::Scalar: return "scalar";
  }
  return "?";
}

bool parse_fill_ordering(const std::string& name, FillOrdering& out) {
  for (FillOrdering o : {FillOrdering::BlockMetis, FillOrdering::BlockAmd, FillOrdering::BlockNesdis, FillOrdering::Scalar})
    if (name == to_string(o)) {
      out = o;
      return true;
    }
  return false;
}

#ifdef DDA_HAVE_CHOLMOD

// A symbolic analysis (analyse_pattern) and the factor it made, in the workspace that made it.
struct FreeFactor {  // frees a factor in the workspace that made it
  cholmod_common* c = nullptr;
  void operator()(cholmod_factor* L) const { cholmod_free_factor(&L, c); }
};
struct PatternAnalysis {
  std::unique_ptr<cholmod_factor, FreeFactor> L;  // symbolic, of workspace L.get_deleter().c
  FillOrdering ordering = FillOrdering::BlockMetis;
  double ordering_seconds = 0, seconds = 0, lnz = 0, flops = 0;
  SupernodalPlan plan;  // of a supernodal L (factorize_supernodal), which needs only the pattern too
};

struct CholmodFactor {
  cholmod_common common;
  cholmod_factor* L = nullptr;   // supernodal LL^T: symbolic of the last analysis, numeric of the last full factorisation
  cholmod_factor* Lu = nullptr;  // simplicial LDL^T copy of L after low-rank updates (null: L is current)
  std::vector<double> factored;  // values of K that the current factor is of
  std::vector<double> full_values;  // values of K that L is of (the last full factorisation)
  std::vector<int> inverse_perm;
  bool valid = false;            // `factored` and the current factor belong together
  bool symbolic_covers_k = false;  // L was analysed for K's current pattern (not grown since)
  bool used_update = false;      // the last factor_cholmod updated instead of factorising
  int last_rank = -1;            // columns of the last update
  double last_path_work = -1;    // path work of the last rank past the rank limit (-1: not counted)
  int last_new_pairs = -1;       // and its springs of pairs added after the analysis
  double last_conversion_seconds = -1;  // the last update's copy of L into Lu (-1: none made)
  const char* why_full = "";     // why the last factor_cholmod did not update (trace)
  double full_residual = 0;      // residual of the last solve with a fresh factor
  // What the current factor was built for: step, attempt, pn, ks and the contact states.
  long stamp_step = -1;
  int stamp_attempt = 0;
  double stamp_pn = 0, stamp_ks = 0;
  std::vector<ContactState> states;
  std::vector<double> predicted;  // scratch, nnz(K), kept zero between uses
  // Elimination tree of the factor's pattern (factor order; -1 at a root; empty after an
  // analysis until the first update): a low-rank update changes only the columns on the tree
  // paths from its rows (Davis and Hager 1999), so only their pivots need checking again. A
  // spring inside the analysed pattern adds no fill, so the factor's pattern and its tree stay;
  // one of a pair that came in with a grown pattern adds entries, and the tree is taken again
  // (told by the entry count). `on_path` is scratch, n, kept zero.
  std::vector<int> parent;
  size_t tree_entries = 0;  // entries of Lu when `parent` was taken
  // Per block: the entries of L on the elimination-tree path from the block's first unknown
  // (factor order) to the root, 0 for a block without free unknowns; taken from L after the
  // analysis's first factorisation, when an update first needs it (empty until then).
  std::vector<double> block_path_work;
  std::vector<long long> analysed_pairs;  // block pairs of K's pattern at the analysis, sorted
  std::vector<char> on_path;
  // The numeric plan of L's analysis (supernodal_factor.h), made with it (empty: simplicial).
  SupernodalPlan plan;
  // Memory kept from one factor to the next: nearly every step makes a new analysis, and both
  // its value array (L->x, 18-22 MB on 5,500 grains) and the simplicial copy's arrays were
  // allocated afresh, each page faulted in at its first use (the first factorisation after an
  // analysis 0.038-0.043 s against 0.031 s for the next). All in `common` (cholmod_malloc).
  double* spare_values = nullptr;  // the value array of a retired supernodal L
  size_t spare_capacity = 0;       // its size (doubles)
  size_t values_capacity = 0;      // the size of L->x while L is numeric supernodal (>= L->xsize)
  cholmod_factor* spare_copy = nullptr;  // a retired Lu, its arrays kept for the next copy
  std::future<void> copy_ahead;          // start_copy_ahead's copy of L into pending_copy
  cholmod_factor* pending_copy = nullptr;
  // A second workspace, for an analysis run on another thread (start_analysis_ahead) while
  // the main thread assembles, predicts and solves in `common`; set up the same way.
  cholmod_common ahead_common;
  std::future<PatternAnalysis> ahead;  // that analysis, while it is pending (valid())
  // SolverDiagnostics::fresh_factor_memory of the SolverState that owns it (set at each solve):
  // every supernodal factor's value array allocated afresh and CHOLMOD's copy and conversion
  // for the updates (cholmod_copy_factor, cholmod_change_factor) instead of the kept arrays;
  // the same bits.
  bool fresh_memory = false;
  explicit CholmodFactor(double supernodal_switch) {
    configure(common, supernodal_switch);
    configure(ahead_common, supernodal_switch);
  }
  static void configure(cholmod_common& common, double supernodal_switch) {
    cholmod_start(&common);
    common.print = 0;  // failures are reported through SolverError, not printed
    // Supernodal only when the factor is dense enough for BLAS to pay (flops / nnz(L) >=
    // kSupernodalSwitch, linear_solve.h), else simplicial LDL^T, which the low-rank updates
    // use as it is (a copy, no conversion). CHOLMOD's own switch, 40, made the dense
    // 5,495-grain pattern (1.35e8 flops, nnz(L) 1.5e6, ratio 90) supernodal: 0.09-0.12 s a
    // factorisation with its two BLAS threads on an idle machine and 0.10-0.81 s beside
    // another run, against 0.074-0.114 s on one thread either way for simplicial; converting
    // the supernodal factor for the updates cost 7-16 ms more a step, the simplicial copy
    // 4-12 ms. The loose state (2e7 flops, nnz(L) 6e5): simplicial 0.029 s, supernodal 0.045 s.
    // Denser d = 2 mm states, one BLAS thread, beside another run: at ratio 128 (2.0e8 flops,
    // nnz(L) 1.6e6) 0.13-0.15 s either way, and the updates 10-20 % slower after a supernodal
    // one; at ratio 174 (the consolidated specimen in loading, 4.5e8 flops, nnz(L) 2.6e6)
    // supernodal 0.17-0.19 s against 0.28-0.31 s, the updates the same. Hence 150, with
    // cholmod_factorize. Since the engine makes supernodal factors itself (supernodal_factor.h),
    // 0.026-0.031 s at ratio 150-165 on the random 5,500-grain specimen, whose analyses fall on
    // either side of 150: the simplicial ones cost 0.14-0.15 s. 30 loading steps there, median
    // 0.341 s a step at 150, 0.239 s at 80, 0.244 s at 40; the default benchmark's loose
    // states (ratio about 33) the same at 150, 40 and 10. Hence CHOLMOD's own default, 40.
    common.supernodal = CHOLMOD_AUTO;
    common.supernodal_switch = supernodal_switch;
    common.final_ll = false;
  }
  ~CholmodFactor() {
    if (ahead.valid()) ahead.wait();  // (its factor is freed with the future, in ahead_common)
    ahead = {};
    drop_copy_ahead();
    retire_copy();
    retire_factor();
    if (spare_copy) cholmod_free_factor(&spare_copy, &common);
    free_spare_values();
    cholmod_finish(&common);
    cholmod_finish(&ahead_common);
  }
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  void free_spare_values() {
    if (spare_values) cholmod_free(spare_capacity, sizeof(double), spare_values, &common);
    spare_values = nullptr;
    spare_capacity = 0;
  }
  // Keeps the larger of the spare value array and `values` (`capacity` doubles), freeing the
  // other.
  void keep_values(double* values, size_t capacity) {
    if (capacity < spare_capacity) std::swap(values, spare_values), std::swap(capacity, spare_capacity);
    free_spare_values();
    spare_values = values;
    spare_capacity = capacity;
  }
  // Frees L, keeping its value array if it has one.
  void retire_factor() {
    drop_copy_ahead();  // (it reads L)
    if (!L) return;
    if (L->is_super && L->x) {
      keep_values(static_cast<double*>(L->x), values_capacity);
      L->x = nullptr;  // (cholmod_free_factor frees only what is left)
      L->xtype = CHOLMOD_PATTERN;
    }
    cholmod_free_factor(&L, &common);
  }
  // A new array's size for `entries`: 10 % more, so that the next analyses, whose factors
  // differ by a few per cent, fit in it.
  static size_t with_room(size_t entries) { return entries + entries / 10; }
  // Gives the symbolic supernodal L its value array (uninitialised, as cholmod_change_factor
  // would allocate it): the spare one if large enough, else a new one with room. False when out
  // of memory (common.status says so).
  bool give_values(long& kept) {
    if (fresh_memory || spare_capacity < L->xsize) {
      free_spare_values();
      const size_t capacity = with_room(L->xsize);
      L->x = cholmod_malloc(capacity, sizeof(double), &common);
      if (!L->x) return false;
      values_capacity = capacity;
    } else {
      L->x = spare_values;
      values_capacity = spare_capacity;
      spare_values = nullptr;
      spare_capacity = 0;
      ++kept;
    }
    L->xtype = CHOLMOD_REAL;
    L->dtype = CHOLMOD_DOUBLE;
    L->minor = L->n;
    return true;
  }
  // Retires Lu (L is current again), keeping its arrays.
  void retire_copy() {
    if (!Lu) return;
    if (spare_copy) cholmod_free_factor(&spare_copy, &common);
    spare_copy = Lu;
    Lu = nullptr;
  }
  // Makes Lu the simplicial LDL^T copy of L that the updates work on. Of a numeric supernodal
  // L: copy_to_simplicial_ldl's, made ahead or now, in the spare copy's arrays if they fit,
  // else in new ones with room. Of a simplicial L (LDL^T already), or with
  // fresh_memory: CHOLMOD's copy and conversion. False when that fails (out of
  // memory; Lu stays null).
  bool make_copy(long& kept) {
    if (!L->is_super || fresh_memory) {
      Lu = cholmod_copy_factor(L, &common);
      if (Lu && cholmod_change_factor(CHOLMOD_REAL, false, false, false, true, Lu, &common)) return true;
      if (Lu) cholmod_free_factor(&Lu, &common);
      return false;
    }
    cholmod_factor* copy = take_copy_ahead();
    if (!copy) {
      copy = spare_fitting_copy();
      if (copy)
        ++kept;
      else
        copy = allocate_simplicial_ldl(L->n, with_room(L->xsize), &common);
      if (!copy) return false;
      copy_to_simplicial_ldl(L, copy);
    }
    Lu = copy;
    return true;
  }
  // The spare copy's arrays if they fit L's copy, else null (a spare that does not fit is freed).
  cholmod_factor* spare_fitting_copy() {
    cholmod_factor* copy = spare_copy;
    spare_copy = nullptr;
    // (an update may have reallocated the arrays: CHOLMOD keeps nzmax and the pointers so)
    if (copy && (copy->n != L->n || copy->nzmax < L->xsize || copy->is_super || copy->xtype != CHOLMOD_REAL ||
                 !copy->p || !copy->i || !copy->x || !copy->nz || !copy->next || !copy->prev))
      cholmod_free_factor(&copy, &common);
    return copy;
  }
  // After a full supernodal factorisation, the simplicial copy that a low-rank update would need
  // is written on the second thread into the spare copy's arrays (if they fit; nothing is
  // allocated there) while the main thread solves with L and checks the contacts: L is only
  // read until the next numeric factorisation or analysis, which first wait for it
  // (drop_copy_ahead). The same copy, so the same bits. About 0.005 s a step off the main
  // thread at 5,500 grains.
  void start_copy_ahead(long& kept) {
    if (!L || !L->is_super || !L->x || Lu || copy_ahead.valid() || fresh_memory) return;
    pending_copy = spare_fitting_copy();
    if (!pending_copy) return;
    ++kept;
    cholmod_factor* to = pending_copy;
    const cholmod_factor* from = L;
    copy_ahead = std::async(std::launch::async, [from, to] { copy_to_simplicial_ldl(from, to); });
  }
  cholmod_factor* take_copy_ahead() {
    if (!copy_ahead.valid()) return nullptr;
    copy_ahead.get();
    cholmod_factor* copy = pending_copy;
    pending_copy = nullptr;
    return copy;
  }
  // Waits for a copy made ahead and gives its arrays back to the spare copy.
  void drop_copy_ahead() {
    cholmod_factor* copy = take_copy_ahead();
    if (!copy) return;
    if (spare_copy) cholmod_free_factor(&spare_copy, &common);
    spare_copy = copy;
  }
};
#else
struct CholmodFactor {};
#endif

SolverState::SolverState(LinearSolverKind k, const SolverDiagnostics& d) : kind(available_solver(k)), diagnostics(d) {
  active = kind == LinearSolverKind::Auto ? LinearSolverKind::EigenLdlt : kind;
  if (d.supernodal_switch > 0) supernodal_switch = d.supernodal_switch;
}
SolverState::~SolverState() = default;

namespace {
// Whether the lower-triangle pattern (outer, inner) holds every entry of (old_outer, old_inner)
// over the same unknowns; if so `positions` gets the new position of each old entry.
bool grown_positions(const std::vector<int>& old_outer, const std::vector<int>& old_inner, const std::vector<int>& outer,
                     const std::vector<int>& inner, std::vector<int>& positions) {
  if (old_outer.size() != outer.size()) return false;
  positions.resize(old_inner.size());
  for (size_t c = 0; c + 1 < outer.size(); ++c) {
    int p = outer[c];
    for (int q = old_outer[c]; q < old_outer[c + 1]; ++q) {
      while (p < outer[c + 1] && inner[p] < old_inner[q]) ++p;
      if (p == outer[c + 1] || inner[p] != old_inner[q]) return false;
      positions[q] = p;
    }
  }
  return true;
}
}  // namespace

namespace {
LinearSolverKind resolved_solver(const SolverState& sys, int unknowns);
void drop_analysis_ahead(SolverState& sys);
void start_analysis_ahead(const World& world, SolverState& sys);
}  // namespace

void build_system_pattern(const World& world, StepContext& ctx, SolverState& sys) {
  drop_analysis_ahead(sys);  // (an analysis of the last pattern must not read it as it changes)
  const Blocks& b = world.blocks();
  const int n = b.count();
  sys.dof_index.assign(n, {-1, -1, -1, -1, -1, -1});
  int next = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k)
      if (b.free_dofs[i] >> k & 1) sys.dof_index[i][k] = next++;
  sys.unknowns = next;
  // Block pairs: diagonal blocks plus each pair of blocks in contact (any state).
  sys.pair_slot.clear();
  std::vector<std::pair<int, int>>& slots = sys.slots;
  slots.clear();
  sys.diagonal_slot.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    sys.diagonal_slot[i] = static_cast<int>(slots.size());
    slots.emplace_back(i, i);
  }
  const bool all_pairs = ctx.in_pattern.empty();
  for (size_t c = 0; c < ctx.kin.size(); ++c) {
    ContactKinematics& k = ctx.kin[c];
    if (!all_pairs && !ctx.in_pattern[c]) {
      k.pair_slot = -1;
      continue;
    }
    const int lo = std::min(k.a, k.b), hi = std::max(k.a, k.b);
    auto [it, inserted] = sys.pair_slot.emplace(pair_key(lo, hi), static_cast<int>(slots.size()));
    if (inserted) slots.emplace_back(lo, hi);
    k.pair_slot = it->second;
  }
  // Column structure of the lower triangle, block by block: unknowns are numbered block after
  // block, so the rows of a column of block j are j's own unknowns from the diagonal down, then
  // the unknowns of each higher block paired with j, in block order (sorted as they come).
  std::vector<int> higher_begin, higher;
  group_by_key(n, std::vector<std::pair<int, int>>(slots.begin() + n, slots.end()), higher_begin, higher);
  std::vector<int> outer(next + 1, 0), inner;
  for (int j = 0; j < n; ++j) {
    std::sort(higher.begin() + higher_begin[j], higher.begin() + higher_begin[j + 1]);
    int below = 0;  // free unknowns of the higher paired blocks
    for (int q = higher_begin[j]; q < higher_begin[j + 1]; ++q) below += __builtin_popcount(b.free_dofs[higher[q]]);
    int own = 0;
    for (int c = 5; c >= 0; --c) {
      const int gj = sys.dof_index[j][c];
      if (gj < 0) continue;
      ++own;  // j's unknowns from gj on
      outer[gj + 1] = own + below;
    }
  }
  for (int c = 0; c < next; ++c) outer[c + 1] += outer[c];
  inner.reserve(outer[next]);
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 6; ++c) {
      const int gj = sys.dof_index[j][c];
      if (gj < 0) continue;
      for (int a = c; a < 6; ++a)
        if (sys.dof_index[j][a] >= 0) inner.push_back(sys.dof_index[j][a]);
      for (int q = higher_begin[j]; q < higher_begin[j + 1]; ++q)
        for (int a = 0; a < 6; ++a)
          if (sys.dof_index[higher[q]][a] >= 0) inner.push_back(sys.dof_index[higher[q]][a]);
    }
  const bool same = sys.analysed && outer == sys.last_outer && inner == sys.last_inner;
  if (!same) {
    // The CHOLMOD factor survives a pattern that only grew (see the header).
    // (A second growth before the factor took the first is analysed afresh, as any other change.)
    std::vector<int> grown;
    if (sys.analysed && sys.active == LinearSolverKind::CholmodSupernodal && sys.cholmod &&
        sys.grown_positions.empty() && grown_positions(sys.last_outer, sys.last_inner, outer, inner, grown)) {
      sys.grown_positions = std::move(grown);
    } else {
      sys.analysed = false;
      sys.grown_positions.clear();  // positions into a pattern that is gone
    }
    sys.K = SolverState::SparseMatrix(next, next);
    sys.K.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
    std::copy(outer.begin(), outer.end(), sys.K.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), sys.K.innerIndexPtr());
    sys.last_outer = std::move(outer);
    sys.last_inner = std::move(inner);
  }
  ctx.report.pattern_reused = same;
  // Entry lookups per slot (entry a * 6 + c: row unknown a of block i, column unknown c of
  // block j, lower triangle only). A slot (i, j), i <= j, fills columns of block i, where the
  // rows of block j are consecutive (above): one search per column finds them all.
  const int* rows_of = sys.K.innerIndexPtr();
  const int* column_start = sys.K.outerIndexPtr();
  sys.slot_entries.resize(slots.size());
  for (size_t s = 0; s < slots.size(); ++s) {
    const auto [i, j] = slots[s];
    std::array<int, 36>& entry = sys.slot_entries[s];
    entry.fill(-1);
    int first_of_j = -1;
    for (int r = 0; r < 6 && first_of_j < 0; ++r) first_of_j = sys.dof_index[j][r];
    for (int col = 0; col < 6; ++col) {
      const int g = sys.dof_index[i][col];
      if (g < 0) continue;
      int p = i == j ? column_start[g]  // j's own rows, from the diagonal down
                     : static_cast<int>(std::lower_bound(rows_of + column_start[g], rows_of + column_start[g + 1],
                                                         first_of_j) - rows_of);
      for (int r = i == j ? col : 0; r < 6; ++r) {
        if (sys.dof_index[j][r] < 0) continue;
        if (i == j) entry[r * 6 + col] = p++;
        else entry[col * 6 + r] = p++;
      }
    }
  }
  // The contacts of each block and of each pair slot, for assemble_contact's rewrites.
  std::vector<std::pair<int, int>> by_block, by_slot;
  by_block.reserve(2 * ctx.kin.size());
  for (size_t c = 0; c < ctx.kin.size(); ++c) {
    const ContactKinematics& k = ctx.kin[c];
    by_block.emplace_back(k.a, static_cast<int>(c));
    by_block.emplace_back(k.b, static_cast<int>(c));
    if (k.pair_slot >= 0) by_slot.emplace_back(k.pair_slot, static_cast<int>(c));
  }
  group_by_key(n, by_block, sys.block_contact_begin, sys.block_contacts);
  group_by_key(static_cast<int>(slots.size()), by_slot, sys.slot_contact_begin, sys.slot_contacts);
  sys.F.setZero(next);
  sys.assembled_states.clear();  // new slots: the contact terms are placed afresh
  start_analysis_ahead(world, sys);  // (a new pattern, on the CHOLMOD path)
}

void keep_last_pattern(StepContext& ctx, const SolverState& sys) {
  if (!sys.analysed || sys.active != LinearSolverKind::CholmodSupernodal) return;
  std::vector<char> in_last(ctx.kin.size());
  for (size_t c = 0; c < ctx.kin.size(); ++c) {
    const ContactKinematics& k = ctx.kin[c];
    in_last[c] = sys.pair_slot.count(pair_key(std::min(k.a, k.b), std::max(k.a, k.b))) > 0;
    if (ctx.in_pattern[c] && !in_last[c]) return;
  }
  for (size_t c = 0; c < ctx.kin.size(); ++c) ctx.in_pattern[c] = ctx.in_pattern[c] || in_last[c];
}

namespace {
// add_coupling's body for any 6 x 6 coupling given entry by entry: kij(a, c) is the entry of
// row a (unknown a of block i) and column c (unknown c of block j).
template <class Entries>
void add_coupling_entries(SolverState& sys, const StepContext& ctx, int slot, int i, int j, const Entries& kij,
                          CouplingPart part = CouplingPart::Both) {
  const bool to_k = part != CouplingPart::RhsOnly, to_f = part != CouplingPart::MatrixOnly;
  // A coupling moves to F only stiffness x known displacement: nothing (but zeros) unless one of
  // its blocks has a prescribed move this step, so the F half of the others is skipped.
  auto still = [&](int blk) { return (ctx.prescribed_d[blk].array() == 0).all(); };
  if (!to_k && still(i) && still(j)) return;
  // The slot stores (lo, hi) block order; kij is given with rows of i and columns of j.
  const bool swapped = i > j;
  const std::array<int, 6>& di = sys.dof_index[i];
  const std::array<int, 6>& dj = sys.dof_index[j];
  const std::array<int, 36>& entry = sys.slot_entries[slot];
  double* values = sys.K.valuePtr();
  for (int a = 0; a < 6; ++a) {
    for (int c = 0; c < 6; ++c) {
      const double v = kij(a, c);
      if (v == 0) continue;
      const int gi = di[a], gj = dj[c];
      if (gi >= 0 && gj >= 0) {
        const int pos = swapped ? entry[c * 6 + a] : entry[a * 6 + c];
        if (pos >= 0 && to_k) values[pos] += v;
      } else if (to_f) {
        if (gi >= 0) sys.F[gi] -= v * ctx.prescribed_d[j][c];
        else if (gj >= 0 && i != j) sys.F[gj] -= v * ctx.prescribed_d[i][a];
      }
    }
  }
}
}  // namespace

void add_coupling(SolverState& sys, const StepContext& ctx, int slot, int i, int j, const Mat6& kij) {
  add_coupling_entries(sys, ctx, slot, i, j, [&](int a, int c) { return kij(a, c); });
}

void add_outer_coupling(SolverState& sys, const StepContext& ctx, int slot, int i, int j, double k, const Vec6& ri,
                        const Vec6& rj, CouplingPart part) {
  // (k ri[a]) rj[c]: the entries of the matrix k * ri * rj.transpose() to the last bit.
  add_coupling_entries(sys, ctx, slot, i, j, [&](int a, int c) { return (k * ri[a]) * rj[c]; }, part);
}

void add_load(SolverState& sys, int i, const Vec6& f) {
  for (int a = 0; a < 6; ++a)
    if (sys.dof_index[i][a] >= 0) sys.F[sys.dof_index[i][a]] += f[a];
}

void load_block_terms(const World& world, const StepContext& ctx, SolverState& sys) {
  std::fill(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros(), 0.0);
  sys.F.setZero(sys.unknowns);
  for (int i = 0; i < world.blocks().count(); ++i) {
    add_coupling(sys, ctx, sys.diagonal_slot[i], i, i, ctx.block_k[i]);
    add_load(sys, i, ctx.block_f[i]);
  }
  sys.base_values.assign(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros());
  sys.base_rhs = sys.F;
  sys.assembled_states.clear();  // the contact terms go on new block terms
}

namespace {

// K must be positive definite: a zero, negative or round-off-level pivot at unknown `dof`
// (original numbering; -1 if unknown) means that nothing holds that unknown.
[[noreturn]] void throw_singular(const World& world, const SolverState& sys, int dof) {
  const Blocks& b = world.blocks();
  int block = -1, local = -1;
  for (int i = 0; i < b.count() && block < 0 && dof >= 0; ++i)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[i][a] == dof) {
        block = i;
        local = a;
      }
  static const char* names[6] = {"u0", "v0", "r0", "eps_x", "eps_y", "gamma_xy"};
  std::ostringstream msg;
  msg << "singular system at step " << world.step_count();
  if (block >= 0)
    msg << ": block " << block << " is not restrained in " << names[local]
        << " (no closed contact, anchor or prescribed motion holds it"
        << (world.settings().mode == AnalysisMode::PureStatic
                ? "; pure static mode has no inertia term to regularise it)"
                : ")");
  throw SolverError(msg.str(), world.step_count(), block);
}

// A pivot is the unknown's own stiffness K(j, j) less what the unknowns eliminated before it
// carry away; for an unknown that nothing holds only round-off of K(j, j) is left. So a pivot
// at or below kPivotTolerance * K(j, j) (or not positive, or NaN) means a singular system.
// (Measured against the largest pivot instead, as before, a small grain whose rotation only
// inertia holds looked singular at 20,000 particles: pivot 5.7e-4 = K(j, j) next to a largest
// pivot of 6.1e11; there the smallest pivot / K(j, j) of the whole system was 1.6e-7.)
constexpr double kPivotTolerance = 1e-13;

bool pivot_holds(double pivot, double kjj) { return pivot > kPivotTolerance * kjj && pivot > 0; }

// First pivot (in factorisation order) that is not clearly positive, or `fallback`. pivot[k]
// belongs to unknown orig[k] (original numbering); diag is the diagonal of K.
int first_bad_pivot(const std::vector<double>& pivot, const int* orig, const std::vector<double>& diag, int fallback) {
  for (int k = 0; k < static_cast<int>(pivot.size()); ++k)
    if (!pivot_holds(pivot[k], diag[orig[k]])) return k;
  return fallback;
}

// K(j, j) (0 when not stored): the diagonal comes first in column j of the lower triangle.
double diagonal_entry(const SolverState::SparseMatrix& K, int j) {
  const int* outer = K.outerIndexPtr();
  return outer[j] < outer[j + 1] && K.innerIndexPtr()[outer[j]] == j ? K.valuePtr()[outer[j]] : 0.0;
}

std::vector<double> diagonal_of(const SolverState::SparseMatrix& K) {
  std::vector<double> d(static_cast<size_t>(K.cols()));
  for (int j = 0; j < static_cast<int>(K.cols()); ++j) d[j] = diagonal_entry(K, j);
  return d;
}

// An updated factor is kept when its solve's relative residual is below this or within 100x
// of the last fresh factor's.
constexpr double kUpdateResidualFloor = 1e-12;

void factor_ldlt(const World& world, SolverState& sys) {
  if (!sys.analysed) {
    const auto t0 = Clock::now();
    sys.ldlt.analyzePattern(sys.K);
    sys.analysed = true;
    sys.factorizations_since_analysis = 0;
    ++sys.analyses;
    sys.analyse_seconds = seconds_since(t0);
  }
  const bool fresh_analysis = sys.factorizations_since_analysis == 0;
  sys.ldlt.factorize(sys.K);
  ++sys.factorizations;
  ++sys.factorizations_since_analysis;
  if (fresh_analysis) {
    // matrixL() is only valid once a factorisation exists (Eigen asserts so in debug builds;
    // found by the fuzz build, which keeps assertions on).
    sys.factor_nonzeros = static_cast<double>(sys.ldlt.matrixL().nestedExpression().nonZeros());
    if (sys.diagnostics.trace_solver)
      std::fprintf(stderr, "libdda solver: step %ld analysis (ldlt, AMD): n %d, nnz(K) %ld, nnz(L) %.0f, %.4f s\n",
                   world.step_count(), sys.unknowns, static_cast<long>(sys.K.nonZeros()), sys.factor_nonzeros,
                   sys.analyse_seconds);
  }
  // Locate a (near-)zero or negative pivot: K must be positive definite. Eigen stops at an
  // exactly zero pivot (info() != Success); the pivots before it are valid.
  const Eigen::VectorXd& piv = sys.ldlt.vectorD();
  const auto& p = sys.ldlt.permutationP().indices();  // original j is at position p[j]
  std::vector<int> orig(static_cast<size_t>(p.size()));
  for (Eigen::Index j = 0; j < p.size(); ++j) orig[p[j]] = static_cast<int>(j);
  const int bad = first_bad_pivot(std::vector<double>(piv.data(), piv.data() + piv.size()), orig.data(),
                                  diagonal_of(sys.K), -1);
  if (sys.ldlt.info() != Eigen::Success || bad >= 0) throw_singular(world, sys, bad >= 0 ? orig[bad] : -1);
}

#ifdef DDA_HAVE_CHOLMOD

// A CHOLMOD view of K (lower triangle, CSC, int indices), no copy.
cholmod_sparse view(SolverState::SparseMatrix& K) {
  cholmod_sparse A;
  std::memset(&A, 0, sizeof A);
  A.nrow = A.ncol = static_cast<size_t>(K.rows());
  A.nzmax = static_cast<size_t>(K.nonZeros());
  A.p = K.outerIndexPtr();
  A.i = K.innerIndexPtr();
  A.x = K.valuePtr();
  A.stype = -1;
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  return A;
}

[[noreturn]] void throw_cholmod(const World& world, const cholmod_common& c, const char* what) {
  std::ostringstream msg;
  msg << "CHOLMOD " << what << " failed at step " << world.step_count() << " (status " << c.status << ")";
  throw SolverError(msg.str(), world.step_count());
}

// Fill-reducing ordering of the unknowns: the ordering of the block graph (one node per block
// with free unknowns, an edge per block pair in the pattern), each block's unknowns kept
// together in their local order.
std::vector<int> block_ordering(const World& world, const SolverState& sys, FillOrdering o, cholmod_common& c) {
  const int n = world.blocks().count();
  std::vector<int> node(n, -1), members;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (int a = 0; a < 6; ++a) any = any || sys.dof_index[i][a] >= 0;
    if (any) {
      node[i] = static_cast<int>(members.size());
      members.push_back(i);
    }
  }
  const int m = static_cast<int>(members.size());
  std::vector<std::vector<int>> rows(m);
  for (auto [i, j] : sys.slots) {
    if (i == j || node[i] < 0 || node[j] < 0) continue;
    const int lo = std::min(node[i], node[j]), hi = std::max(node[i], node[j]);
    rows[lo].push_back(hi);
  }
  std::vector<int> p(m + 1, 0), idx;
  for (int k = 0; k < m; ++k) {
    std::sort(rows[k].begin(), rows[k].end());
    rows[k].erase(std::unique(rows[k].begin(), rows[k].end()), rows[k].end());
    p[k + 1] = p[k] + static_cast<int>(rows[k].size());
    idx.insert(idx.end(), rows[k].begin(), rows[k].end());
  }
  std::vector<int> perm(m);
  for (int k = 0; k < m; ++k) perm[k] = k;
  if (m > 2 && !idx.empty()) {
    cholmod_sparse G;
    std::memset(&G, 0, sizeof G);
    G.nrow = G.ncol = static_cast<size_t>(m);
    G.nzmax = idx.size();
    G.p = p.data();
    G.i = idx.data();
    G.stype = -1;
    G.itype = CHOLMOD_INT;
    G.xtype = CHOLMOD_PATTERN;
    G.dtype = CHOLMOD_DOUBLE;
    G.sorted = 1;
    G.packed = 1;
    int ok = 0;
    if (o == FillOrdering::BlockMetis) {
      ok = cholmod_metis(&G, nullptr, 0, true, perm.data(), &c);
    } else if (o == FillOrdering::BlockNesdis) {
      std::vector<int> cparent(m), cmember(m);
      ok = cholmod_nested_dissection(&G, nullptr, 0, perm.data(), cparent.data(), cmember.data(), &c) >= 0;
    }
    if (!ok) ok = cholmod_amd(&G, nullptr, 0, perm.data(), &c);
    if (!ok) throw_cholmod(world, c, "block ordering");
  }
  std::vector<int> out;
  out.reserve(sys.unknowns);
  for (int k = 0; k < m; ++k)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[members[perm[k]]][a] >= 0) out.push_back(sys.dof_index[members[perm[k]]][a]);
  return out;
}

// Pivots of the equivalent LDL^T (L(k, k)^2 of an LL^T factor) of columns 0 .. count-1.
std::vector<double> factor_pivots(const cholmod_factor* L, int count) {
  std::vector<double> pivot(std::max(0, count));
  const double* x = static_cast<const double*>(L->x);
  if (L->is_super) {
    const int* super = static_cast<const int*>(L->super);
    const int* pi = static_cast<const int*>(L->pi);
    const int* px = static_cast<const int*>(L->px);
    for (size_t s = 0; s < L->nsuper; ++s) {
      const int k1 = super[s], k2 = super[s + 1], nsrow = pi[s + 1] - pi[s];
      for (int k = k1; k < k2 && k < count; ++k) {
        const double l = x[px[s] + static_cast<size_t>(k - k1) * nsrow + (k - k1)];
        pivot[k] = l * l;
      }
    }
  } else {  // simplicial: the diagonal comes first in each column
    const int* lp = static_cast<const int*>(L->p);
    for (int k = 0; k < count; ++k) pivot[k] = L->is_ll ? x[lp[k]] * x[lp[k]] : x[lp[k]];
  }
  return pivot;
}

// Low-rank modification of the factor within the open-close loop. Within one attempt of a step
// the block terms, the contact kinematics and pn, ks are fixed, so K changes between two
// iterations only where contacts changed state: a contact's normal spring pn r_n r_n^T is in K
// while it is closed, its shear spring ks r_t r_t^T while it is locked (assemble_contact.cpp).
// Each spring that appeared or went is one sparse column (at most 12 entries) of an update or a
// downdate, which cholmod_updown applies to a simplicial LDL^T copy of the factor (whose pattern
// it grows when the spring's pair came in after the analysis). The change so predicted is
// checked entry by entry against the actual change of K; a mismatch (K assembled some other
// way), a large change, a failed downdate or a small pivot means a full factorisation instead.
// When an update pays (try_update). For springs of block pairs that were in K at the analysis,
// the work of cholmod_updown is, per spring, the entries of L on the tree paths from its rows
// to the root (Davis and Hager 1999): summed over the springs (`path_work`) it is set against the
// analysis's factorisation flops. Measured on this 2-core Xeon VM (OpenBLAS, simplicial
// LDL^T): an update costs 1.0-1.9e-9 s per unit of path work, a factorisation 0.7-1.6e-9 s per
// flop, at 493 grains (8e6 flops), 5,495 (2e8) and 20,034 (6e7), so an update pays up to about
// half of the flops; kUpdateWorkShare leaves a margin for the factor's copy and the pivot
// check. A dense d = 2 mm loading step flips 400-1,100 springs in its first iterations (path
// work 0.15-0.35 of the flops): updates of 0.05-0.12 s instead of factorisations of 0.12-0.24 s.
// A spring of a pair that came in after the analysis adds fill the path count does not see (a
// loose 20,034-grain state, where most are new: 228 springs 0.17 s against a 0.04 s
// factorisation); a dense state has one or two among hundreds, which cost as counted. Beyond
// kNewPairSprings of them the rank alone decides, as before: at most max(64, n / 80) springs
// (which also go as an update whatever their path work). SolverDiagnostics::update_max_rank
// replaces both rules by a fixed rank limit (for measurements).
// A supernodal factor of a pattern that still covers K is refactorised by factorize_supernodal
// (supernodal_factor.h), about 6 times faster per flop than cholmod_factorize here: an update
// of any rank pays when kUpdateFlopsPerPathWork x its path work is below that factorisation's
// flops. Measured on a dense 5,500-grain loading step (3.7e8 flops, 0.026-0.031 s a
// factorisation on one thread): updates of 78-196 springs took 6.6-8e-10 s per unit of path
// work, factorisations 7.6e-11 s per flop, so one unit is worth about 9 flops. (An update's
// first use of a factor also copies it into simplicial form, 0.017 s there; later updates then
// cost only their path work, so the copy is not charged to the first.)
constexpr double kUpdateWorkShare = 0.4;
constexpr double kUpdateFlopsPerPathWork = 9;
constexpr int kNewPairSprings = 8;

struct Spring {
  int a, b;
  const Vec6 *ra, *rb;
  double stiffness;  // > 0: appeared (update), < 0: went (downdate)
};

// Adds kij (rows: unknowns of block i, columns: of block j) into `values` at the stored entries
// of `slot`, exactly as add_coupling places it in K (free unknowns only); records the positions.
void accumulate(const SolverState& sys, int slot, int i, int j, const Mat6& kij, std::vector<double>& values,
                std::vector<int>& touched) {
  const bool swapped = i > j;
  const std::array<int, 36>& entry = sys.slot_entries[slot];
  for (int a = 0; a < 6; ++a)
    for (int c = 0; c < 6; ++c) {
      if (sys.dof_index[i][a] < 0 || sys.dof_index[j][c] < 0) continue;
      const int pos = swapped ? entry[c * 6 + a] : entry[a * 6 + c];
      if (pos < 0) continue;
      if (values[pos] == 0) touched.push_back(pos);
      values[pos] += kij(a, c);
    }
}

// Entries of a simplicial factor, and its elimination tree: the parent of column k is the
// smallest row below k in column k (-1: a root).
size_t simplicial_entries(const cholmod_factor* L) {
  const int* nz = static_cast<const int*>(L->nz);
  size_t total = 0;
  for (size_t k = 0; k < L->n; ++k) total += static_cast<size_t>(nz[k]);
  return total;
}
// The elimination tree of a supernodal L's pattern, from its supernodes alone: within a
// supernode each column's parent is the next column; the last one's is the first row below the
// diagonal block (-1 at a root). Also the tree of a simplicial copy of L (copy_to_simplicial_ldl)
// whose columns have not grown.
std::vector<int> supernodal_etree(const cholmod_factor* L) {
  const int* super = static_cast<const int*>(L->super);
  const int* pi = static_cast<const int*>(L->pi);
  const int* ls = static_cast<const int*>(L->s);
  std::vector<int> parent(L->n, -1);
  for (size_t sn = 0; sn < L->nsuper; ++sn) {
    const int k1 = super[sn], k2 = super[sn + 1], rows = pi[sn + 1] - pi[sn];
    for (int j = k1; j < k2; ++j) parent[j] = j + 1 < k2 ? j + 1 : (rows > k2 - k1 ? ls[pi[sn] + (k2 - k1)] : -1);
  }
  return parent;
}
// The entries of a simplicial copy of supernodal L: each supernode's lower trapezoid.
size_t supernodal_entries(const cholmod_factor* L) {
  const int* super = static_cast<const int*>(L->super);
  const int* pi = static_cast<const int*>(L->pi);
  size_t total = 0;
  for (size_t sn = 0; sn < L->nsuper; ++sn) {
    const size_t c = super[sn + 1] - super[sn], r = pi[sn + 1] - pi[sn];
    total += c * r - c * (c - 1) / 2;
  }
  return total;
}
std::vector<int> simplicial_etree(const cholmod_factor* L) {
  const int* lp = static_cast<const int*>(L->p);
  const int* li = static_cast<const int*>(L->i);
  const int* nz = static_cast<const int*>(L->nz);
  std::vector<int> parent(L->n, -1);
  for (int k = 0; k < static_cast<int>(L->n); ++k)
    for (int p = lp[k]; p < lp[k] + nz[k]; ++p)
      if (li[p] > k && (parent[k] < 0 || li[p] < parent[k])) parent[k] = li[p];
  return parent;
}

// Per block: the entries of L on the elimination-tree path from the block's first unknown in
// factor order to the root (`inverse_perm`: factor position of each unknown), from a numeric
// factor, simplicial or supernodal. A column's parent is its first row below the diagonal; in a
// supernode, the next column, and for the last one the supernode's first row below its own
// columns. Parents come after their children, so one pass from the end sums the paths.
std::vector<double> block_path_work_of(const cholmod_factor* L, const SolverState& sys,
                                       const std::vector<int>& inverse_perm) {
  const int n = static_cast<int>(L->n);
  std::vector<int> parent;
  std::vector<double> path(n, 0);  // the column's own entries, then its path's
  if (L->is_super) {
    parent = supernodal_etree(L);
    const int* super = static_cast<const int*>(L->super);
    const int* pi = static_cast<const int*>(L->pi);
    for (size_t sn = 0; sn < L->nsuper; ++sn)
      for (int j = super[sn]; j < super[sn + 1]; ++j) path[j] = pi[sn + 1] - pi[sn] - (j - super[sn]);
  } else {
    parent = simplicial_etree(L);
    const int* nz = static_cast<const int*>(L->nz);
    for (int j = 0; j < n; ++j) path[j] = nz[j];
  }
  for (int j = n - 1; j >= 0; --j)
    if (parent[j] >= 0) path[j] += path[parent[j]];
  std::vector<double> work(sys.dof_index.size(), 0);
  for (size_t b = 0; b < sys.dof_index.size(); ++b) {
    int first = n;
    for (int u : sys.dof_index[b])
      if (u >= 0) first = std::min(first, inverse_perm[u]);
    if (first < n) work[b] = path[first];
  }
  return work;
}

// The pivot test of first_bad_pivot on the columns of the updated factor f.Lu that the update
// changed: those on the tree paths from `rows` (factor order). The other columns' pivots and
// K(j, j) are as at the last check, which they passed. Without a tree of this pattern (the
// first update after an analysis, or an update that added entries) it takes the tree and
// checks every column.
bool updated_pivots_positive(CholmodFactor& f, const std::vector<int>& rows, const SolverState::SparseMatrix& K) {
  const cholmod_factor* L = f.Lu;
  const size_t entries = simplicial_entries(L);
  if (f.parent.size() != L->n || entries != f.tree_entries) {
    // (a copy of supernodal f.L whose columns have not grown has f.L's tree: O(n), not O(nnz))
    f.parent = f.L->is_super && entries == supernodal_entries(f.L) ? supernodal_etree(f.L) : simplicial_etree(L);
    f.tree_entries = entries;
    return first_bad_pivot(factor_pivots(L, static_cast<int>(L->n)), static_cast<const int*>(L->Perm), diagonal_of(K), -1) < 0;
  }
  const int* lp = static_cast<const int*>(L->p);
  const double* lx = static_cast<const double*>(L->x);
  const int* perm = static_cast<const int*>(L->Perm);
  f.on_path.resize(L->n, 0);
  std::vector<int> visited;
  bool ok = true;
  for (int start : rows)
    for (int k = start; k >= 0 && !f.on_path[k]; k = f.parent[k]) {
      f.on_path[k] = 1;
      visited.push_back(k);
      // simplicial LDL^T: D(k) comes first in column k
      ok = ok && pivot_holds(lx[lp[k]], diagonal_entry(K, perm[k]));
    }
  for (int k : visited) f.on_path[k] = 0;
  return ok;
}

// A refactorisation of the current pattern by factorize_supernodal: L supernodal, analysed for
// K's current pattern (not grown since) and already factorised so (its plan made).
bool own_refactorisation(const SolverState& sys, const CholmodFactor& f) {
  return sys.diagnostics.own_supernodal_factorization && f.L && f.L->is_super && f.L->x && f.symbolic_covers_k && f.plan.nsuper > 0;
}

bool try_update(const World& world, const StepContext& ctx, SolverState& sys) {
  CholmodFactor& f = *sys.cholmod;
  cholmod_common& c = f.common;
  const std::vector<Contact>& contacts = world.contacts();
  if (f.stamp_step != world.step_count() || f.stamp_attempt != ctx.report.attempts || f.stamp_pn != ctx.penalty ||
      f.stamp_ks != ctx.shear_penalty || f.states.size() != contacts.size() || ctx.kin.size() != contacts.size()) {
    f.why_full = "new step or attempt";
    return false;
  }
  const int n = sys.unknowns;
  std::vector<Spring> springs;
  for (size_t k = 0; k < contacts.size(); ++k) {
    const ContactState was = f.states[k], now = contacts[k].state;
    if (was == now) continue;
    const ContactKinematics& kin = ctx.kin[k];
    const bool n0 = was != ContactState::Open, n1 = now != ContactState::Open;
    const bool t0 = was == ContactState::Locked, t1 = now == ContactState::Locked;
    if (n0 != n1) springs.push_back({kin.a, kin.b, &kin.normal_a, &kin.normal_b, n1 ? ctx.penalty : -ctx.penalty});
    if (t0 != t1)
      springs.push_back({kin.a, kin.b, &kin.tangent_a, &kin.tangent_b, t1 ? ctx.shear_penalty : -ctx.shear_penalty});
  }
  if (f.inverse_perm.size() != static_cast<size_t>(n)) {
    const int* perm = static_cast<const int*>(f.L->Perm);
    f.inverse_perm.assign(n, 0);
    for (int k = 0; k < n; ++k) f.inverse_perm[perm[k]] = k;
  }
  const int rank = static_cast<int>(springs.size());
  const int fixed_rank = sys.diagnostics.update_max_rank > 0 ? sys.diagnostics.update_max_rank : -1;
  bool pays = rank <= (fixed_rank >= 0 ? fixed_rank : std::max(64, n / 80));
  const bool own = fixed_rank < 0 && own_refactorisation(sys, f);
  if (fixed_rank < 0 && (own || !pays)) {
    // A spring's path work: the longer of its two blocks' paths (the two meet on the way up).
    if (f.block_path_work.empty()) f.block_path_work = block_path_work_of(f.L, sys, f.inverse_perm);
    double path_work = 0;
    int new_pair_springs = 0;
    for (const Spring& sp : springs) {
      const long long key = pair_key(std::min(sp.a, sp.b), std::max(sp.a, sp.b));
      new_pair_springs += !std::binary_search(f.analysed_pairs.begin(), f.analysed_pairs.end(), key);
      path_work += std::max(f.block_path_work[sp.a], f.block_path_work[sp.b]);
    }
    f.last_path_work = path_work;
    f.last_new_pairs = new_pair_springs;
    // (own: every spring's pair is in the analysed pattern, which still covers K)
    pays = own ? kUpdateFlopsPerPathWork * path_work <= f.plan.total_flops
               : new_pair_springs <= kNewPairSprings && path_work <= kUpdateWorkShare * sys.factor_flops;
  }
  if (!pays) {
    f.why_full = "many contacts changed";
    return false;
  }
  // Predicted change of K, checked against the actual one.
  f.predicted.resize(static_cast<size_t>(sys.K.nonZeros()), 0.0);
  std::vector<int> touched;
  double scale = 0;
  for (const Spring& sp : springs) {
    const int slot = sys.pair_slot.at(pair_key(std::min(sp.a, sp.b), std::max(sp.a, sp.b)));
    accumulate(sys, sys.diagonal_slot[sp.a], sp.a, sp.a, sp.stiffness * *sp.ra * sp.ra->transpose(), f.predicted, touched);
    accumulate(sys, sys.diagonal_slot[sp.b], sp.b, sp.b, sp.stiffness * *sp.rb * sp.rb->transpose(), f.predicted, touched);
    accumulate(sys, slot, sp.a, sp.b, sp.stiffness * *sp.ra * sp.rb->transpose(), f.predicted, touched);
    scale = std::max(scale, std::abs(sp.stiffness) * std::max(sp.ra->squaredNorm(), sp.rb->squaredNorm()));
  }
  // One pass compares and records K as the factor's matrix; any failure below ends in a full
  // factorisation, which records K again. When the assembly rewrote only some entries, the
  // others hold what the factor's K had (the springs predicted fall in the rewritten slots).
  const double* v = sys.K.valuePtr();
  double* old = f.factored.data();
  bool match = true;
  auto compare = [&](Eigen::Index p) {
    const double actual = v[p] - old[p], predicted = f.predicted[p];
    if (actual != predicted) {
      const double tol = 1e-10 * (std::abs(v[p]) + std::abs(old[p]) + std::abs(predicted)) + 1e-12 * scale;
      match = std::abs(actual - predicted) <= tol;
    }
    old[p] = v[p];
  };
  if (sys.rewrote_all)
    for (Eigen::Index p = 0; p < sys.K.nonZeros() && match; ++p) compare(p);
  else
    for (size_t q = 0; q < sys.rewritten.size() && match; ++q) compare(sys.rewritten[q]);
  for (int p : touched) f.predicted[p] = 0;
  if (!match) {
    f.why_full = "K changed otherwise";
    return false;
  }
  if (!springs.empty()) {
    if (!f.Lu) {
      const auto tc = Clock::now();
      if (!f.make_copy(sys.kept_copy_arrays)) {
        f.why_full = "conversion failed";
        return false;
      }
      f.last_conversion_seconds = seconds_since(tc);
    }
    // One column per spring: sqrt(k) r over the free unknowns, rows in the factor's order.
    std::vector<int> rows;  // every row of every column: where the changed tree paths start
    auto apply = [&](bool update) {
      std::vector<std::vector<std::pair<int, double>>> cols;
      for (const Spring& sp : springs) {
        if ((sp.stiffness > 0) != update) continue;
        const double w = std::sqrt(std::abs(sp.stiffness));
        std::vector<std::pair<int, double>> col;
        for (int k = 0; k < 6; ++k) {
          if (sys.dof_index[sp.a][k] >= 0 && (*sp.ra)[k] != 0) col.emplace_back(f.inverse_perm[sys.dof_index[sp.a][k]], w * (*sp.ra)[k]);
          if (sys.dof_index[sp.b][k] >= 0 && (*sp.rb)[k] != 0) col.emplace_back(f.inverse_perm[sys.dof_index[sp.b][k]], w * (*sp.rb)[k]);
        }
        if (col.empty()) continue;
        std::sort(col.begin(), col.end());
        for (const auto& entry : col) rows.push_back(entry.first);
        cols.push_back(std::move(col));
      }
      if (cols.empty()) return true;
      size_t nz = 0;
      for (const auto& col : cols) nz += col.size();
      cholmod_sparse* C = cholmod_allocate_sparse(n, cols.size(), nz, true, true, 0, CHOLMOD_REAL, &c);
      if (!C) return false;
      int* cp = static_cast<int*>(C->p);
      int* ci = static_cast<int*>(C->i);
      double* cx = static_cast<double*>(C->x);
      size_t at = 0;
      for (size_t k = 0; k < cols.size(); ++k) {
        cp[k] = static_cast<int>(at);
        for (auto [row, x] : cols[k]) {
          ci[at] = row;
          cx[at++] = x;
        }
      }
      cp[cols.size()] = static_cast<int>(at);
      const int ok = cholmod_updown(update, C, f.Lu, &c);
      cholmod_free_sparse(&C, &c);
      return ok && c.status == CHOLMOD_OK;
    };
    // Updates first, so that the intermediate matrix stays positive definite.
    if (!apply(true) || !apply(false)) {
      f.why_full = "downdate failed";
      f.retire_copy();
      return false;
    }
    if (!updated_pivots_positive(f, rows, sys.K)) {
      // the full path diagnoses it
      f.why_full = "small pivot";
      f.retire_copy();
      return false;
    }
  }
  for (size_t k = 0; k < contacts.size(); ++k) f.states[k] = contacts[k].state;
  f.last_rank = static_cast<int>(springs.size());
  ++sys.updates;
  return true;
}

// The symbolic analysis of K's current pattern, in workspace `c`: a fill-reducing ordering
// (SolverDiagnostics::fill_ordering), then CHOLMOD's analysis, which also picks simplicial or supernodal
// (kSupernodalSwitch), and for a supernodal factor the plan of factorize_supernodal. It reads
// only K's pattern, the blocks' unknowns and the pair slots, so it may run on another thread
// beside a solve in another workspace. The factor it makes
// belongs to `c` and is freed with it when not taken (install_analysis copies it).
PatternAnalysis analyse_pattern(const World& world, const SolverState& sys, cholmod_common& c) {
  SolverState::SparseMatrix& K = const_cast<SolverState::SparseMatrix&>(sys.K);  // (read only)
  cholmod_sparse A = view(K);
  const auto t0 = Clock::now();
  PatternAnalysis a;
  a.ordering = sys.diagnostics.fill_ordering;
  cholmod_factor* L = nullptr;
  if (a.ordering == FillOrdering::Scalar) {
    c.nmethods = 0;  // CHOLMOD's default: AMD, and METIS when AMD fills badly
    L = cholmod_analyze(&A, &c);
  } else {
    const auto tq = Clock::now();
    std::vector<int> perm = block_ordering(world, sys, a.ordering, c);
    a.ordering_seconds = seconds_since(tq);
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    c.postorder = true;
    L = cholmod_analyze_p(&A, perm.data(), nullptr, 0, &c);
  }
  a.L = std::unique_ptr<cholmod_factor, FreeFactor>(L, FreeFactor{&c});
  if (!L || c.status < CHOLMOD_OK) throw_cholmod(world, c, "analysis");
  a.lnz = c.lnz;
  a.flops = c.fl;
  if (L->is_super && sys.diagnostics.own_supernodal_factorization) a.plan = plan_supernodal(L, K.outerIndexPtr(), K.innerIndexPtr());
  a.seconds = seconds_since(t0);
  return a;
}

// Makes `a` the factor's analysis: the last factor (and its record) goes.
void install_analysis(const World& world, SolverState& sys, CholmodFactor& f, PatternAnalysis a) {
  cholmod_common& c = f.common;
  f.retire_copy();
  f.retire_factor();
  const bool beside = a.L.get_deleter().c != &c;
  if (beside) {
    f.L = cholmod_copy_factor(a.L.get(), &c);  // into this workspace (symbolic: small)
    if (!f.L) throw_cholmod(world, c, "analysis copy");
  } else {
    f.L = a.L.release();
  }
  f.full_values.clear();
  f.plan = std::move(a.plan);
  f.valid = false;
  f.inverse_perm.clear();
  f.parent.clear();
  f.block_path_work.clear();
  f.analysed_pairs.clear();
  for (const auto& entry : sys.pair_slot) f.analysed_pairs.push_back(entry.first);
  std::sort(f.analysed_pairs.begin(), f.analysed_pairs.end());
  f.symbolic_covers_k = true;
  sys.analysed = true;
  ++sys.analyses;
  sys.factor_nonzeros = a.lnz;
  sys.factor_flops = a.flops;
  sys.supernodal = f.L->is_super;
  sys.supernodes = f.L->is_super ? static_cast<long>(f.L->nsuper) : 0;
  sys.analyse_seconds = a.seconds;
  if (sys.diagnostics.trace_solver)
    std::fprintf(stderr, "libdda solver: step %ld analysis (%s): n %d, nnz(K) %ld, nnz(L) %.0f, flops %.3g, %zu supernodes, %.4f s (ordering %.4f s)%s\n",
                 world.step_count(), to_string(a.ordering), sys.unknowns, static_cast<long>(sys.K.nonZeros()), a.lnz,
                 a.flops, static_cast<size_t>(f.L->nsuper), a.seconds, a.ordering_seconds,
                 beside ? ", made ahead" : "");
}

// Makes K's current pattern the factor's analysis: the one started ahead if there is one (the
// same analysis, made meanwhile on another thread), else one made here.
void analyse_cholmod(const World& world, SolverState& sys, CholmodFactor& f) {
  if (f.ahead.valid()) {
    install_analysis(world, sys, f, f.ahead.get());  // (rethrows the analysis's SolverError)
    ++sys.analyses_ahead;
    return;
  }
  install_analysis(world, sys, f, analyse_pattern(world, sys, f.common));
}

// Waits for and discards an analysis started ahead, before K's pattern changes under it.
void drop_analysis_ahead(SolverState& sys) {
  if (!sys.cholmod || !sys.cholmod->ahead.valid()) return;
  sys.cholmod->ahead.wait();
  sys.cholmod->ahead = {};
}

// Starts the analysis of a new pattern on another thread as soon as the pattern is built: it
// reads only K's pattern, the blocks' unknowns and the pair slots, which nothing changes until
// the next build_system_pattern (drop_analysis_ahead), while the main thread assembles K's
// values, predicts and solves with the last factor (predict_displacement), and then takes it
// at the attempt's first factorisation (analyse_cholmod). A pattern that only grew keeps its
// factor for updates, but its next full factorisation needs the grown pattern's analysis: that
// one starts too. The same pattern gives the same analysis, so the bits are the same. Only on
// the CHOLMOD path, once it has a factor workspace. SolverDiagnostics::analysis_ahead = false (read at each
// pattern) analyses at the factorisation: a diagnosis knob.
void start_analysis_ahead(const World& world, SolverState& sys) {
  if (!sys.diagnostics.analysis_ahead) return;
  const bool grown = sys.analysed && !sys.grown_positions.empty();
  if ((sys.analysed && !grown) || !sys.cholmod || sys.unknowns == 0 || sys.cholmod->ahead.valid() ||
      resolved_solver(sys, sys.unknowns) != LinearSolverKind::CholmodSupernodal)
    return;
  CholmodFactor& f = *sys.cholmod;
  f.ahead = std::async(std::launch::async, [&world, &sys, &f] { return analyse_pattern(world, sys, f.ahead_common); });
}

// The numeric factorisation of K into f.L (analysed for K's pattern): a supernodal factor by
// factorize_supernodal on `threads` threads, a simplicial one by CHOLMOD. When K is not
// positive definite the supernodal factor is made again by cholmod_factorize, whose status and
// L->minor the caller diagnoses. SolverDiagnostics::own_supernodal_factorization = false makes every factor
// with cholmod_factorize: a diagnosis knob (other bits, the same answer to round-off).
// The BLAS runs on one thread (the factor's bits would depend on its thread count), or on
// SolverDiagnostics::factor_blas_threads, a measurement knob: cholmod_factorize's only
// parallelism is the BLAS's.
void numeric_factor(SolverState& sys, CholmodFactor& f, int threads) {
  cholmod_common& c = f.common;
  cholmod_sparse A = view(sys.K);
  cholmod_factor* L = f.L;
  use_blas_threads(std::max(1, sys.diagnostics.factor_blas_threads));
  f.drop_copy_ahead();  // (it reads L->x, which this rewrites)
  if (L->is_super && !L->x && !f.give_values(sys.kept_value_arrays)) return;  // status says why
  if (L->is_super && sys.diagnostics.own_supernodal_factorization) {
    // (no plan: the analysis was made with own_supernodal_factorization off)
    if (f.plan.nsuper == 0) f.plan = plan_supernodal(L, sys.K.outerIndexPtr(), sys.K.innerIndexPtr());
    if (factorize_supernodal(f.plan, sys.K.valuePtr(), L, threads) < 0) {
      c.status = CHOLMOD_OK;
      return;
    }
  }
  cholmod_factorize(&A, L, &c);
}

void factor_cholmod(const World& world, const StepContext& ctx, SolverState& sys, bool allow_update) {
  if (!sys.cholmod) sys.cholmod = std::make_unique<CholmodFactor>(sys.supernodal_switch);
  CholmodFactor& f = *sys.cholmod;
  f.fresh_memory = sys.diagnostics.fresh_factor_memory;
  cholmod_common& c = f.common;
  if (!sys.grown_positions.empty()) {
    // K's pattern grew: the factor stays the factor of the recorded K, now placed in the new
    // pattern (zero on the new entries), so the new pairs' springs come in as updates. L's
    // symbolic analysis no longer covers K: the next full factorisation analyses first.
    if (f.valid) {
      std::vector<double> moved(static_cast<size_t>(sys.K.nonZeros()), 0.0);
      for (size_t q = 0; q < sys.grown_positions.size(); ++q) moved[sys.grown_positions[q]] = f.factored[q];
      f.factored = std::move(moved);  // (try_update sizes its zeroed scratch to K)
    }
    f.symbolic_covers_k = false;
    sys.grown_positions.clear();
  }
  f.last_rank = -1;
  f.last_path_work = -1;
  f.last_new_pairs = -1;
  f.last_conversion_seconds = -1;
  f.why_full = !allow_update ? "residual" : !sys.analysed || !f.valid ? "no factor" : "";
  if (allow_update && sys.analysed && f.valid && sys.diagnostics.low_rank_updates && try_update(world, ctx, sys)) {
    f.used_update = true;
    return;
  }
  if (!sys.analysed || !f.symbolic_covers_k) analyse_cholmod(world, sys, f);
  f.used_update = false;
  f.retire_copy();
  f.valid = false;
  const auto t0 = Clock::now();
  numeric_factor(sys, f, world.settings().solver_threads);
  sys.factorization_seconds += seconds_since(t0);
  ++sys.factorizations;
  if (c.status < CHOLMOD_OK) throw_cholmod(world, c, "factorisation");
  const int n = static_cast<int>(f.L->n);
  // Columns 0 .. minor-1 of L are valid (minor = n when K is positive definite).
  const int minor = c.status == CHOLMOD_NOT_POSDEF ? static_cast<int>(f.L->minor) : n;
  const int bad = first_bad_pivot(factor_pivots(f.L, std::min(minor, n)), static_cast<const int*>(f.L->Perm),
                                  diagonal_of(sys.K), minor < n ? minor : -1);
  if (bad >= 0) throw_singular(world, sys, static_cast<const int*>(f.L->Perm)[bad]);
  f.factored.assign(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros());
  f.full_values = f.factored;
  f.states.resize(world.contacts().size());
  for (size_t k = 0; k < world.contacts().size(); ++k) f.states[k] = world.contacts()[k].state;
  f.stamp_step = world.step_count();
  f.stamp_attempt = ctx.report.attempts;
  f.stamp_pn = ctx.penalty;
  f.stamp_ks = ctx.shear_penalty;
  f.valid = true;
  f.start_copy_ahead(sys.kept_copy_arrays);
}

// x = A^-1 b with A the matrix that factor L is of (b: one value per unknown; `what` names the
// solve in a SolverError).
Eigen::VectorXd solve_with_factor(const World& world, cholmod_factor* L, cholmod_common& c, const Eigen::VectorXd& b,
                                  const char* what) {
  use_blas_threads(1);  // solves with a supernodal factor use the BLAS
  cholmod_dense B;
  std::memset(&B, 0, sizeof B);
  B.nrow = B.d = B.nzmax = static_cast<size_t>(b.size());
  B.ncol = 1;
  B.x = const_cast<double*>(b.data());  // (cholmod_solve reads B only)
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_solve(CHOLMOD_A, L, &B, &c);
  if (!X) throw_cholmod(world, c, what);
  Eigen::VectorXd out = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(X->x), static_cast<int>(L->n));
  cholmod_free_dense(&X, &c);
  return out;
}

Eigen::VectorXd solve_cholmod(const World& world, SolverState& sys) {
  CholmodFactor& f = *sys.cholmod;
  return solve_with_factor(world, f.Lu ? f.Lu : f.L, f.common, sys.F, "solve");
}

#else
void drop_analysis_ahead(SolverState&) {}
void start_analysis_ahead(const World&, SolverState&) {}
#endif  // DDA_HAVE_CHOLMOD

}  // namespace

namespace {
// The solver a system of `unknowns` unknowns runs with (sys.kind is already what this build
// offers: see available_solver).
LinearSolverKind resolved_solver(const SolverState& sys, int unknowns) {
  if (sys.kind != LinearSolverKind::Auto) return sys.kind;
  return unknowns < kAutoCholmodUnknowns ? LinearSolverKind::EigenLdlt : LinearSolverKind::CholmodSupernodal;
}
}  // namespace

SolverMemory solver_memory(const SolverState& sys) {
  SolverMemory m;
#ifdef DDA_HAVE_CHOLMOD
  if (sys.active != LinearSolverKind::CholmodSupernodal || !sys.analysed || !sys.cholmod) return m;
  const CholmodFactor& f = *sys.cholmod;
  m.analysed = true;
  m.analysis_covers = f.symbolic_covers_k && f.L;
  m.pairs.reserve(sys.pair_slot.size());
  for (const auto& entry : sys.pair_slot) m.pairs.push_back(entry.first);
  std::sort(m.pairs.begin(), m.pairs.end());
  if (f.L && f.L->x && !f.full_values.empty()) {
    m.factor_pairs = f.analysed_pairs;
    m.factor_values = f.full_values;
  }
#else
  (void)sys;
#endif
  return m;
}

void restore_solver_memory(const World& world, const SolverMemory& memory, SolverState& sys) {
  if (!memory.analysed) return;
#ifdef DDA_HAVE_CHOLMOD
  const int n = world.blocks().count();
  auto build_pattern = [&](const std::vector<long long>& pairs) {
    StepContext ctx;  // one "contact" per pair, all in the pattern
    ctx.kin.resize(pairs.size());
    ctx.in_pattern.assign(pairs.size(), 1);
    for (size_t q = 0; q < pairs.size(); ++q) {
      const long long lo = pairs[q] >> 32, hi = pairs[q] & 0xffffffffLL;
      if (lo < 0 || hi <= lo || hi >= n)
        throw InputError("checkpoint: the solver's pattern pairs blocks " + std::to_string(lo) + " and " +
                         std::to_string(hi) + ", which the scene (" + std::to_string(n) + " blocks) does not have");
      ctx.kin[q].a = static_cast<int>(lo);
      ctx.kin[q].b = static_cast<int>(hi);
    }
    build_system_pattern(world, ctx, sys);
  };
  const bool with_factor = !memory.factor_values.empty();
  build_pattern(with_factor ? memory.factor_pairs : memory.pairs);
  // The memory is only written on the CHOLMOD path; a build without CHOLMOD, or a scene the
  // auto rule puts on LDL^T, starts afresh (no pattern to keep).
  if (resolved_solver(sys, sys.unknowns) != LinearSolverKind::CholmodSupernodal) return;
  sys.active = LinearSolverKind::CholmodSupernodal;
  sys.cholmod = std::make_unique<CholmodFactor>(sys.supernodal_switch);
  CholmodFactor& f = *sys.cholmod;
  f.fresh_memory = sys.diagnostics.fresh_factor_memory;
  if (!with_factor) {
    if (memory.analysis_covers) analyse_cholmod(world, sys, f);
    sys.analysed = true;  // (not covering: the first factorisation analyses, as it would have)
    return;
  }
  // The last full factorisation, made again from its matrix in its own pattern and analysis:
  // the same bits, for the next step's prediction (predict_displacement).
  if (memory.factor_values.size() != static_cast<size_t>(sys.K.nonZeros()))
    throw InputError("checkpoint: the solver's factor has " + std::to_string(memory.factor_values.size()) +
                     " matrix values, its pattern " + std::to_string(sys.K.nonZeros()));
  analyse_cholmod(world, sys, f);
  std::copy(memory.factor_values.begin(), memory.factor_values.end(), sys.K.valuePtr());
  numeric_factor(sys, f, world.settings().solver_threads);
  if (f.common.status != CHOLMOD_OK) throw InputError("checkpoint: the solver's factor matrix is not positive definite");
  f.full_values = memory.factor_values;
  sys.assembled_states.clear();  // K holds the factor's values, not an assembly
  if (memory.pairs != memory.factor_pairs) {
    // The pattern grew after the factorisation (within its step): as then, the factor stays
    // and its analysis no longer covers the pattern.
    build_pattern(memory.pairs);
    if (!sys.analysed) throw InputError("checkpoint: the solver's pattern does not hold its factor's pattern");
    sys.grown_positions.clear();
    f.symbolic_covers_k = false;
  }
#else
  (void)world;
  (void)sys;
#endif
}

bool pattern_of_flagged_pairs(const World& world, const SolverState& sys) {
  const Blocks& b = world.blocks();
  int unknowns = 0;
  for (int i = 0; i < b.count(); ++i)
    for (int k = 0; k < 6; ++k) unknowns += b.free_dofs[i] >> k & 1;
  return resolved_solver(sys, unknowns) == LinearSolverKind::CholmodSupernodal;
}

namespace {
// The free unknowns x (one per unknown) into ctx.d; prescribed entries are left as they are.
void write_unknowns(const SolverState& sys, const Eigen::VectorXd& x, StepContext& ctx) {
  for (size_t i = 0; i < sys.dof_index.size(); ++i)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[i][a] >= 0) ctx.d[i][a] = x[sys.dof_index[i][a]];
}
}  // namespace

bool predict_displacement(const World& world, StepContext& ctx, SolverState& sys) {
#ifdef DDA_HAVE_CHOLMOD
  const int iterations = world.settings().prediction_iterations;
  if (iterations <= 0 || sys.active != LinearSolverKind::CholmodSupernodal || !sys.cholmod || sys.unknowns == 0)
    return false;
  CholmodFactor& f = *sys.cholmod;
  // The last full factorisation, if there is one of this numbering: a factor whose pattern was
  // analysed but not yet factorised has no values (L->x null; minor < n after a failure).
  cholmod_factor* L = f.L;
  if (!L || !L->x || static_cast<int>(L->n) != sys.unknowns || L->minor < L->n) return false;
  // Only in a jammed packing (mean coordination 2 closed / moving blocks >= 3), whose contact
  // network and matrix carry over from step to step.
  const Blocks& b = world.blocks();
  int moving = 0, closed = 0;
  for (int i = 0; i < b.count(); ++i) moving += b.free_dofs[i] != 0;
  for (const Contact& con : world.contacts()) closed += con.state != ContactState::Open;
  if (2.0 * closed < kPredictionMinCoordination * moving) return false;
  const auto t0 = Clock::now();
  // z = M^-1 r with M the factor's matrix (last step's K at that step's states)
  auto precondition = [&](const Eigen::VectorXd& r) { return solve_with_factor(world, L, f.common, r, "prediction solve"); };
  // Preconditioned conjugate gradients from x0 = M^-1 F (Saad, Iterative Methods, Alg. 9.1).
  const auto K = sys.K.selfadjointView<Eigen::Lower>();
  Eigen::VectorXd x = precondition(sys.F);
  Eigen::VectorXd r = sys.F - K * x;
  Eigen::VectorXd z = precondition(r);
  Eigen::VectorXd p = z;
  double rz = r.dot(z);
  for (int k = 0; k < iterations && rz > 0; ++k) {
    const Eigen::VectorXd q = K * p;
    const double pq = p.dot(q);
    if (!(pq > 0)) break;  // K not positive definite along p: the factorisation will say where
    const double alpha = rz / pq;
    x += alpha * p;
    if (k + 1 == iterations) break;
    r -= alpha * q;
    z = precondition(r);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  // A new pattern's analysis, started when the pattern was built, ran meanwhile
  // (start_analysis_ahead): L is the new symbolic factor from here. (A pattern that only grew
  // keeps its factor for the updates: its analysis waits for the next full factorisation.)
  if (f.ahead.valid() && sys.grown_positions.empty()) {
    analyse_cholmod(world, sys, f);
    ++sys.analyses_beside_prediction;
  }
  ctx.report.times.solve += seconds_since(t0);
  if (!x.allFinite()) return false;
  ++sys.predictions;
  ctx.d = ctx.prescribed_d;
  write_unknowns(sys, x, ctx);
  return true;
#else
  (void)world;
  (void)ctx;
  (void)sys;
  return false;
#endif
}

namespace {
// x = K^-1 F with the factor in sys, and its relative residual ||K x - F|| / ||F||.
Eigen::VectorXd solve_with_current_factor(const World& world, SolverState& sys, bool use_cholmod, double& residual) {
#ifdef DDA_HAVE_CHOLMOD
  Eigen::VectorXd x = use_cholmod ? solve_cholmod(world, sys) : Eigen::VectorXd(sys.ldlt.solve(sys.F));
#else
  (void)world;
  (void)use_cholmod;
  Eigen::VectorXd x = sys.ldlt.solve(sys.F);
#endif
  const Eigen::VectorXd r = sys.K.selfadjointView<Eigen::Lower>() * x - sys.F;
  const double fn = sys.F.norm();
  residual = fn > 0 ? r.norm() / fn : r.norm();
  return x;
}

void finish_solve(const World& world, const SolverState& sys, const Eigen::VectorXd& x, StepContext& ctx) {
  write_unknowns(sys, x, ctx);
  if (!x.allFinite()) {
    throw SolverError("non-finite displacement in the solve at step " + std::to_string(world.step_count()),
                      world.step_count());
  }
}

bool uses_cholmod(const SolverState& sys) {
#ifdef DDA_HAVE_CHOLMOD
  return sys.active == LinearSolverKind::CholmodSupernodal;
#else
  (void)sys;
  return false;
#endif
}
}  // namespace

double linear_solve(const World& world, StepContext& ctx, SolverState& sys) {
  ctx.d = ctx.prescribed_d;
  if (sys.unknowns == 0) return 0;
  Eigen::VectorXd x;
  double residual = 0;
  for (bool allow_update = true;; allow_update = false) {
    auto t0 = Clock::now();
#ifdef DDA_HAVE_CHOLMOD
    if (!sys.analysed) {
      sys.active = resolved_solver(sys, sys.unknowns);
      if (sys.active != LinearSolverKind::CholmodSupernodal) sys.cholmod.reset();
    }
    const bool use_cholmod = uses_cholmod(sys);
    if (use_cholmod)
      factor_cholmod(world, ctx, sys, allow_update);
    else
#else
    (void)allow_update;
    const bool use_cholmod = false;
#endif
      factor_ldlt(world, sys);
    const double factor_s = seconds_since(t0);
    ctx.report.times.factorize += factor_s;
    t0 = Clock::now();
    x = solve_with_current_factor(world, sys, use_cholmod, residual);
    ctx.report.times.solve += seconds_since(t0);
#ifdef DDA_HAVE_CHOLMOD
    if (use_cholmod) {
      CholmodFactor& f = *sys.cholmod;
      if (sys.diagnostics.trace_solver) {
        std::fprintf(stderr, "libdda solver: step %ld %s (%s) rank %d residual %.3e, %.4f s + solve %.4f s", world.step_count(),
                     f.used_update ? "update" : "factorize", f.why_full, f.last_rank, residual, factor_s, seconds_since(t0));
        if (f.last_path_work >= 0)  // counted past the rank limit (try_update)
          std::fprintf(stderr, " (path work %.3g of %.3g flops, %d new-pair springs)", f.last_path_work, sys.factor_flops,
                       f.last_new_pairs);
        if (f.last_conversion_seconds >= 0) std::fprintf(stderr, " (copy into Lu %.4f s)", f.last_conversion_seconds);
        std::fprintf(stderr, "\n");
      }
      // An updated factor must solve about as well as a fresh one; else factorise afresh.
      if (f.used_update && !(residual <= std::max(kUpdateResidualFloor, 1e2 * f.full_residual))) continue;
      if (!f.used_update) f.full_residual = residual;
    }
#endif
    break;
  }
  finish_solve(world, sys, x, ctx);
  return residual;
}

double linear_resolve(const World& world, StepContext& ctx, SolverState& sys) {
  // K must be the factor's: an assembly that rewrote any of it (a state changed) needs linear_solve.
  if (sys.rewrote_all || !sys.rewritten.empty() || !sys.analysed) return linear_solve(world, ctx, sys);
  ctx.d = ctx.prescribed_d;
  if (sys.unknowns == 0) return 0;
  const auto t0 = Clock::now();
  double residual = 0;
  const Eigen::VectorXd x = solve_with_current_factor(world, sys, uses_cholmod(sys), residual);
  ctx.report.times.solve += seconds_since(t0);
  finish_solve(world, sys, x, ctx);
  return residual;
}

}  // namespace dda
