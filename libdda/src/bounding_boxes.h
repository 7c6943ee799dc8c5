// SPDX-License-Identifier: MIT
// Axis-aligned boxes of blocks, and the broad phase's working lists (broad_phase.h) that a step
// keeps for the next one.
#pragma once
#include <algorithm>
#include <vector>

#include "dda/world.h"

namespace dda {

struct Aabb {
  Vec2 lo, hi;
  bool contains(const Vec2& p) const { return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y(); }
  // The box of segment ab overlaps this one.
  bool overlaps_segment(const Vec2& a, const Vec2& b) const {
    return std::max(a.x(), b.x()) >= lo.x() && std::min(a.x(), b.x()) <= hi.x() && std::max(a.y(), b.y()) >= lo.y() &&
           std::min(a.y(), b.y()) <= hi.y();
  }
};

// Axis-aligned bounding box of block i (m), grown by `margin` on every side.
Aabb block_bounds(const Blocks& blocks, int i, double margin);
// The same for every block, into `out` (one per block; its memory reused).
void block_bounds(const Blocks& blocks, double margin, std::vector<Aabb>& out);

// The broad phase's lists (one entry per block, or per grid cell), kept between calls so that
// a warm step allocates nothing; their contents mean nothing between calls.
struct BroadPhaseScratch {
  std::vector<Aabb> boxes;
  std::vector<double> extent, sorted;
  std::vector<int> large, small;
  std::vector<int> start, fill, members;  // the grid's cells as CSR (start), and their blocks
};

}  // namespace dda
