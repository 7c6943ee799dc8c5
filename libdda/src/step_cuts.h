// SPDX-License-Identifier: MIT
// The step's retry policy: solve at the World's dt and pn, check the answer, and redo it with a
// cut time step (or a raised penalty) until it passes or nothing is left to cut.
#pragma once
#include "solver/linear_solve.h"
#include "step_context.h"

namespace dda {

/// The accepted attempt of one step.
struct AcceptedAttempt {
  double dt = 0;                  ///< time step (s)
  double penalty = 0;             ///< pn (N/m per m of thickness)
  double displacement_ratio = 0;  ///< largest vertex displacement / w0 (-)
  double penetration = 0;         ///< largest penetration at the end of the step (m)
};

/// Runs the attempts of one step: block terms, the open-close loop, then the checks in this
/// order, each of which redoes the step when it fails and something is left to cut:
///   - open-close did not settle: dt * step_cut_factor;
///   - a block would turn inside out (det of its strain map <= 0): dt * step_cut_factor;
///   - max displacement ratio above Settings::max_displacement_ratio: dt * sqrt(limit / ratio),
///     at least dt / 10 (accepted as it is at the floor);
///   - 2 ratio w0 > d0 and two blocks came within reach unseen: dt * min(1/2, d0 / (2 ratio w0))
///     (with adapt_time_step);
///   - penetration above d9: pn * 10.
/// dt never goes below min_time_step (max_time_step / 100 when 0); max_step_cuts bounds the redos.
/// Each redo's reason goes to ctx.report.cuts and ctx.report.attempts counts the attempts.
/// Throws SolverError (naming the step, the block or the contact) when the step cannot be
/// accepted; the contacts are then back at their start states.
///   world: the World being stepped, read only; contacts: its own (World::step hands over its
///   state's), whose states change; ctx: after the pattern stage; sys: its linear system.
AcceptedAttempt solve_with_cuts(const World& world, std::vector<Contact>& contacts, StepContext& ctx, SolverState& sys);

}  // namespace dda
