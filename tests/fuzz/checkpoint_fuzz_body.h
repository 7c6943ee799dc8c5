// SPDX-License-Identifier: MIT
// The body shared by the checkpoint fuzz target (checkpoint_fuzz.cpp) and its regression
// replay (tests/cpp/reader_fuzz_regressions_test.cpp): any bytes given to the World and
// the BiaxialTest checkpoint readers must either restore a state that survives a step or be
// refused with an InputError (or fail the step with a SolverError). Anything else is a bug.
#pragma once
#include <sstream>
#include <string>

#include "dda/biaxial.h"
#include "dda/checkpoint.h"
#include "dda/errors.h"
#include "dda/world.h"

inline void fuzz_checkpoint_input(const std::string& bytes) {
  try {
    std::istringstream in(bytes);
    dda::World w = dda::load_checkpoint(in);
    if (w.blocks().count() <= 64) w.step();
  } catch (const dda::InputError&) {
  } catch (const dda::SolverError&) {
  }
  try {
    std::istringstream in(bytes);
    std::string extra;
    dda::BiaxialTest t = dda::BiaxialTest::load_checkpoint(in, &extra);
    (void)t.particles();
  } catch (const dda::InputError&) {
  } catch (const dda::SolverError&) {
  }
}
