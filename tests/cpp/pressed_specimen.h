// SPDX-License-Identifier: MIT
// A specimen pressed by its plates for a few steps, shared by the solver's tests: the state
// of a consolidation, with contacts closed, from which they take one step apart.
#pragma once
#include "dda/biaxial.h"

namespace dda::test_support {

// Holds the top plate's u0 and r0 and loads the three plates with 200 kPa for `steps` steps.
inline void press_plates(BiaxialTest& test, int steps = 5) {
  World& world = test.world();
  world.set_prescribed(test.top_plate(), 1 << kU0 | 1 << kR0, Vec6::Zero());
  for (int k = 0; k < steps; ++k) {
    world.set_point_load(0, Vec2(0, -200e3 * test.width()));
    world.set_point_load(1, Vec2(200e3 * test.height(), 0));
    world.set_point_load(2, Vec2(-200e3 * test.height(), 0));
    world.step();
  }
}

}  // namespace dda::test_support
