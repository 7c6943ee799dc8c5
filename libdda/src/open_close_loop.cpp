// SPDX-License-Identifier: MIT
#include "open_close_loop.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include "assemble_contact.h"
#include "solver/linear_solve.h"
#include "open_close.h"
#include "friction_settle.h"
#include "stage_timer.h"

namespace dda {

namespace {
// On the last attempt of a step the open-close loop may run to this many times
// open_close_wave_limit (Settings, scene.h).
constexpr int kFloorIterationFactor = 4;
// A sliding contact's direction in the trace: "+" or "-" (empty when not sliding).
const char* slip_mark(int slip_sign) { return slip_sign > 0 ? "+" : slip_sign < 0 ? "-" : ""; }

// The largest change of a sliding contact's normal force in the last solve, over the largest
// normal force (Settings::friction_settle_tolerance); 0 when no contact is closed.
double friction_change(const StepContext& ctx) {
  return ctx.largest_normal_force > 0 ? ctx.sliding_normal_change / ctx.largest_normal_force : 0;
}
}  // namespace

bool open_close_loop(const World& world, std::vector<Contact>& contacts, StepContext& ctx, SolverState& solver,
                     int attempt, bool at_floor) {
  const Settings& s = world.settings();
  const double w0 = world.w0();
  auto t0 = StageClock::now();
bool converged = false;
int it = 0;
int friction_solves = 0;  // this attempt's, within Settings::friction_settle_limit
FrictionSettling settling;
std::vector<std::pair<ContactState, int>> previous;  // (state, slip sign) per contact, for the trace
if (s.diagnostics.trace_open_close)
  for (const Contact& c : contacts) previous.emplace_back(c.state, c.slip_sign);
// A few changes per iteration past the limit: a wave still running through the packing.
const int wave_changes = std::max<int>(8, static_cast<int>(contacts.size()) / 500);
for (;;) {
  t0 = StageClock::now();
  assemble_contact(world, ctx, solver);
  ctx.report.times.assemble_contact += seconds_since(t0);
  if (it == 0 && predict_displacement(world, ctx, solver)) {
    // The predicted states replace the starting ones (linear_solve.h); the prediction is
    // not an iteration: flips and the iteration count start afresh. A contact it would
    // close outside the pattern stays open: the last step's factor is a poor guide where
    // the packing is loose, and such closings would grow the pattern for nothing (measured
    // on falling grains: a factorisation of 20x the flops). The exact solves close it if it
    // closes.
    t0 = StageClock::now();
    int predicted = open_close(s, w0, contacts, ctx);
    for (size_t c = 0; c < ctx.in_pattern.size(); ++c)
      if (!ctx.in_pattern[c] && contacts[c].state != ContactState::Open) {
        contacts[c].state = ContactState::Open;
        contacts[c].slip_sign = 0;
        ctx.kin[c].normal_force_prev = 0;
        --predicted;
      }
    ctx.report.predicted_changes += predicted;
    ctx.flips.assign(contacts.size(), 0);
    ctx.report.times.open_close += seconds_since(t0);
    if (s.diagnostics.trace_open_close) {
      std::fprintf(stderr, "step %ld attempt %d prediction: %d changes\n", world.step_count(), attempt, predicted);
      for (size_t c = 0; c < contacts.size(); ++c) previous[c] = {contacts[c].state, contacts[c].slip_sign};
    }
    t0 = StageClock::now();
    assemble_contact(world, ctx, solver);
    ctx.report.times.assemble_contact += seconds_since(t0);
  }
  linear_solve(world, ctx, solver, Residual::Deferred);
  t0 = StageClock::now();
  int changes = open_close(s, w0, contacts, ctx);
  ctx.report.times.open_close += seconds_since(t0);
  auto trace = [&](const char* what) {
    if (!s.diagnostics.trace_open_close) return;
    std::fprintf(stderr, "step %ld attempt %d %s %d: %d changes (dt %g, friction change %.3e)\n", world.step_count(), attempt,
                 what, it, changes, ctx.dt, friction_change(ctx));
    for (size_t c = 0; c < contacts.size(); ++c)
      if (std::make_pair(contacts[c].state, contacts[c].slip_sign) != previous[c])
        std::fprintf(stderr, "  contact %zu (%s, block %d vertex %d / block %d #%d): %s%s -> %s%s, gap %.3e m, shear %.3e m\n", c,
                     to_string(contacts[c].kind), contacts[c].a, contacts[c].va, contacts[c].b, contacts[c].vb,
                     to_string(previous[c].first), slip_mark(previous[c].second), to_string(contacts[c].state),
                     slip_mark(contacts[c].slip_sign), ctx.kin[c].gap, ctx.kin[c].shear);
    for (size_t c = 0; c < contacts.size(); ++c) previous[c] = {contacts[c].state, contacts[c].slip_sign};
  };
  trace("iteration");
  ++it;
  // The states have settled; the friction of the sliding contacts may not have (Settings::
  // friction_settle_limit): solve again with the last solve's friction, on the same factor.
  if (changes == 0 && friction_change(ctx) > s.friction_settle_tolerance) settling.reset(contacts);
  while (changes == 0 && friction_solves < s.friction_settle_limit &&
         friction_change(ctx) > s.friction_settle_tolerance) {
    settling.next(ctx.kin);
    ++friction_solves;
    ++ctx.report.friction_solves;
    t0 = StageClock::now();
    assemble_contact(world, ctx, solver);
    ctx.report.times.assemble_contact += seconds_since(t0);
    linear_resolve(world, ctx, solver, Residual::Deferred);
    t0 = StageClock::now();
    changes = open_close(s, w0, contacts, ctx);
    ctx.report.times.open_close += seconds_since(t0);
    trace("friction solve after iteration");
  }
  if (changes == 0) {
    converged = true;
    ctx.report.friction_change = friction_change(ctx);
    ctx.report.friction_settled =
        s.friction_settle_limit == 0 || ctx.report.friction_change <= s.friction_settle_tolerance;
    break;
  }
  // On the last attempt the loop goes on to kFloorIterationFactor x the wave limit: there is
  // no smaller step to cut to, and the alternative is an unconverged step (or a SolverError
  // with fail_on_unconverged). It ends: a contact is held after its second flip.
  if (at_floor ? it >= kFloorIterationFactor * world.open_close_wave_limit()
               : it >= s.open_close_limit && (changes > wave_changes || it >= world.open_close_wave_limit()))
    break;
  // A contact closed whose pair the pattern leaves out: the pattern grows to hold it.
  bool grow = false;
  for (size_t c = 0; c < ctx.in_pattern.size(); ++c)
    if (!ctx.in_pattern[c] && contacts[c].state != ContactState::Open) {
      ctx.in_pattern[c] = 1;
      grow = true;
    }
  if (grow) {
    ++ctx.report.pattern_growths;
    t0 = StageClock::now();
    build_system_pattern(world, ctx, solver);
    load_block_terms(world, ctx, solver);
    ctx.report.times.assemble_block += seconds_since(t0);
  }
}
ctx.report.open_close_iterations = it;
ctx.report.total_iterations += it;
// (K and F are the last solve's: every way out of the loop follows a solve, and only the
// states moved since. One residual a loop, not one a solve: on a small system it cost as much
// as the solve.)
ctx.report.residual = solve_residual(solver);
  return converged;
}

}  // namespace dda
