// SPDX-License-Identifier: MIT
// The solver's stages as the step calls them (stage 5, and the matrix that stages 3-4 fill):
// the pattern, the assembly into K, the solve, the prediction. The public part (the choice of
// factorisation, SolverState) is dda/solver.h, whose header comment describes the method.
#pragma once
#include "../step_context.h"
#include "dda/solver.h"

namespace dda {

// Stops the threaded BLAS's idle worker threads (OpenBLAS's pthread build spins them after it
// loads; blas_threads.cpp says why); nothing for another BLAS. Called by each new SolverState.
// Not thread-safe against BLAS calls running on other threads at that moment.
void release_idle_blas_threads();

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

// Finishes the tasks the solver started ahead (an analysis, a factor's copy) on the World's
// TaskSystem, before the World hands its tasks to another one; their results wait where they
// are for the factorisation that takes them, as if they had just been made.
void finish_solver_tasks(SolverState& sys);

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
// F[index] += value, recorded in sys.rhs_terms_next while sys.recording_rhs.
void add_rhs_value(SolverState& sys, int index, double value);

// Writes the block terms (ctx.block_k, ctx.block_f) into sys.base_values / base_rhs, and which
// blocks ctx.prescribed_d moves into sys.moved_blocks (the couplings' F halves read it).
void load_block_terms(const World& world, const StepContext& ctx, SolverState& sys);

// Factorises K (analysing the pattern only when it changed; on the CHOLMOD path updating the
// last factor instead when only contact springs changed) and solves for ctx.d. A zero,
// negative or round-off-level pivot (K not positive definite) is traced back to its block and
// unknown and reported as a SolverError naming them. Returns the relative residual
// ||K D - F|| / ||F|| (with `residual` = Residual::Deferred, NaN: the caller asks
// solve_residual later; the CHOLMOD path computes it anyway, to check an updated factor).
// Times go to ctx.report.times (the analysis counts as factorize).
enum class Residual { Computed, Deferred };
double linear_solve(const World& world, StepContext& ctx, SolverState& sys, Residual residual = Residual::Computed);
// Solves K D = F for ctx.d again with the factor of the last linear_solve, after an
// assembly that changed only F (the friction settling of World::step, Settings::
// friction_settle_limit): a pair of triangular solves, no factorisation. Falls back to
// linear_solve when the assembly rewrote any entry of K. Returns the relative residual.
double linear_resolve(const World& world, StepContext& ctx, SolverState& sys, Residual residual = Residual::Computed);
// ||K x - F|| / ||F|| of the last solve's x (sys.solution) with K and F as they are now (0 without
// unknowns): the last solve's relative residual while neither was reassembled since.
double solve_residual(SolverState& sys);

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
