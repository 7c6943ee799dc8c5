// SPDX-License-Identifier: MIT
// The small-system path (LinearSolverKind::BlockCholesky): K factorised by its blocks. Every
// block's unknowns are numbered together (solver/pattern.cpp), so K is a sparse matrix of 6 x 6
// couplings between blocks; a block with prescribed unknowns fills their rows and columns with
// the identity (zero right-hand side, zero couplings), which leaves the free unknowns'
// arithmetic exactly as without them (x + 0 and 0 * y are exact). The fill-reducing ordering
// (AMD) and the symbolic factor are computed on the block graph once per pattern; the numeric
// factor is a left-looking block L D L^T (Cholesky without square roots) with fixed-size 6 x 6
// kernels, whose sums run in a fixed order (the same bits on every run).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "dda/solver.h"
#include "dda/world.h"

namespace dda {

struct BlockFactor {
  using Block = Eigen::Matrix<double, 6, 6>;
  using Vector = Eigen::Matrix<double, 6, 1>;

  // Symbolic, of one pattern (analyse_blocks). Nodes are the blocks with free unknowns, in
  // elimination order.
  int nodes = 0;
  std::vector<int> block_of_node;  // world block of each node
  std::vector<int> node_of_block;  // node of each world block, -1 without free unknowns
  // Column j of L below the diagonal: row nodes rows[column_begin[j] .. column_begin[j + 1]),
  // increasing, and their blocks off[same range].
  std::vector<int> column_begin, rows;
  // Row j of L left of the diagonal: the columns k < j with a block L(j, k), increasing
  // (row_columns[row_begin[j] .. row_begin[j + 1])), and the index of each block in `off`.
  std::vector<int> row_begin, row_columns, row_blocks;
  // Where each scalar of the stored blocks comes from in K's values (-1: not in K), diagonal
  // blocks first (36 per node, column-major), then the off-diagonal ones (36 each).
  std::vector<int> source;
  // Per node: which of its six unknowns are free (bit a), and K(a, a) of each for the pivot check.
  std::vector<unsigned char> free_mask;
  std::vector<double> stored_diagonal;

  // Numeric, K = L D L^T: the diagonal blocks L(j, j) (unit lower triangular: the strict lower
  // triangle holds them), the off-diagonal blocks, and D (6 per node; 1 at a prescribed unknown).
  std::vector<Block> diagonal, off;
  std::vector<double> pivots;
  std::vector<int> position;       // scratch, per node: the block of column j at row node r
  std::vector<char> changed;       // scratch, per node: the column is redone (partial refactorisation)
  std::vector<Vector> rhs;         // scratch of the solve, per node
  double scalar_entries = 0;       // entries of L over the free unknowns (nnz(L))
};

namespace solver_detail {

// The block ordering and symbolic factor of sys's pattern (sys.slots, sys.slot_entries) into f.
void analyse_blocks(const World& world, const SolverState& sys, BlockFactor& f);
// Factorises K's current values; a pivot that does not hold (pivots.cpp) is reported as the
// SolverError naming its block and unknown. When K differs from the last factor's only in the
// slots of sys.slots_since_factor (sys.k_matches_factor), only the columns they reach, and their
// ancestors in the elimination tree, are redone: the same bits as a full factorisation.
void factor_blocks(const World& world, SolverState& sys);
// x = K^-1 F with the current block factor (x over the free unknowns; resized to them).
void solve_blocks(SolverState& sys, Eigen::VectorXd& x);

}  // namespace solver_detail
}  // namespace dda
