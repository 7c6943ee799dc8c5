// SPDX-License-Identifier: MIT
// One attempt's open-close loop of World::step (Shi's df22 iteration, open_close.h): assemble
// the contact terms, solve, move the contact states from the trial solution, until no contact
// changes state; then the friction settling (friction_settle.h, Settings::
// friction_settle_limit) on the same factor. The first iteration of an attempt may start from
// the predicted states (linear_solve.h, predict_displacement). A contact that closes outside
// the matrix pattern grows it within the loop.
// Limits: Settings::open_close_limit iterations, past which the loop goes on while at most
// max(8, contacts / 500) contacts change an iteration, up to World::open_close_wave_limit();
// on the attempt `at_floor` (no smaller dt to cut to) up to 4 x the wave limit.
#pragma once
#include "solver/linear_solve.h"
#include "step_context.h"

namespace dda {

// Runs the loop of attempt `attempt` (0-based, for the trace) at ctx.dt and ctx.penalty, with
// the block terms already in `solver`. Moves the states of `contacts`, which are `world`'s own
// (World::step hands over its state's): the solves read them through `world`, which the loop
// only reads. Writes ctx.report's iteration counts, friction figures and times. Returns true
// when no contact changed state in the last solve; false when a limit ended it first (the
// caller cuts dt, or accepts the step as unconverged at the floor).
bool open_close_loop(const World& world, std::vector<Contact>& contacts, StepContext& ctx, SolverState& solver,
                     int attempt, bool at_floor);

}  // namespace dda
