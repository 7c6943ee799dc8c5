// SPDX-License-Identifier: MIT
// Stage 5 (and the matrix that stages 3-4 fill): the global system K D = F over the free
// unknowns only. Prescribed unknowns are eliminated (their known values move to the right-hand
// side), so fixed blocks and the constrained directions of plates never enter the matrix.
// K is stored as its lower triangle (column-major, int indices).
//
// Two factorisations (Settings::linear_solver; by default CHOLMOD from 1,000 unknowns up):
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
#include <unordered_map>
#include <utility>
#include <vector>

#include "dda/step_context.h"

namespace dda {

// Auto (Settings::linear_solver): EigenLdlt below kAutoCholmodUnknowns unknowns,
// CholmodSupernodal from there up.
// Below this size CHOLMOD is no faster (measured: 303 unknowns, 0.6 ms per factorisation
// either way) and Eigen's LDL^T keeps small scenes bit-identical to earlier releases.
constexpr int kAutoCholmodUnknowns = 1000;
// Supernodal factors (LL^T, BLAS on dense blocks; supernodal_factor.h) from this ratio of
// flops to nnz(L) up, else CHOLMOD's simplicial LDL^T (40 is CHOLMOD's own default; see
// solver/cholmod_workspace.cpp). SolverDiagnostics::supernodal_switch replaces it (a measurement knob).
constexpr double kSupernodalSwitch = 40;

// What a requested solver runs as in this build: EigenLdlt when the library was built without
// CHOLMOD, and Auto -> EigenLdlt when it was built with DDA_DEFAULT_SOLVER_LDLT; else as asked.
// (World refuses an explicit CholmodSupernodal without CHOLMOD before it gets here.)
LinearSolverKind available_solver(LinearSolverKind requested);
bool cholmod_available();  // the library was built with CHOLMOD

// The BLAS under the supernodal factorisation and CHOLMOD's solves. A threaded BLAS (OpenBLAS,
// which libsundials-dev brings in on Debian) splits its dense kernels by its thread count, so a
// factor's last bits would depend on that count: by default the machine's core count, or
// OPENBLAS_NUM_THREADS. The solver sets it to 1 before each factorisation and solve instead,
// and threads the factorisation itself by subtrees (Settings::solver_threads, scene.h), whose
// bits do not depend on the count. The BLAS is found by name at run time (openblas_set_num_threads,
// whatever libblas.so.3 points to); another BLAS offers no thread control here and is taken to
// be single-threaded (the reference BLAS). Not thread-safe: the count is one per process.
// (SolverDiagnostics::factor_blas_threads, a measurement knob, sets another count for the
// factorisations.)
//  - blas_description: "OpenBLAS 0.3.21 ... MAX_THREADS=64" (its own config string), or
//    "a BLAS without thread control (taken as single-threaded)";
//  - blas_thread_control: whether the thread count can be set;
//  - blas_threads: the count the BLAS runs with now (1 without thread control);
//  - use_blas_threads(n): sets it (n >= 1; more than 1 needs thread control); InputError when
//    that cannot be, or when the BLAS runs fewer than n (its compiled maximum);
//  - solver_threads_problem(n): "" when Settings::solver_threads may be n (1 to
//    kMaxSolverThreads), else what is wrong, naming settings.solver_threads.
constexpr int kMaxSolverThreads = 64;
std::string blas_description();
bool blas_thread_control();
int blas_threads();
std::string solver_threads_problem(int threads);
void use_blas_threads(int threads);

struct CholmodFactor;  // CHOLMOD workspace and factor (solver/solver_internal.h)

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
  std::vector<double> base_values;            // block terms only, copied each iteration
  Eigen::VectorXd base_rhs;
  // For each block pair slot: value index of entry (a, b) of the 6 x 6 coupling (row-major),
  // -1 when that entry is not stored (prescribed unknown, or upper triangle of a diagonal block).
  std::vector<std::array<int, 36>> slot_entries;
  std::vector<int> diagonal_slot;             // per block
  std::unordered_map<long long, int> pair_slot;
  std::vector<std::pair<int, int>> slots;     // block pair (lo, hi) of each slot
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  std::unique_ptr<CholmodFactor> cholmod;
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
};

// Builds the unknown numbering and the sparsity pattern from the free unknowns of every block
// and the block pairs of ctx.kin; sets ContactKinematics::pair_slot. With ctx.in_pattern
// non-empty (one flag per contact) only the pairs of flagged contacts enter the pattern, and
// the other contacts get pair_slot -1: they must stay open until the pattern is rebuilt.
// On the CHOLMOD path a pattern that only adds entries to the last one keeps the factor: the
// springs of the contacts whose pairs came in are applied as updates in the old ordering, and
// the analysis waits until a full factorisation is needed.
void build_system_pattern(const World& world, StepContext& ctx, SolverState& sys);

// Keeps the last pattern for this step when it still holds every flagged contact's block pair
// (the CHOLMOD path, after an analysis): flags every contact whose pair is in it, so that
// build_system_pattern finds the same pattern and the symbolic analysis is reused. Otherwise
// leaves the flags as they are, and the pattern is built afresh from them. ctx.in_pattern has
// one flag per contact of ctx.kin.
void keep_last_pattern(StepContext& ctx, const SolverState& sys);

// What a checkpoint keeps of the solver between steps, on the CHOLMOD path. A step reuses the
// last step's pattern and its symbolic analysis when they still hold every closed and closing
// pair (keep_last_pattern); the analysis fixes the fill ordering, hence the factor's last bits.
// A resumed run given the same pattern makes the same choices and stays bit-identical to an
// uninterrupted one; analysing afresh, it would not. Empty on the Eigen path (whose pattern is
// every candidate pair, rebuilt each step) and before the first step.
struct SolverMemory {
  bool analysed = false;         // SolverState::analysed on the CHOLMOD path
  bool analysis_covers = false;  // its symbolic analysis is of this pattern (not grown since)
  std::vector<long long> pairs;  // off-diagonal block pairs of the pattern, lo << 32 | hi, sorted
  // The last full factorisation, for the next step's state prediction (empty: none): the pairs
  // of the pattern it was analysed for (as `pairs`) and the values of K it factorised, in that
  // pattern's column-major lower-triangle order.
  std::vector<long long> factor_pairs;
  std::vector<double> factor_values;
};
SolverMemory solver_memory(const SolverState& sys);
// Rebuilds the memory's pattern over `world`'s blocks and free unknowns and, when the analysis
// covered it, analyses it again (the same pattern gives the same ordering and symbolic factor);
// with a factor, analyses the factor's pattern and factorises its values again (the same bits).
// `sys` must be fresh (no step yet). InputError when a pair names a block `world` does not have.
void restore_solver_memory(const World& world, const SolverMemory& memory, SolverState& sys);

// Whether this world's system goes to CHOLMOD, whose pattern World restricts to the pairs of
// closed and closing contacts through ctx.in_pattern (Eigen's LDL^T keeps every candidate pair,
// so small scenes stay bit-identical to earlier releases).
bool pattern_of_flagged_pairs(const World& world, const SolverState& sys);

// Adds a symmetric coupling between blocks i and j (i == j: diagonal block) into K and F:
// `kij` is the 6 x 6 block over all unknowns; terms on prescribed unknowns are moved to F
// using the known values ctx.prescribed_d. `slot` is the pair's slot.
void add_coupling(SolverState& sys, const StepContext& ctx, int slot, int i, int j, const Mat6& kij);
// Which half of a coupling to add: both, its entries of K only, or only what it moves to F.
// Adding the K half and the F half in two passes gives every value the same sums, in the same
// order, as one pass of Both.
enum class CouplingPart { Both, MatrixOnly, RhsOnly };
// add_coupling of the rank-one coupling k * ri * rj^T (a spring of stiffness k, N/m, between
// the scalar measures ri . D_i and rj . D_j), without forming the 6 x 6 matrix; the same sums.
void add_outer_coupling(SolverState& sys, const StepContext& ctx, int slot, int i, int j, double k, const Vec6& ri,
                        const Vec6& rj, CouplingPart part = CouplingPart::Both);
// Adds a load vector over the six unknowns of block i to F.
void add_load(SolverState& sys, int i, const Vec6& f);

// Writes the block terms (ctx.block_k, ctx.block_f) into sys.base_values / base_rhs.
void load_block_terms(const World& world, const StepContext& ctx, SolverState& sys);

// Factorises K (analysing the pattern only when it changed; on the CHOLMOD path updating the
// last factor instead when only contact springs changed) and solves for ctx.d. A zero,
// negative or round-off-level pivot (K not positive definite) is traced back to its block and
// unknown and reported as a SolverError naming them. Returns the relative residual
// ||K D - F|| / ||F||. Times go to ctx.report.times (the analysis counts as factorize).
double linear_solve(const World& world, StepContext& ctx, SolverState& sys);
// Solves K D = F for ctx.d again with the factor of the last linear_solve, after an
// assembly that changed only F (the friction settling of World::step, Settings::
// friction_settle_limit): a pair of triangular solves, no factorisation. Falls back to
// linear_solve when the assembly rewrote any entry of K. Returns the relative residual.
double linear_resolve(const World& world, StepContext& ctx, SolverState& sys);

// The state prediction (Settings::prediction_iterations, scene.h): on the CHOLMOD path, before
// the first solve of an attempt, that many preconditioned conjugate-gradient iterations on
// K D = F, the preconditioner being the last full factorisation (in a new step, the last
// step's, at its own states and geometry). Writes the trial displacement to ctx.d, from which
// World lets open_close pick the states the attempt's factorisation is made at. False (ctx.d
// untouched) when prediction is off or there is no factor of this numbering (the first step,
// after a switch of block model, on the LDL^T path), and in a packing that is not jammed: mean
// coordination 2 x closed contacts / blocks with free unknowns below
// kPredictionMinCoordination. In loose or falling grains the contact network changes from step
// to step, the last factor predicts poorly, and the prediction cost more than it saved
// (measured: bench_scaling's loose states, 493-20,034 grains, 10 -> 13 solves a step at 5,495).
// Its time counts as the solve stage. When the step's pattern is new (not analysed, not only
// grown), its symbolic analysis has been running on another thread, in a second CHOLMOD
// workspace, since build_system_pattern made the pattern (it needs only the pattern, which the
// assembly and the prediction leave as they are); the prediction takes it at its end, and the
// bits are those of an analysis at the factorisation (SolverState::analyses_ahead and
// analyses_beside_prediction count them; diagnostics.analysis_ahead = false analyses at the
// factorisation).
constexpr double kPredictionMinCoordination = 3;
bool predict_displacement(const World& world, StepContext& ctx, SolverState& sys);

}  // namespace dda
