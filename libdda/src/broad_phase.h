// SPDX-License-Identifier: MIT
// Stage 1: candidate block pairs whose bounding boxes, grown by the search distance d0,
// overlap. A uniform grid over the ordinary blocks (cell = largest such block + d0) makes it
// O(N); the few blocks much larger than the rest (plates) are tested against every block.
#pragma once
#include <algorithm>
#include <utility>
#include <vector>

#include "step_context.h"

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
// The same for every block.
std::vector<Aabb> block_bounds(const Blocks& blocks, double margin);

// Candidate pairs (i < j, sorted) whose boxes grown by d0/2 overlap; pairs of two blocks
// without free unknowns, or whose joint disables contact, are left out.
std::vector<std::pair<int, int>> find_candidate_pairs(const World& world, double d0);
// The same over given boxes (one per block, already grown), e.g. of the moved geometry.
std::vector<std::pair<int, int>> find_candidate_pairs(const World& world, const std::vector<Aabb>& boxes);

void broad_phase(const World& world, StepContext& ctx);

}  // namespace dda
