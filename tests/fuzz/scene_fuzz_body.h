// SPDX-License-Identifier: MIT
// The body shared by the libFuzzer target (scene_fuzz.cpp) and the regression replay test
// (tests/cpp/scene_fuzz_regressions_test.cpp): any input must either build a World that
// survives a few steps or be refused with an InputError (or fail a step with a SolverError).
// Anything else (a crash, a sanitizer report, another exception) is a bug.
#pragma once
#include <algorithm>
#include <string>

#include "dda/errors.h"
#include "dda/scene_io.h"
#include "dda/world.h"

inline void fuzz_scene_input(const std::string& text) {
  try {
    dda::Scene scene = dda::scene_from_json(text);
    if (scene.blocks.size() > 64) return;  // keep each input cheap
    for (const auto& b : scene.blocks)
      if (b.vertices.size() > 64) return;
    scene.settings.max_step_cuts = std::min(scene.settings.max_step_cuts, 3);
    scene.settings.open_close_limit = std::min(scene.settings.open_close_limit, 8);
    scene.settings.open_close_wave_limit = std::min(scene.settings.open_close_wave_limit, 16);
    dda::World world(scene);
    for (int k = 0; k < 3; ++k) world.step();
  } catch (const dda::InputError&) {
  } catch (const dda::SolverError&) {
  }
}
