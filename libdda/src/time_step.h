// SPDX-License-Identifier: MIT
// Stage 7: time-step control by the maximum displacement ratio ([N] computeTimeStep).
#pragma once
#include "step_context.h"

namespace dda {

// Largest vertex displacement of the step divided by w0 (g2 is its target). Every vertex of
// every moving block is displaced by T(x) D; the exact-rotation update differs only at
// second order.
double max_displacement_ratio(const Blocks& blocks, const std::vector<Vec6>& d, double w0);
// Largest vertex displacement T(x) D of each block (m; 0 for fixed blocks) into `moves` (one per
// block). `d`: one Vec6 per block (the unknowns of [S88] eq. 2.3).
void largest_vertex_moves(const Blocks& blocks, const std::vector<Vec6>& d, std::vector<double>& moves);

// The time step after an accepted step of `dt` (s) with displacement ratio `ratio` (-): it grows
// at most 1.3 x and shrinks as sqrt(g2 / ratio) when the ratio exceeded g2, never above
// max_time_step. With Settings::time_step_hold_iterations = N > 0 it does not grow after a
// step whose last attempt took more than N open-close iterations (`open_close_iterations`) or
// that took more than one attempt (`attempts`). With adapt_time_step off, dt is the run's set
// value `set_dt` (s; 0: Settings::time_step), capped by max_time_step, except after a step cut:
// it then grows back to it, x 1.3 a step (held like the adaptive growth).
double next_time_step(const Settings& s, double dt, double ratio, int open_close_iterations = 0, int attempts = 1,
                      double set_dt = 0);

// When two blocks' vertices move farther than the search distance d0 in all, a pair of blocks
// may come into contact unseen (blocks falling through each other): a pair that was no
// candidate at the start, or a candidate pair whose gap exceeded d0 where they met. Returns the
// first pair that is a candidate in the moved geometry but was not in ctx.pairs, else the first
// candidate pair moved by more than d0 in all whose moved polygons overlap by a mean width
// 2A/P beyond the accepted penetration d9, or (-1, -1) if there is none.
// (Its working lists are ctx's moved_boxes, moved_pairs, moves and broad.)
std::pair<int, int> pair_reached_unseen(const World& world, StepContext& ctx);

// Whether an attempt moved too far and must be redone: ratio > 3 g2.
inline bool displacement_too_large(const Settings& s, double ratio) {
  return s.adapt_time_step && ratio > 3 * s.max_displacement_ratio;
}

}  // namespace dda
