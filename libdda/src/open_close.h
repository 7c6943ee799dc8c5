// SPDX-License-Identifier: MIT
// Stage 6: contact states from the trial solution (Shi's open-close iteration, [N] df22).
// With w0 the half model extent, s0 and f0 the tolerances of Settings:
//   open    -> closed  when gap < -s0 w0: locked if |shear| <= tan(phi) |gap|, else sliding,
//                      with no friction force until the spring has given a normal force
//   closed  -> open    when gap >  f0 w0 (+ t L_c / pn while bonded)
//   locked  -> sliding when ks |shear| > (N tan(phi) + c L_c)(1 + 1e-9)   (Mohr-Coulomb, eq. 4)
//   sliding -> locked  when the trial shear increment reverses the slip direction
// (shear below 1e-15 w0 counts as round-off)
// with N = pn * penetration. Convergence means no contact changed state (or slip direction).
// A contact that flips more than twice in one loop is held: sliding if it was closed either
// way (it sits on the Coulomb limit), closed if it cycles between open and closed.
#pragma once
#include "step_context.h"

namespace dda {

// Updates trial gaps and shears in ctx.kin from ctx.d, moves the states (and slip signs) of
// `contacts` (parallel to ctx.kin), and returns how many contacts changed. `settings` gives
// the tolerances s0 and f0, w0 (m) the length they scale.
int open_close(const Settings& settings, double w0, std::vector<Contact>& contacts, StepContext& ctx);

// Resets the states and slip signs of `contacts` to ctx's start-of-step ones (before a redo).
void restore_start_states(std::vector<Contact>& contacts, StepContext& ctx);

}  // namespace dda
