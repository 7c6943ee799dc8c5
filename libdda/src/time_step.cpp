// SPDX-License-Identifier: MIT
#include "time_step.h"

#include <algorithm>
#include <cmath>

#include "broad_phase.h"
#include "dda/geometry.h"
#include "update.h"

namespace dda {

namespace {
// Largest vertex displacement T(x) D of block i (m; 0 for a fixed block).
double largest_vertex_move(const Blocks& b, const std::vector<Vec6>& d, int i) {
  if (b.model[i] == BlockModel::Fixed) return 0;
  const Vec2 c = b.centroid[i];
  double largest = 0;
  for (int k = 0; k < b.vertex_count(i); ++k) {
    const Vec2 x = b.vertex(i, k) - c;
    largest = std::max(largest, (displacement_matrix(x.x(), x.y()) * d[i]).squaredNorm());
  }
  return std::sqrt(largest);
}
}  // namespace

void largest_vertex_moves(const Blocks& b, const std::vector<Vec6>& d, std::vector<double>& moves) {
  moves.resize(static_cast<size_t>(b.count()));
  for (int i = 0; i < b.count(); ++i) moves[i] = largest_vertex_move(b, d, i);
}

double max_displacement_ratio(const Blocks& b, const std::vector<Vec6>& d, double w0) {
  double largest = 0;
  for (int i = 0; i < b.count(); ++i) largest = std::max(largest, largest_vertex_move(b, d, i));
  return largest / w0;
}

double next_time_step(const Settings& s, double dt, double ratio, int open_close_iterations, int attempts,
                      double set_dt) {
  const int hold = s.time_step_hold_iterations;
  const bool held = hold > 0 && (open_close_iterations > hold || attempts > 1);
  if (!s.adapt_time_step) {
    // A fixed dt is still cut when the open-close loop does not settle (World::step), but only
    // for the steps that need it: it grows back to its set value, x 1.3 a step like the
    // adaptive rule at most. Not straight back: the cut step sits in a transient (an impact, a
    // collapse) that lasts a few steps, and a step redone at the set dt costs a whole failed
    // open-close loop (open_close_limit solves) on top of the cut attempt; x 1.3 undoes a cut
    // of x 0.3 in 5 steps.
    const double target = std::min(set_dt > 0 ? set_dt : s.time_step, s.max_time_step);
    return std::min(target, held ? dt : dt * 1.3);
  }
  const double g2 = s.max_displacement_ratio;
  double factor = 1.3;
  if (ratio > 0) factor = std::min(1.3, std::sqrt(g2 / ratio));
  if (held) factor = std::min(factor, 1.0);
  return std::min(s.max_time_step, dt * factor);
}

std::pair<int, int> pair_reached_unseen(const World& world, StepContext& ctx) {
  const Blocks& b = world.blocks();
  const double margin = world.search_distance() / 2;
  const bool exact = world.settings().exact_rotation;
  std::vector<Aabb>& boxes = ctx.moved_boxes;
  boxes.resize(static_cast<size_t>(b.count()));
  for (int i = 0; i < b.count(); ++i) {
    Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (int k = 0; k < b.vertex_count(i); ++k) {
      const Vec2 x = move_point(b.vertex(i, k), b.centroid[i], ctx.d[i], exact);
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    boxes[i] = {lo.array() - margin, hi.array() + margin};
  }
  find_candidate_pairs(world, boxes, ctx.broad, ctx.moved_pairs);
  for (const auto& p : ctx.moved_pairs)
    if (!std::binary_search(ctx.pairs.begin(), ctx.pairs.end(), p)) return p;
  // A candidate pair whose blocks moved towards each other by more than d0 in all may have closed
  // a gap the contact search (gaps up to d0) did not see. Every contact it saw ends the step
  // closed, or open without penetrating, its penetration at most d9 (World::step), so moved
  // polygons overlapping by a mean width 2A/P beyond d9 met where no contact was.
  std::vector<double>& moves = ctx.moves;
  largest_vertex_moves(b, ctx.d, moves);
  const double d0 = world.search_distance(), d9 = world.penetration_limit();
  for (const auto& [i, j] : ctx.pairs) {
    if (moves[i] + moves[j] <= d0) continue;
    std::vector<Vec2> vi = b.vertices(i), vj = b.vertices(j);
    for (Vec2& x : vi) x = move_point(x, b.centroid[i], ctx.d[i], exact);
    for (Vec2& x : vj) x = move_point(x, b.centroid[j], ctx.d[j], exact);
    const PolygonOverlap common = polygon_overlap(vi, vj);
    if (common.perimeter > 0 && 2 * common.area / common.perimeter > d9) return {i, j};
  }
  return {-1, -1};
}

}  // namespace dda
