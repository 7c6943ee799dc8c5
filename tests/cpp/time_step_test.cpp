// SPDX-License-Identifier: MIT
// Time-step control (stage 7): [N]'s growth rule and the hold by the open-close loop
// (Settings::time_step_hold_iterations).
#include <gtest/gtest.h>

#include <algorithm>

#include "dda/biaxial.h"
#include "dda/errors.h"
#include "dda/scene_io.h"
#include "dda/geometry.h"
#include "time_step.h"
#include "dda/verification_scenes.h"

using namespace dda;

TEST(NextTimeStep, GrowsAtMostOneThirdAndShrinksToHoldG2) {
  Settings s;
  s.max_time_step = 1;
  s.max_displacement_ratio = 0.01;
  EXPECT_DOUBLE_EQ(next_time_step(s, 1e-3, 1e-4), 1.3e-3);                       // sqrt(100) > 1.3
  EXPECT_DOUBLE_EQ(next_time_step(s, 1e-3, 0.04), 1e-3 * std::sqrt(0.01 / 0.04));  // ratio 4 g2: x 0.5
  EXPECT_DOUBLE_EQ(next_time_step(s, 0.9, 1e-4), 1.0);                             // max_time_step
  // Off (the default): the open-close count and cuts do not matter.
  EXPECT_DOUBLE_EQ(next_time_step(s, 1e-3, 1e-4, 40, 3), 1.3e-3);
}

TEST(NextTimeStep, HoldKeepsDtAfterManyIterationsOrACut) {
  Settings s;
  s.max_time_step = 1;
  s.max_displacement_ratio = 0.01;
  s.time_step_hold_iterations = 6;
  EXPECT_DOUBLE_EQ(next_time_step(s, 1e-3, 1e-4, 6, 1), 1.3e-3);  // within the count: grows
  EXPECT_DOUBLE_EQ(next_time_step(s, 1e-3, 1e-4, 7, 1), 1e-3);     // one more: held
  EXPECT_DOUBLE_EQ(next_time_step(s, 1e-3, 1e-4, 2, 2), 1e-3);     // a cut step: held
  // The hold never stops a shrink that g2 asks for.
  EXPECT_DOUBLE_EQ(next_time_step(s, 1e-3, 0.04, 7, 1), 1e-3 * std::sqrt(0.01 / 0.04));
}

TEST(NextTimeStep, FixedStepGrowsBackToItsSetValue) {
  Settings s;
  s.adapt_time_step = false;
  s.time_step = 1e-3;
  s.max_time_step = 2e-3;
  EXPECT_DOUBLE_EQ(next_time_step(s, 1e-3, 0.5), 1e-3);          // at its value: stays, whatever the ratio
  EXPECT_DOUBLE_EQ(next_time_step(s, 3e-4, 1e-4), 3e-4 * 1.3);   // after a cut: x 1.3
  EXPECT_DOUBLE_EQ(next_time_step(s, 9e-4, 1e-4), 1e-3);         // never past it
  EXPECT_DOUBLE_EQ(next_time_step(s, 3e-4, 1e-4, 2, 1, 5e-4), 3e-4 * 1.3);  // a value from set_time_step
  EXPECT_DOUBLE_EQ(next_time_step(s, 4e-4, 1e-4, 2, 1, 5e-4), 5e-4);
  s.time_step_hold_iterations = 6;
  EXPECT_DOUBLE_EQ(next_time_step(s, 3e-4, 1e-4, 2, 2), 3e-4);   // held after a cut step, as the adaptive growth
  EXPECT_DOUBLE_EQ(next_time_step(s, 3e-4, 1e-4, 2, 1), 3e-4 * 1.3);
}

TEST(TimeStepHold, SettingIsValidatedAndKeptInTheSceneFile) {
  BiaxialConfig c;
  c.settings.time_step_hold_iterations = 5;
  const Scene scene = biaxial_scene(c);
  EXPECT_EQ(scene_from_json(scene_to_json(scene)).settings.time_step_hold_iterations, 5);
  World w(scene);
  EXPECT_EQ(w.settings().time_step_hold_iterations, 5);
  w.set_time_step_hold(0);
  EXPECT_EQ(w.settings().time_step_hold_iterations, 0);
  try {
    w.set_time_step_hold(-1);
    FAIL() << "a negative hold was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("time_step_hold_iterations"), std::string::npos) << e.what();
  }
  Scene bad = scene;
  bad.settings.time_step_hold_iterations = -2;
  EXPECT_THROW(World{bad}, InputError);
}

// The paper's specimen in its first consolidation steps: after every step that took more than
// `hold` open-close iterations or was cut, the next dt is no larger than the step's; without the
// hold such steps are followed by growth (so the test sees the setting act).
TEST(TimeStepHold, WorldHoldsDtAfterAHardStep) {
  auto run = [](int hold, int* hard_steps, int* grown_after_hard) {
    BiaxialConfig c;
    c.settings.time_step_hold_iterations = hold;
    BiaxialTest test(c);
    World& w = test.world();
    *hard_steps = *grown_after_hard = 0;
    for (int k = 0; k < 150; ++k) {
      test.set_servo_loads(c.consolidation_stress);
      const StepReport r = w.step();
      const bool hard = r.open_close_iterations > 2 || r.attempts > 1;
      if (!hard) continue;
      ++*hard_steps;
      if (w.time_step() > r.dt) ++*grown_after_hard;
    }
  };
  int hard_off = 0, grown_off = 0, hard_on = 0, grown_on = 0;
  run(0, &hard_off, &grown_off);
  run(2, &hard_on, &grown_on);
  std::printf("without the hold: %d of %d steps past 2 iterations or cut were followed by growth; with it: %d of %d\n",
              grown_off, hard_off, grown_on, hard_on);
  EXPECT_GT(grown_off, 0);
  EXPECT_GT(hard_on, 0);
  EXPECT_EQ(grown_on, 0);
}

// A fixed time step (adapt_time_step off) is cut like any other when the open-close loop does
// not settle, and comes back: it grows x 1.3 a step (the adaptive rule's largest growth) to its
// set value, so that one cut (x 0.3) is undone within 5 steps. The grains falling into a box
// have their steps cut at impacts; before, dt stayed at its first cut's value for good. The
// time covered is the sum of the steps' dt.
TEST(FixedTimeStep, ReturnsToItsSetValueAfterACut) {
  Scene s = scenes::granular_box(6, 6);
  s.settings.adapt_time_step = false;
  s.settings.time_step = s.settings.max_time_step = 1e-3;
  World w(s);
  const double set = w.time_step();
  std::vector<double> dt;
  std::vector<int> cuts;
  double covered = 0;
  long solves = 0;
  for (int k = 0; k < 250; ++k) {
    const StepReport r = w.step();
    covered += r.dt;
    solves += r.total_iterations;
    dt.push_back(r.dt);
    if (r.attempts > 1) cuts.push_back(k);
  }
  std::printf("[measured] fixed dt %g s: %zu steps cut, the last at step %d; dt now %g s; %zu steps covered %.6g s\n", set,
              cuts.size(), cuts.empty() ? -1 : cuts.back(), w.time_step(), dt.size(), w.time());
  ASSERT_GT(cuts.size(), 0u) << "no cut: the test does not reach its case";
  EXPECT_EQ(dt[0], set);
  // A step done in one attempt takes the dt the rule gave it: the last step's x 1.3, at most the
  // set value.
  int reduced = 0;
  for (size_t k = 1; k < dt.size(); ++k) {
    if (dt[k] < set) ++reduced;
    if (std::find(cuts.begin(), cuts.end(), static_cast<int>(k)) == cuts.end())
      EXPECT_EQ(dt[k], std::min(set, dt[k - 1] * 1.3)) << "step " << k;
  }
  std::printf("[measured] %d of %zu steps below the set dt; %ld open-close iterations in all\n", reduced, dt.size(), solves);
  EXPECT_NEAR(w.time(), covered, 1e-12 * covered);
}

// Two blocks flying at each other, each moving 0.8 d0 a step across a gap of 1.2 d0: no contact
// is found at the start of the step (gaps beyond d0 are not searched), and one step would take
// them 0.4 d0 into each other. The step is cut (adaptive dt), so that they meet through
// contacts and never overlap beyond d9; with a fixed dt the step is refused naming the pair.
TEST(UnseenContact, BlocksClosingAGapBeyondTheSearchDistanceAreCut) {
  auto scene = [](bool adapt) {
    Scene s;
    s.materials[0].density = 2000;
    const double d0 = 2.5 * 0.01 * 1.0;  // Shi's d0 = 2.5 g2 w0, w0 = 1 m (half of the 2.03 m box, nearly)
    const double gap = 1.2 * d0, move = 0.8 * d0, dt = 1e-3;
    for (int k = 0; k < 2; ++k) {
      const double x0 = k == 0 ? 0.0 : 1 + gap;
      BlockSpec b{rectangle(x0, 0, x0 + 1, 1)};
      b.model = BlockModel::Rigid;
      b.initial_velocity[kU0] = (k == 0 ? 1 : -1) * move / dt;
      s.add_block(b);
    }
    s.settings.mode = AnalysisMode::Dynamic;
    s.settings.time_step = s.settings.max_time_step = dt;
    s.settings.adapt_time_step = adapt;
    return s;
  };
  World w(scene(true));
  ASSERT_GT(w.blocks().vertex(1, 0).x() - w.blocks().vertex(0, 1).x(), w.search_distance());
  int cuts = 0;
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    const StepReport r = w.step();
    for (StepCut c : r.cuts) cuts += c == StepCut::DisplacementRatio;
    const PolygonOverlap o = polygon_overlap(w.blocks().vertices(0), w.blocks().vertices(1));
    worst = std::max(worst, o.perimeter > 0 ? 2 * o.area / o.perimeter : 0.0);
  }
  std::printf("[measured] blocks closing 1.6 d0 a step across 1.2 d0: %d cuts, worst overlap width %.3e m (d9 %.3e m)\n",
              cuts, worst, w.penetration_limit());
  EXPECT_GT(cuts, 0);
  EXPECT_LE(worst, w.penetration_limit());
  World fixed(scene(false));
  try {
    fixed.step();
    ADD_FAILURE() << "the step through each other was accepted";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("blocks 0 and 1 came within reach unseen"), std::string::npos) << e.what();
  }
}
