// SPDX-License-Identifier: MIT
#include "step_cuts.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "assemble_block.h"
#include "dda/errors.h"
#include "open_close.h"
#include "time_step.h"
#include "update.h"
#include "open_close_loop.h"
#include "stage_timer.h"

namespace dda {

namespace {

// Where the attempt stands against its floors.
struct Floors {
  double min_dt = 0;        // smallest time step (s)
  bool at_dt_floor = false; // dt is at min_dt: a cut leaves it unchanged
  bool at_floor = false;    // the last attempt: nothing is left to cut
};

[[noreturn]] void throw_unconverged(const World& world, std::vector<Contact>& contacts, StepContext& ctx,
                                    double dt) {
  restore_start_states(contacts, ctx);
  throw SolverError("step " + std::to_string(world.step_count()) + ": open-close iteration did not settle in " +
                        std::to_string(ctx.report.open_close_iterations) + " iterations at the smallest time step " +
                        std::to_string(dt) + " s",
                    world.step_count());
}

[[noreturn]] void throw_inverted(const World& world, std::vector<Contact>& contacts, StepContext& ctx, int block,
                                 double det, double dt, int attempt) {
  restore_start_states(contacts, ctx);
  std::ostringstream m;
  m << "step " << world.step_count() << ": block " << block << " would turn inside out (its strain increment maps its area "
    << world.blocks().area[block] << " m^2 by the factor " << det << " <= 0) even at dt = " << dt << " s after " << attempt
    << " cuts; the block is too soft for its load at this step (raise its Young's modulus or lower the load rate)";
  throw SolverError(m.str(), world.step_count(), block);
}

[[noreturn]] void throw_unseen(const World& world, std::vector<Contact>& contacts, StepContext& ctx,
                               std::pair<int, int> pair, double ratio, double dt, int attempt, const Floors& floors) {
  restore_start_states(contacts, ctx);
  const Settings& s = world.settings();
  const double w0 = world.w0(), d0 = world.search_distance();
  std::ostringstream m;
  m << "step " << world.step_count() << ": vertices moved up to " << ratio * w0 << " m (two blocks close up to twice that), "
    << "beyond the contact search distance d0 = " << d0 << " m, and blocks " << pair.first << " and " << pair.second
    << " came within reach unseen (they could pass through each other); ";
  if (!s.adapt_time_step) m << "reduce the time step or set adapt_time_step";
  else if (!floors.at_dt_floor)
    m << "the step was cut " << attempt << " times (Settings::max_step_cuts), to dt = " << dt
      << " s; raise max_step_cuts or lower max_time_step";
  else if (s.min_time_step > 0)
    m << "the time step is at its floor, dt = " << dt << " s; a smaller Settings::min_time_step lets it cut further";
  else
    m << "the time step is at its floor, dt = " << dt << " s (max_time_step / 100); a smaller max_time_step lets it "
         "cut further (small blocks need one: their static-mode term 2 M / dt^2 falls with their area)";
  throw SolverError(m.str(), world.step_count(), pair.first);
}

// Every attempt was cut: the message names the last cut and, for a penetration, the contact.
[[noreturn]] void throw_step_failed(const World& world, std::vector<Contact>& contacts, StepContext& ctx, double dt) {
  restore_start_states(contacts, ctx);
  std::ostringstream msg;
  msg << "step " << world.step_count() << " failed after " << ctx.report.attempts << " attempts (last cut: "
      << (ctx.report.cuts.empty() ? "none" : to_string(ctx.report.cuts.back())) << ", dt " << dt << " s)";
  int culprit = -1;
  if (!ctx.report.cuts.empty() && ctx.report.cuts.back() == StepCut::Penetration) {
    double worst = 0;
    for (size_t c = 0; c < contacts.size(); ++c)
      if (-ctx.kin[c].gap > worst) {
        worst = -ctx.kin[c].gap;
        culprit = static_cast<int>(c);
      }
    if (culprit >= 0)
      msg << "; contact " << culprit << " (block " << contacts[culprit].a << " vertex " << contacts[culprit].va
          << " on block " << contacts[culprit].b << ") penetrates " << worst << " m, limit "
          << world.penetration_limit() << " m";
  }
  throw SolverError(msg.str(), world.step_count(), culprit >= 0 ? contacts[culprit].a : -1, culprit);
}

// One attempt at a.dt and a.penalty. Returns the cut that asks for a redo (a.dt or a.penalty
// already changed for it), or nothing when the attempt is accepted (a's ratio and penetration
// are then its own).
std::optional<StepCut> attempt_step(const World& world, std::vector<Contact>& contacts, StepContext& ctx,
                                    SolverState& sys, int attempt, const Floors& floors, AcceptedAttempt& a) {
  const Settings& s = world.settings();
  ctx.dt = a.dt;
  ctx.penalty = a.penalty;
  ctx.shear_penalty = s.shear_stiffness_ratio * a.penalty;
  ctx.report.attempts = attempt + 1;
  if (attempt > 0) restore_start_states(contacts, ctx);
  timed(ctx.report.times.assemble_block, [&] {
    assemble_block(world, ctx);
    load_block_terms(world, ctx, sys);
  });
  bool converged = false;
  try {
    converged = open_close_loop(world, contacts, ctx, sys, attempt, floors.at_floor);
  } catch (const SolverError&) {  // a singular or non-finite solve: the contacts back at their start states
    restore_start_states(contacts, ctx);
    throw;
  }
  const double cut_dt = std::max(floors.min_dt, a.dt * s.step_cut_factor);
  if (!converged) {
    if (!floors.at_floor) {
      a.dt = cut_dt;
      return StepCut::OpenCloseLimit;
    }
    if (s.fail_on_unconverged) throw_unconverged(world, contacts, ctx, a.dt);
    ctx.report.converged = false;
  }
  // Nothing inverted is accepted: a cut shrinks the strain increments (the inertia term 2M/dt^2
  // grows, prescribed moves shrink); at the smallest step, refuse it. First of the checks: the
  // moves and overlaps the others measure mean nothing for a block inside out.
  double det = 0;
  if (const int inverted = first_inverted_block(world, ctx, &det); inverted >= 0) {
    if (floors.at_floor) throw_inverted(world, contacts, ctx, inverted, det, a.dt, attempt);
    a.dt = cut_dt;
    return StepCut::Inversion;
  }
  const double w0 = world.w0(), d0 = world.search_distance();
  a.displacement_ratio = max_displacement_ratio(world.blocks(), ctx.d, w0);
  const double ratio = a.displacement_ratio;
  if (displacement_too_large(s, ratio) && !floors.at_floor) {  // at the smallest step the move is accepted, and reported
    a.dt = std::max(floors.min_dt, a.dt * std::max(0.1, std::sqrt(s.max_displacement_ratio / ratio)));
    return StepCut::DisplacementRatio;
  }
  if (2 * ratio * w0 > d0) {  // two blocks, each moving ratio w0, may close 2 ratio w0
    if (const auto pair = pair_reached_unseen(world, ctx); pair.first >= 0) {
      if (!s.adapt_time_step || floors.at_floor) throw_unseen(world, contacts, ctx, pair, ratio, a.dt, attempt, floors);
      a.dt = std::max(floors.min_dt, a.dt * std::min(0.5, 0.5 * d0 / (ratio * w0)));
      return StepCut::DisplacementRatio;
    }
  }
  a.penetration = max_penetration(world, ctx);
  if (a.penetration > world.penetration_limit()) {
    a.penalty *= 10;
    return StepCut::Penetration;
  }
  return std::nullopt;
}

}  // namespace

AcceptedAttempt solve_with_cuts(const World& world, std::vector<Contact>& contacts, StepContext& ctx,
                                SolverState& sys) {
  const Settings& s = world.settings();
  Floors floors;
  floors.min_dt = s.min_time_step > 0 ? s.min_time_step : s.max_time_step / 100;
  AcceptedAttempt a;
  a.dt = world.time_step();
  a.penalty = world.penalty();
  for (int attempt = 0; attempt <= s.max_step_cuts; ++attempt) {
    floors.at_dt_floor = a.dt <= floors.min_dt * (1 + 1e-12);
    floors.at_floor = floors.at_dt_floor || attempt == s.max_step_cuts;
    const std::optional<StepCut> cut = attempt_step(world, contacts, ctx, sys, attempt, floors, a);
    if (!cut) return a;
    ctx.report.cuts.push_back(*cut);
  }
  throw_step_failed(world, contacts, ctx, a.dt);
}

}  // namespace dda
