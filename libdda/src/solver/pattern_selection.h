// SPDX-License-Identifier: MIT
// Which contacts' block pairs the step's matrix pattern holds (the pattern of closed pairs).
#pragma once
#include "linear_solve.h"
#include "../step_context.h"

namespace dda {

/// Marks in ctx.in_pattern the contacts whose block pair the system's pattern must hold and
/// builds that pattern (build_system_pattern). With the pattern of flagged pairs
/// (pattern_of_flagged_pairs): the closed contacts, and the open ones that their blocks' last
/// moves (the largest vertex move of each) would close if made again towards each other; a
/// contact that closes outside it grows the pattern within the step (the factor is kept and
/// updated), and the next step keeps the last pattern while it still holds every pair
/// (keep_last_pattern). Otherwise ctx.in_pattern stays empty: every contact's pair.
///   world: the step's World, after contact detection (ctx.kin holds each contact's gap0, m).
void select_system_pattern(const World& world, StepContext& ctx, SolverState& sys);

}  // namespace dda
