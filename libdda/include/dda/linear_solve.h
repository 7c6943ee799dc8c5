// Stage 5 (and the matrix that stages 3-4 fill): the global system K D = F over the free
// unknowns only. Prescribed unknowns are eliminated (their known values move to the right-hand
// side), so fixed blocks and the constrained directions of plates never enter the matrix.
// K is stored as its lower triangle (column-major); Eigen's SimplicialLDLT with AMD ordering
// factorises it, and the symbolic analysis is reused while the sparsity pattern is unchanged.
#pragma once
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <array>
#include <unordered_map>

#include "dda/step_context.h"

namespace dda {

struct SolverState {
  using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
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
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  std::vector<int> last_outer, last_inner;    // pattern of the last analysed matrix
  bool analysed = false;
};

// Builds the unknown numbering and the sparsity pattern from the free unknowns of every block
// and the block pairs of ctx.kin; sets ContactKinematics::pair_slot.
void build_system_pattern(const World& world, StepContext& ctx, SolverState& sys);

// Adds a symmetric coupling between blocks i and j (i == j: diagonal block) into K and F:
// `kij` is the 6 x 6 block over all unknowns; terms on prescribed unknowns are moved to F
// using the known values ctx.prescribed_d. `slot` is the pair's slot.
void add_coupling(SolverState& sys, const StepContext& ctx, int slot, int i, int j, const Mat6& kij);
// Adds a load vector over the six unknowns of block i to F.
void add_load(SolverState& sys, int i, const Vec6& f);

// Writes the block terms (ctx.block_k, ctx.block_f) into sys.base_values / base_rhs.
void load_block_terms(const World& world, const StepContext& ctx, SolverState& sys);

// Factorises K (analysing the pattern only when it changed) and solves for ctx.d. In pure
// static mode a zero pivot is traced back to its block and reported as a SolverError naming
// it. Returns the relative residual ||K D - F|| / ||F||. Times go to ctx.report.times.
double linear_solve(const World& world, StepContext& ctx, SolverState& sys);

}  // namespace dda
