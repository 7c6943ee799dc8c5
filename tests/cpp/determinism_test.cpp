// SPDX-License-Identifier: MIT
// 7. Determinism: fixed scenes hashed after a fixed number of steps give the same, pinned, hashes.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "dda/dda.h"
#include "dda/solver.h"
#include "dda/verification_scenes.h"

using namespace dda;

namespace {
std::uint64_t run_and_hash(double* seconds_per_step, LinearSolverKind solver = LinearSolverKind::Auto) {
  Scene scene = scenes::granular_box(10, 10);
  scene.settings.linear_solver = solver;
  World world(scene);
  const auto t0 = std::chrono::steady_clock::now();
  world.run(200);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (seconds_per_step) *seconds_per_step = s / 200;
  return world.state_hash();
}
}  // namespace

TEST(Determinism, SameSceneSameHash) {
  double per_step = 0;
  const std::uint64_t a = run_and_hash(&per_step);
  const std::uint64_t b = run_and_hash(nullptr);
  std::printf("[measured] granular_box 100 particles: hash %016llx, %.3f ms per step\n",
              static_cast<unsigned long long>(a), 1e3 * per_step);
  EXPECT_EQ(a, b);
  // Pinned across builds and machines (x86-64, -ffp-contract=off, the block Cholesky path of a
  // small scene): a change of the physics or of the arithmetic's order changes it, and the commit
  // that changes it says why.
  EXPECT_EQ(a, 0x9e776a16f4a0c783ULL);
  // Eigen's LDL^T, forced: the engine's original path keeps its bits (its pin from before the
  // block Cholesky became the default).
  EXPECT_EQ(run_and_hash(nullptr, LinearSolverKind::EigenLdlt), 0x8ede7c5912ab9c67ULL);
}

TEST(Determinism, ParticlesActuallyMoveAndTouch) {
  World world(scenes::granular_box(10, 10));
  const std::uint64_t h0 = world.state_hash();
  world.run(200);
  EXPECT_NE(world.state_hash(), h0);
  int closed = 0;
  for (const Contact& c : world.contacts()) closed += c.state != ContactState::Open;
  EXPECT_GE(closed, 10);  // the grains have landed on the floor and on each other
}

// More pinned states, one per path of the engine: the incline (two blocks, sliding friction,
// dynamic mode; by the block Cholesky and by Eigen's LDL^T) and a 500-grain box, whose 3,000 unknowns take the CHOLMOD path (its analysis
// ahead on a second thread, low-rank updates, the engine's supernodal kernel where the factor
// is supernodal). A deliberate change of the bits updates these pins in the same commit, with
// the reason.
TEST(Determinism, PinnedStatesOfTheInclineAndOfA500GrainBox) {
  World incline(scenes::incline(30, 20, AnalysisMode::Dynamic));
  incline.run(500);
  World box(scenes::granular_box(20, 25));
  box.run(300);
  int closed = 0;
  for (const Contact& c : box.contacts()) closed += c.state != ContactState::Open;
  std::printf("[measured] incline after 500 steps: hash %016llx; 500-grain box after 300 steps (%d unknowns, "
              "%ld factorisations, %ld updates, %d closed contacts): hash %016llx\n",
              static_cast<unsigned long long>(incline.state_hash()), box.solver_state().unknowns,
              box.solver_state().factorizations, box.solver_state().updates, closed,
              static_cast<unsigned long long>(box.state_hash()));
  EXPECT_GT(box.solver_state().unknowns, 1000);  // (the CHOLMOD path from 1,000 unknowns up)
  EXPECT_GE(closed, 100);                         // the grains have landed
  EXPECT_EQ(incline.state_hash(), 0xbf1ecfafcb2739adULL);
  EXPECT_EQ(box.state_hash(), 0x97ed55dcbd7e29e0ULL);
  Scene by_ldlt = scenes::incline(30, 20, AnalysisMode::Dynamic);
  by_ldlt.settings.linear_solver = LinearSolverKind::EigenLdlt;
  World incline_ldlt(by_ldlt);
  incline_ldlt.run(500);
  EXPECT_EQ(incline_ldlt.state_hash(), 0xd231e00b23af1960ULL);  // Eigen's LDL^T: its bits from before
}
