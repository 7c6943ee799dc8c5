// Time-step control (stage 7): [N]'s growth rule and the hold by the open-close loop
// (Settings::time_step_hold_iterations).
#include <gtest/gtest.h>

#include "dda/biaxial.h"
#include "dda/errors.h"
#include "dda/scene_io.h"
#include "dda/time_step.h"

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
