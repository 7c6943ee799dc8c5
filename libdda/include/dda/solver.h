// SPDX-License-Identifier: MIT
// The linear solver as a user sees it: the choice of factorisation (Settings::linear_solver),
// the build's CHOLMOD and BLAS, and the SolverState a World keeps between steps, with its counts
// (World::solver_state()). The solver's stages (pattern, assembly, factorisation, updates,
// prediction) are the engine's own, in libdda/src/solver/.
//
// Stage 5 (and the matrix that stages 3-4 fill): the global system K D = F over the free
// unknowns only. Prescribed unknowns are eliminated (their known values move to the right-hand
// side), so fixed blocks and the constrained directions of plates never enter the matrix.
// K is stored as its lower triangle (column-major, int indices).
//
// Three factorisations (Settings::linear_solver; by default the block Cholesky below 1,000
// unknowns, CHOLMOD from there up):
// (On the CHOLMOD path World keeps in the pattern only the block pairs of closed contacts and of
// open ones about to close: K is zero on the others, and at 5,495 loosely packed particles
// leaving them out takes a factorisation from 1.3e9 to about 1e8 flops; a contact that closes
// outside the pattern makes World grow it within the step.)
//  - cholmod: CHOLMOD LL^T, simplicial or supernodal as CHOLMOD chooses by flops per entry of
//    the factor, with a fill-reducing ordering (METIS nested dissection)
//    computed on the block graph (one node per block with free unknowns, one edge per block
//    pair in the pattern) and expanded to the unknowns, so the ordering works on a graph 36x
//    smaller and every block's unknowns stay together. Within the open-close loop of one
//    attempt only the contacts that changed state change K: their springs are applied as
//    rank-one updates / downdates of the factor (cholmod_updown) instead of a new factorisation,
//    when that costs less (a few springs, or many whose tree-path work is a small share of a
//    factorisation's flops) and after checking that they account for the whole change of K;
//    the solve's residual is checked too, and a full factorisation is done whenever either
//    check fails;
//  - blocks: a block Cholesky (L D L^T) over the blocks' 6 x 6 couplings (solver/block_cholesky.h),
//    AMD on the block graph, fixed-size dense kernels, one numeric factorisation per open-close
//    iteration: the small-system path (3-4.6x faster per factorisation than ldlt at 26-101
//    blocks, measured with bench_scaling --scenes);
//  - ldlt: Eigen's SimplicialLDLT with AMD ordering over the unknowns, one numeric
//    factorisation per open-close iteration (the engine's original solver).
// Either way the symbolic analysis is reused while the sparsity pattern is unchanged.
// Benchmarking and diagnosis switches (the ordering, the updates and their rank, the traces,
// the analysis ahead, CHOLMOD's numeric factorisation, fresh factor memory) are
// Settings::diagnostics (SolverDiagnostics, scene.h), copied into the SolverState.
#pragma once
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <string>
#include <algorithm>
#include <climits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dda/scene.h"
#include "dda/types.h"

namespace dda {

// Auto (Settings::linear_solver): BlockCholesky below kAutoCholmodUnknowns unknowns,
// CholmodSupernodal from there up (EigenLdlt there without CHOLMOD). The switch is measured on
// bench_scaling's static grids (docs/results/performance.md, "Small and mid-size scenes"): the
// block factor's step is the faster one to 864 unknowns, the two are even at 1,350, and CHOLMOD's
// (supernodal, with its updates and prediction) is twice as fast at 2,400.
constexpr int kAutoCholmodUnknowns = 1000;
// Supernodal factors (LL^T, BLAS on dense blocks; supernodal_factor.h) from this ratio of
// flops to nnz(L) up, else CHOLMOD's simplicial LDL^T (40 is CHOLMOD's own default; see
// solver/cholmod_workspace.cpp). SolverDiagnostics::supernodal_switch replaces it (a measurement knob).
constexpr double kSupernodalSwitch = 40;

// What a requested solver runs as in this build: CholmodSupernodal -> EigenLdlt when the library
// was built without CHOLMOD, and Auto -> EigenLdlt when it was built with DDA_DEFAULT_SOLVER_LDLT;
// else as asked.
// (World refuses an explicit CholmodSupernodal without CHOLMOD before it gets here.)
LinearSolverKind available_solver(LinearSolverKind requested);
bool cholmod_available();  // the library was built with CHOLMOD

// The BLAS under the supernodal factorisation and CHOLMOD's solves. A threaded BLAS (OpenBLAS,
// which libsundials-dev brings in on Debian) splits its dense kernels by its thread count, so a
// factor's last bits would depend on that count: by default the machine's core count, or
// OPENBLAS_NUM_THREADS. The solver sets it to 1 before each factorisation and solve instead,
// and threads the factorisation itself by subtrees, as tasks of the World's TaskSystem
// (Settings::threads, dda/tasks.h), whose bits do not depend on the count. The BLAS is found by name at run time (openblas_set_num_threads,
// whatever libblas.so.3 points to); another BLAS offers no thread control here and is taken to
// be single-threaded (the reference BLAS). Not thread-safe: the count is one per process.
// (SolverDiagnostics::factor_blas_threads, a measurement knob, sets another count for the
// factorisations.) OpenBLAS's pthread build also spins worker threads from the moment it loads
// (0.04-0.09 s of CPU per process): each new SolverState stops them (blas_thread_shutdown_), and
// OpenBLAS starts them again by itself for a call that runs on more threads.
//  - blas_description: "OpenBLAS 0.3.21 ... MAX_THREADS=64" (its own config string), or
//    "a BLAS without thread control (taken as single-threaded)";
//  - blas_thread_control: whether the thread count can be set;
//  - blas_threads: the count the BLAS runs with now (1 without thread control);
//  - use_blas_threads(n): sets it (n >= 1; more than 1 needs thread control); InputError when
//    that cannot be, or when the BLAS runs fewer than n (its compiled maximum).
std::string blas_description();
bool blas_thread_control();
int blas_threads();
void use_blas_threads(int threads);

// The slot of each block pair of the pattern: (key lo << 32 | hi, slot) sorted by key, looked up by
// binary search (a flat list that the pattern refills in place at every step, where a hash map
// allocated a node per pair).
struct PairSlots {
  std::vector<std::pair<long long, int>> entries;
  // The slot of `key` (-1 when the pair is not in the pattern).
  int find(long long key) const {
    const auto it = std::lower_bound(entries.begin(), entries.end(), std::pair<long long, int>(key, INT_MIN));
    return it != entries.end() && it->first == key ? it->second : -1;
  }
  size_t count(long long key) const { return find(key) >= 0 ? 1 : 0; }
  int at(long long key) const {  // std::out_of_range when the pair is not in the pattern
    const int slot = find(key);
    if (slot < 0) throw std::out_of_range("PairSlots::at: block pair not in the pattern");
    return slot;
  }
  size_t size() const { return entries.size(); }
  void clear() { entries.clear(); }
  auto begin() const { return entries.begin(); }
  auto end() const { return entries.end(); }
};

struct CholmodFactor;  // CHOLMOD workspace and factor (solver/solver_internal.h)
struct BlockFactor;    // the block Cholesky factor (solver/block_cholesky.h)

struct SolverState {
  using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  explicit SolverState(LinearSolverKind kind = LinearSolverKind::Auto, const SolverDiagnostics& diagnostics = {});
  ~SolverState();
  SolverState(const SolverState&) = delete;
  SolverState& operator=(const SolverState&) = delete;

  LinearSolverKind kind = LinearSolverKind::EigenLdlt;    // as configured
  LinearSolverKind active = LinearSolverKind::EigenLdlt;  // resolved at each analysis
  SolverDiagnostics diagnostics;                 // Settings::diagnostics of its World
  double supernodal_switch = kSupernodalSwitch;  // CHOLMOD path; read when its factor is made
  int unknowns = 0;
  std::vector<std::array<int, 6>> dof_index;  // per block: global index or -1 (prescribed)
  SparseMatrix K;                             // lower triangle
  Eigen::VectorXd F;
  Eigen::VectorXd solution, residual_vector;  // the last solve's x and K x - F (kept, not reallocated)
  std::vector<double> base_values;            // block terms only, copied each iteration
  std::vector<char> moved_blocks;             // per block: moved by prescription (load_block_terms)
  Eigen::VectorXd base_rhs;
  // For each block pair slot: value index of entry (a, b) of the 6 x 6 coupling (row-major),
  // -1 when that entry is not stored (prescribed unknown, or upper triangle of a diagonal block).
  std::vector<std::array<int, 36>> slot_entries;
  std::vector<int> diagonal_slot;             // per block
  PairSlots pair_slot;
  std::vector<std::pair<int, int>> slots;     // block pair (lo, hi) of each slot
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  std::unique_ptr<CholmodFactor> cholmod;
  std::unique_ptr<BlockFactor> blocks;
  std::vector<int> last_outer, last_inner;    // pattern of the last built matrix
  bool analysed = false;
  // When the last pattern change only added entries and the CHOLMOD path keeps its factor
  // (a contact closed outside the pattern within a step): the new position in K of each entry
  // of the pattern before, until the factor's recorded K is moved over (solver/cholmod_factor.cpp).
  std::vector<int> grown_positions;
  // Statistics: of the last analysis (nnz(L); flops on the CHOLMOD path only), and counts of
  // analyses, numeric factorisations and low-rank updates (CHOLMOD path) so far.
  double factor_nonzeros = 0, factor_flops = 0, analyse_seconds = 0;
  bool supernodal = false;  // CHOLMOD path: the last analysis made a supernodal factor
  long supernodes = 0;      // and its supernodes (0: simplicial)
  long analyses = 0, factorizations = 0, updates = 0, predictions = 0;  // predictions: predict_displacement
  // Block L D L^T path: factorisations that redid only the columns a change reached, and those
  // columns, summed over them.
  long partial_refactorizations = 0, refactored_columns = 0;
  double factorization_seconds = 0;  // CHOLMOD path: wall time of its numeric factorisations so far (s)
  // Of `analyses`: made on another thread from the moment the pattern was built
  // (analyses_ahead), and of those, taken at the end of a prediction (beside it).
  long analyses_ahead = 0, analyses_beside_prediction = 0;
  long factorizations_since_analysis = 0;  // LDLT path: numeric factorisations of the current analysis
  // CHOLMOD path, supernodal factors: numeric factorisations into a value array kept from an
  // earlier factor, and simplicial copies for updates made into arrays kept from an earlier copy
  // (instead of allocated afresh).
  long kept_value_arrays = 0, kept_copy_arrays = 0;
  // Contact assembly's memory (assemble_contact.cpp): each contact's state when K last got its
  // contact terms (empty: K must be assembled afresh; load_block_terms and build_system_pattern
  // empty it), and, from build_system_pattern, the contacts of each block and of each pair slot
  // (CSR, increasing index).
  std::vector<ContactState> assembled_states;
  std::vector<int> block_contact_begin, block_contacts, slot_contact_begin, slot_contacts;
  // Positions of K that the last assembly rewrote, when it rewrote only some (after a few
  // contacts changed state); every other entry holds what the assembly before gave it.
  bool rewrote_all = true;
  std::vector<int> rewritten;
  std::vector<int> dirty_slots;  // assemble_contact's working list: the slots to rewrite
  // F's contact terms, per contact in contact order (contact c's are rhs_terms[rhs_term_begin[c]
  // .. rhs_term_begin[c + 1])), in the order an assembly adds them: a known value, or the
  // friction of a sliding contact on one component of its tangent, which follows that contact's
  // last normal force. Between two assemblies of the same states F is base_rhs plus these, in
  // this order; a state change records its contacts' terms anew (assemble_contact.cpp). Empty
  // rhs_term_begin: not recorded since the last full assembly.
  struct RhsTerm {
    int index;     // unknown of F
    int friction;  // -1: a known value; else 12 x contact + component (0-5: block a's, 6-11: b's)
    double value;  // the known value
  };
  std::vector<RhsTerm> rhs_terms, rhs_terms_next;
  std::vector<int> rhs_term_begin, rhs_term_begin_next;
  bool recording_rhs = false;  // add_rhs_value records into rhs_terms_next too
  // Block L D L^T path: K is the last factor's but for the entries of the slots listed (true only
  // after a factorisation, and while only assemble_contact's rewrites of slots followed it), so
  // that the next factorisation redoes only the columns they reach (solver/block_cholesky.h).
  bool k_matches_factor = false;
  std::vector<int> slots_since_factor;
  // build_system_pattern's working lists, kept so that a warm step allocates none of them.
  struct PatternScratch {
    std::vector<std::pair<long long, int>> keyed;  // (pair key, contact), sorted
    std::vector<std::pair<int, int>> leaders, higher_pairs, by_block, by_slot;
    std::vector<int> higher_begin, higher, outer, inner, grown, group_at;
    // The slots and numbering of the last pattern built (K's and the entry lookups').
    std::vector<std::pair<int, int>> last_slots;
    std::vector<std::array<int, 6>> last_dof_index;
  } scratch;
};

}  // namespace dda
