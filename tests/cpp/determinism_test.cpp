// SPDX-License-Identifier: MIT
// 7. Determinism: a fixed 100-particle scene hashed after 200 steps gives the same hash.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "dda/dda.h"
#include "dda/verification_scenes.h"

using namespace dda;

namespace {
std::uint64_t run_and_hash(double* seconds_per_step) {
  World world(scenes::granular_box(10, 10));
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
  // Pinned across builds and machines (x86-64, -ffp-contract=off, the Eigen path of a small
  // scene): a change of the physics or of the arithmetic's order changes it, and the commit that
  // changes it says why.
  EXPECT_EQ(a, 0x8ede7c5912ab9c67ULL);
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
