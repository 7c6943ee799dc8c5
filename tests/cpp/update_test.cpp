// SPDX-License-Identifier: MIT
// The update stage (stage 6): each block's move over a step is Shi's first-order map, affine in
// the block, and a step whose map would turn a block inside out is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "dda/dda.h"
#include "dda/geometry.h"
#include "update.h"
#include "dda/verification_scenes.h"

using namespace dda;

namespace {
// The smallest signed area of any block (m^2), from its vertices.
double smallest_area(const World& w) {
  double least = INFINITY;
  for (int i = 0; i < w.blocks().count(); ++i) least = std::min(least, signed_area(w.blocks().vertices(i)));
  return least;
}
}  // namespace

// A very soft block (E = 1e4 Pa) under a plate pressing 1e5 N/m: equilibrium asks for a
// compressive strain of about 10, which one step of Shi's small-strain map can only reach by
// turning the block inside out. No step is accepted with a block of non-positive area: the
// steps are cut, and when even the smallest step would invert it the run stops with a
// SolverError naming block 1, the world left at its last good state.
TEST(Update, SoftBlockSqueezedIsNeverAcceptedInsideOut) {
  Scene s = scenes::compressed_block(1e5, 1e4);
  s.settings.time_step = s.settings.max_time_step = 1;
  World w(s);
  int steps = 0, inversion_cuts = 0;
  bool threw = false;
  try {
    for (; steps < 100; ++steps) {
      const StepReport r = w.step();
      for (StepCut c : r.cuts) inversion_cuts += c == StepCut::Inversion;
      ASSERT_GT(smallest_area(w), 0) << "step " << steps << " accepted a block of area " << w.blocks().area[1];
    }
  } catch (const SolverError& e) {
    threw = true;
    std::printf("[measured] %s\n", e.what());
    EXPECT_EQ(e.block(), 1);
    EXPECT_NE(std::string(e.what()).find("block 1"), std::string::npos) << e.what();
  }
  std::printf("[measured] soft block: %d steps accepted, %d inversion cuts, %s; area %.3e m^2 (smallest %.3e)\n", steps,
              inversion_cuts, threw ? "stopped" : "ran on", w.blocks().area[1], smallest_area(w));
  EXPECT_GT(smallest_area(w), 0);
  EXPECT_TRUE(threw || inversion_cuts > 0);
}

// With no cut left (max_step_cuts 0), the step that would invert the block is refused: a
// SolverError naming block 1, and the blocks stay where that step found them.
TEST(Update, InvertingStepWithNoCutLeftThrowsNamingTheBlock) {
  Scene s = scenes::compressed_block(1e5, 1e4);
  s.settings.time_step = s.settings.max_time_step = 1;
  s.settings.max_step_cuts = 0;
  World w(s);
  for (int k = 0; k < 100; ++k) {
    const std::vector<double> before = w.blocks().xy;
    const long step = w.step_count();
    try {
      w.step();
    } catch (const SolverError& e) {
      std::printf("[measured] %s\n", e.what());
      EXPECT_EQ(e.block(), 1);
      EXPECT_EQ(e.step(), step);
      EXPECT_NE(std::string(e.what()).find("block 1 would turn inside out"), std::string::npos) << e.what();
      EXPECT_EQ(w.blocks().xy, before);
      EXPECT_GT(smallest_area(w), 0);
      return;
    }
    ASSERT_GT(smallest_area(w), 0) << "step " << step << " accepted a block of area " << w.blocks().area[1];
  }
  ADD_FAILURE() << "no step would invert the block: the test does not reach its case";
}

TEST(Update, MapDeterminantIsTheAreaRatio) {
  Vec6 d;
  d << 0.1, -0.2, 0.3, -0.4, 0.2, 0.5;
  const std::vector<Vec2> square = rectangle(-0.5, -0.5, 0.5, 0.5);
  for (bool exact : {true, false}) {
    std::vector<Vec2> moved;
    for (const Vec2& x : square) moved.push_back(move_point(x, Vec2::Zero(), d, exact));
    EXPECT_NEAR(signed_area(moved), block_map_determinant(d, exact), 1e-15) << (exact ? "exact" : "linear");
  }
}
