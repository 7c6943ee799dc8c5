// SPDX-License-Identifier: MIT
// The block Cholesky path (solver/block_cholesky.h) on systems that mix deformable blocks
// (six unknowns), rigid ones (three) and plates with prescribed directions, whose prescribed
// unknowns the factor pads with the identity: the answer against a dense solve of the same
// matrix, the bits of a repeated and of a reused analysis, and the symbolic factor's fill.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>

#include "solver/block_cholesky.h"
#include "stage_fixtures.h"

using namespace dda;

namespace {

// A row of unit squares: block 0 fixed, every third one rigid, every fifth one a plate free in y
// only (u0 and r0 prescribed), the others deformable; static mode (the inertia term keeps K
// positive definite).
Scene mixed_row(int count) {
  Scene s;
  for (int i = 0; i < count; ++i) {
    BlockSpec b{{{1.0 * i, 0}, {1.0 * i + 1, 0}, {1.0 * i + 1, 1}, {1.0 * i, 1}}};
    if (i == 0) b.model = BlockModel::Fixed;
    else if (i % 5 == 0) {
      b.model = BlockModel::Rigid;
      b.prescribed_dofs = 1u << 0 | 1u << 2;
    } else if (i % 3 == 0) b.model = BlockModel::Rigid;
    s.add_block(b);
  }
  s.settings.mode = AnalysisMode::Static;
  s.settings.gravity = Vec2(0, -9.81);
  return s;
}

// Random springs (stage_fixtures.h) between blocks (i, i + 1), (i, i + 4) and (i, i + 7): a
// graph whose elimination fills.
struct Springs : RandomSprings {
  static std::vector<std::pair<int, int>> gaps(int n) {
    std::vector<std::pair<int, int>> pairs;
    for (int gap : {1, 4, 7})
      for (int i = 0; i + gap < n; ++i) pairs.emplace_back(i, i + gap);
    return pairs;
  }
  explicit Springs(const World& world) : RandomSprings(world, gaps(world.blocks().count())) {}
};

// Solves the springs' system of `seed` on the block path; x over the free unknowns.
Eigen::VectorXd solve(const World& world, unsigned seed, SolverState& sys, Springs& springs) {
  build_system_pattern(world, springs.ctx, sys);
  springs.assemble(world, sys, seed);
  linear_solve(world, springs.ctx, sys);
  return unknowns_of(sys, springs.ctx);
}

}  // namespace

TEST(BlockCholesky, MixedBlocksAgreeWithADenseSolve) {
  World world(mixed_row(45));
  Springs springs(world);
  SolverState sys(LinearSolverKind::BlockCholesky);
  const Eigen::VectorXd x = solve(world, 5u, sys, springs);
  ASSERT_EQ(sys.active, LinearSolverKind::BlockCholesky);
  const Eigen::MatrixXd K = Eigen::MatrixXd(SolverState::SparseMatrix(sys.K.selfadjointView<Eigen::Lower>()));
  const Eigen::VectorXd exact = K.ldlt().solve(sys.F);
  const double residual = (K * x - sys.F).norm() / sys.F.norm(), error = (x - exact).norm() / exact.norm();
  std::printf("[measured] %d unknowns over %d blocks: residual %.2e, |x - dense| / |x| = %.2e\n", sys.unknowns,
              sys.blocks->nodes, residual, error);
  // 44 free blocks: 12 rigid (3 unknowns), 8 plates (1), 24 deformable (6).
  EXPECT_EQ(sys.blocks->nodes, 44);
  EXPECT_EQ(sys.unknowns, 12 * 3 + 8 * 1 + 24 * 6);
  EXPECT_LT(residual, 1e-12);
  EXPECT_LT(error, 1e-10);
}

TEST(BlockCholesky, TheSameSystemGivesTheSameBitsAndAReusedAnalysisTheFreshOnes) {
  World world(mixed_row(45));
  Springs a(world), b(world);
  SolverState first(LinearSolverKind::BlockCholesky), again(LinearSolverKind::BlockCholesky);
  solve(world, 1u, first, a);
  const Eigen::VectorXd reused = solve(world, 2u, first, a);  // the same pattern: kept analysis
  EXPECT_TRUE(a.ctx.report.pattern_reused);
  EXPECT_EQ(first.analyses, 1);
  EXPECT_EQ(first.factorizations, 2);
  const Eigen::VectorXd fresh = solve(world, 2u, again, b);
  EXPECT_EQ(reused, fresh);
}

TEST(BlockCholesky, SymbolicFactorHoldsEveryEntryOfKAndItsFill) {
  // Entry (r, c) of L's pattern at the block level must cover K's pairs and the fill that the
  // elimination adds: checked against the dense factor of the permuted block graph.
  World world(mixed_row(45));
  Springs springs(world);
  SolverState sys(LinearSolverKind::BlockCholesky);
  solve(world, 3u, sys, springs);
  const BlockFactor& f = *sys.blocks;
  const int n = f.nodes;
  Eigen::MatrixXi filled = Eigen::MatrixXi::Zero(n, n);
  for (auto [a, b] : springs.pairs) {
    const int u = f.node_of_block[a], v = f.node_of_block[b];
    if (u >= 0 && v >= 0) filled(std::max(u, v), std::min(u, v)) = 1;
  }
  for (int k = 0; k < n; ++k)  // the elimination: column k's rows pair up below it
    for (int r = k + 1; r < n; ++r)
      for (int s = r + 1; s < n; ++s)
        if (filled(r, k) && filled(s, k)) filled(s, r) = 1;
  Eigen::MatrixXi stored = Eigen::MatrixXi::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int q = f.column_begin[j]; q < f.column_begin[j + 1]; ++q) stored(f.rows[q], j) = 1;
  std::printf("[measured] %d blocks below the diagonal, %d pairs, nnz(L) %.0f\n", static_cast<int>(f.rows.size()),
              static_cast<int>(springs.pairs.size()), f.scalar_entries);
  EXPECT_EQ(stored, filled);
}
