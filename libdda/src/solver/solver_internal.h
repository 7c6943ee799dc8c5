// SPDX-License-Identifier: MIT
// What the solver's files (libdda/src/solver/) share and nothing else sees (not installed): the
// clock and pair keys, the solver a system resolves to, the pivot checks, the Eigen
// factorisation, and with CHOLMOD the factor workspace (CholmodFactor) and the steps of its path.
// Each declaration names the file that defines it.
#pragma once
#include <vector>

#include "../stage_timer.h"
#include "linear_solve.h"

#ifdef DDA_HAVE_CHOLMOD
#include <cholmod.h>

#include <memory>

#include "../task.h"
#include "supernodal_cholmod.h"
#endif

namespace dda::solver_detail {

using Clock = StageClock;  // seconds_since: stage_timer.h
inline long long pair_key(int i, int j) { return static_cast<long long>(i) << 32 | static_cast<unsigned>(j); }

// solver_kind.cpp
LinearSolverKind resolved_solver(const SolverState& sys, int unknowns);

// pivots.cpp
[[noreturn]] void throw_singular(const World& world, const SolverState& sys, int dof);
bool pivot_holds(double pivot, double kjj);
int first_bad_pivot(const std::vector<double>& pivot, const int* orig, const std::vector<double>& diag, int fallback);
double diagonal_entry(const SolverState::SparseMatrix& K, int j);
std::vector<double> diagonal_of(const SolverState::SparseMatrix& K);

// eigen_ldlt.cpp
void factor_ldlt(const World& world, SolverState& sys);

// linear_solve.cpp
void write_unknowns(const SolverState& sys, const Eigen::VectorXd& x, StepContext& ctx);

// analysis_ahead.cpp (no_cholmod.cpp without CHOLMOD: nothing to start or drop)
void drop_analysis_ahead(SolverState& sys);
void start_analysis_ahead(const World& world, SolverState& sys);

}  // namespace dda::solver_detail

#ifdef DDA_HAVE_CHOLMOD

namespace dda {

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
  // What the current factor was built for: step, attempt, pn, ks and the contact springs of its
  // K (StepContext::springs of the assembly it factorised or updated to).
  long stamp_step = -1;
  int stamp_attempt = 0;
  double stamp_pn = 0, stamp_ks = 0;
  std::vector<ContactSprings> springs;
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
  // Memory kept from one factor to the next: nearly every step makes a new analysis, and value
  // arrays allocated afresh for it (L->x and the simplicial copy's, tens of MB at 5,500 grains)
  // would be page-faulted in at their first use. All in `common` (cholmod_malloc).
  double* spare_values = nullptr;  // the value array of a retired supernodal L
  size_t spare_capacity = 0;       // its size (doubles)
  size_t values_capacity = 0;      // the size of L->x while L is numeric supernodal (>= L->xsize)
  cholmod_factor* spare_copy = nullptr;  // a retired Lu, its arrays kept for the next copy
  Task<void> copy_ahead;                 // start_copy_ahead's copy of L into pending_copy
  cholmod_factor* pending_copy = nullptr;
  // A second workspace, for an analysis run on another thread (start_analysis_ahead) while
  // the main thread assembles, predicts and solves in `common`; set up the same way.
  cholmod_common ahead_common;
  Task<PatternAnalysis> ahead;  // that analysis, while it is pending (valid())
  // SolverDiagnostics::fresh_factor_memory of the SolverState that owns it (set at each solve):
  // every supernodal factor's value array allocated afresh and CHOLMOD's copy and conversion
  // for the updates (cholmod_copy_factor, cholmod_change_factor) instead of the kept arrays;
  // the same bits.
  bool fresh_memory = false;

  // (cholmod_workspace.cpp)
  explicit CholmodFactor(double supernodal_switch);
  static void configure(cholmod_common& common, double supernodal_switch);
  ~CholmodFactor();
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  void free_spare_values();
  // Keeps the larger of the spare value array and `values` (`capacity` doubles), freeing the
  // other.
  void keep_values(double* values, size_t capacity);
  // Frees L, keeping its value array if it has one.
  void retire_factor();
  // A new array's size for `entries`: 10 % more, so that the next analyses, whose factors
  // differ by a few per cent, fit in it.
  static size_t with_room(size_t entries) { return entries + entries / 10; }
  // Gives the symbolic supernodal L its value array (uninitialised, as cholmod_change_factor
  // would allocate it): the spare one if large enough, else a new one with room. False when out
  // of memory (common.status says so).
  bool give_values(long& kept);
  // Retires Lu (L is current again), keeping its arrays.
  void retire_copy();
  // Makes Lu the simplicial LDL^T copy of L that the updates work on. Of a numeric supernodal
  // L: copy_to_simplicial_ldl's, made ahead or now, in the spare copy's arrays if they fit,
  // else in new ones with room. Of a simplicial L (LDL^T already), or with
  // fresh_memory: CHOLMOD's copy and conversion. False when that fails (out of
  // memory; Lu stays null).
  bool make_copy(long& kept);
  // The spare copy's arrays if they fit L's copy, else null (a spare that does not fit is freed).
  cholmod_factor* spare_fitting_copy();
  // After a full supernodal factorisation, the simplicial copy that a low-rank update would need
  // is written on the second thread into the spare copy's arrays (if they fit; nothing is
  // allocated there) while the main thread solves with L and checks the contacts: L is only
  // read until the next numeric factorisation or analysis, which first wait for it
  // (drop_copy_ahead). The same copy, so the same bits, off the main thread.
  void start_copy_ahead(TaskSystem& tasks, long& kept);
  cholmod_factor* take_copy_ahead();
  // Waits for a copy made ahead and gives its arrays back to the spare copy.
  void drop_copy_ahead();
};

}  // namespace dda

namespace dda::solver_detail {

// cholmod_workspace.cpp
// A CHOLMOD view (no copy) of an n x n symmetric matrix stored as its lower triangle in
// compressed columns: column starts p (n + 1), row indices i, `entries` of them, values x
// (null: the pattern only).
cholmod_sparse lower_triangle_view(size_t n, size_t entries, int* p, int* i, double* x);
cholmod_sparse view(SolverState::SparseMatrix& K);  // K's lower triangle, its values
[[noreturn]] void throw_cholmod(const World& world, const cholmod_common& c, const char* what);
[[noreturn]] void throw_cholmod(long step, const cholmod_common& c, const char* what);

// cholmod_analysis.cpp
// What an analysis needs of the World, by value: an analysis made ahead on another thread
// holds no reference to a World, which may move meanwhile.
struct PatternOwner {
  int blocks = 0;  // the World's block count
  long step = 0;   // its step, for the error text
  static PatternOwner of(const World& world);
};
PatternAnalysis analyse_pattern(const PatternOwner& owner, const SolverState& sys, cholmod_common& c);
void analyse_cholmod(const World& world, SolverState& sys, CholmodFactor& f);

// cholmod_factor.cpp
std::vector<double> factor_pivots(const cholmod_factor* L, int count);
void numeric_factor(SolverState& sys, CholmodFactor& f, TaskSystem& tasks);
void factor_cholmod(const World& world, const StepContext& ctx, SolverState& sys, bool allow_update);
Eigen::VectorXd solve_with_factor(const World& world, cholmod_factor* L, cholmod_common& c, const Eigen::VectorXd& b,
                                  const char* what);
Eigen::VectorXd solve_cholmod(const World& world, SolverState& sys);

// elimination_tree.cpp
size_t simplicial_entries(const cholmod_factor* L);
std::vector<int> supernodal_etree(const cholmod_factor* L);
size_t supernodal_entries(const cholmod_factor* L);
std::vector<int> simplicial_etree(const cholmod_factor* L);
std::vector<double> block_path_work_of(const cholmod_factor* L, const SolverState& sys,
                                       const std::vector<int>& inverse_perm);

// low_rank_update.cpp
bool try_update(const World& world, const StepContext& ctx, SolverState& sys);

}  // namespace dda::solver_detail

#else

namespace dda {
struct CholmodFactor {};
}  // namespace dda

#endif  // DDA_HAVE_CHOLMOD
