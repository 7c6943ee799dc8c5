// Stage 1: candidate block pairs whose bounding boxes, grown by the search distance d0,
// overlap. A uniform grid over the ordinary blocks (cell = largest such block + d0) makes it
// O(N); the few blocks much larger than the rest (plates) are tested against every block.
#pragma once
#include <utility>
#include <vector>

#include "dda/step_context.h"

namespace dda {

struct Aabb {
  Vec2 lo, hi;
};

// Axis-aligned bounding boxes of every block (m), grown by `margin` on every side.
std::vector<Aabb> block_bounds(const Blocks& blocks, double margin);

// Candidate pairs (i < j, sorted) whose boxes grown by d0/2 overlap; pairs of two blocks
// without free unknowns, or whose joint disables contact, are left out.
std::vector<std::pair<int, int>> find_candidate_pairs(const World& world, double d0);
// The same over given boxes (one per block, already grown), e.g. of the moved geometry.
std::vector<std::pair<int, int>> find_candidate_pairs(const World& world, const std::vector<Aabb>& boxes);

void broad_phase(const World& world, StepContext& ctx);

}  // namespace dda
