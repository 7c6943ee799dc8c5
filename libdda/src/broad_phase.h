// SPDX-License-Identifier: MIT
// Stage 1: candidate block pairs whose bounding boxes, grown by the search distance d0,
// overlap. A uniform grid over the ordinary blocks (cell = largest such block + d0) makes it
// O(N); the few blocks much larger than the rest (plates) are tested against every block.
#pragma once
#include <algorithm>
#include <utility>
#include <vector>

#include "bounding_boxes.h"
#include "step_context.h"

namespace dda {

// Candidate pairs (i < j, sorted) whose boxes grown by d0/2 overlap; pairs of two blocks
// without free unknowns, or whose joint disables contact, are left out.
std::vector<std::pair<int, int>> find_candidate_pairs(const World& world, double d0);
// The same over given boxes (one per block, already grown), e.g. of the moved geometry, into
// `pairs`, with the working lists of `scratch` (`boxes` may be scratch.boxes).
void find_candidate_pairs(const World& world, const std::vector<Aabb>& boxes, BroadPhaseScratch& scratch,
                          std::vector<std::pair<int, int>>& pairs);

// ctx.pairs: the candidates of the blocks as they are, with the search distance d0.
void broad_phase(const World& world, StepContext& ctx);

}  // namespace dda
