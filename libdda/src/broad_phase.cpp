// SPDX-License-Identifier: MIT
#include "broad_phase.h"

#include <algorithm>
#include <cmath>

namespace dda {

Aabb block_bounds(const Blocks& blocks, int i, double margin) {
  Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (int k = 0; k < blocks.vertex_count(i); ++k) {
    const Vec2 v = blocks.vertex(i, k);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo.array() - margin, hi.array() + margin};
}

void block_bounds(const Blocks& blocks, double margin, std::vector<Aabb>& out) {
  out.resize(static_cast<size_t>(blocks.count()));
  for (int i = 0; i < blocks.count(); ++i) out[i] = block_bounds(blocks, i, margin);
}

namespace {
bool overlap(const Aabb& a, const Aabb& b) {
  return a.lo.x() <= b.hi.x() && b.lo.x() <= a.hi.x() && a.lo.y() <= b.hi.y() &&
         b.lo.y() <= a.hi.y();
}
}  // namespace

std::vector<std::pair<int, int>> find_candidate_pairs(const World& world, double d0) {
  BroadPhaseScratch scratch;
  block_bounds(world.blocks(), d0 / 2, scratch.boxes);
  std::vector<std::pair<int, int>> pairs;
  find_candidate_pairs(world, scratch.boxes, scratch, pairs);
  return pairs;
}

void find_candidate_pairs(const World& world, const std::vector<Aabb>& box, BroadPhaseScratch& scratch,
                          std::vector<std::pair<int, int>>& pairs) {
  const Blocks& blocks = world.blocks();
  const int n = blocks.count();
  pairs.clear();
  if (n < 2) return;
  auto accept = [&](int i, int j) {
    if (blocks.free_dofs[i] == 0 && blocks.free_dofs[j] == 0) return;
    if (!world.joint(i, j).contact_enabled) return;
    if (overlap(box[i], box[j])) pairs.emplace_back(std::min(i, j), std::max(i, j));
  };
  // Blocks larger than 4x the median extent (plates, bases) go to an all-against-them list.
  std::vector<double>& extent = scratch.extent;
  extent.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) extent[i] = (box[i].hi - box[i].lo).maxCoeff();
  std::vector<double>& sorted = scratch.sorted;
  sorted.assign(extent.begin(), extent.end());
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double median = sorted[n / 2];
  std::vector<int>& large = scratch.large;
  std::vector<int>& small = scratch.small;
  large.clear();
  small.clear();
  for (int i = 0; i < n; ++i) (extent[i] > 4 * median ? large : small).push_back(i);

  for (size_t a = 0; a < large.size(); ++a) {
    for (int j = 0; j < n; ++j) {
      const int i = large[a];
      if (j == i) continue;
      // each large-large pair once: only from the lower-indexed large block
      if (extent[j] > 4 * median && j < i) continue;
      accept(i, j);
    }
  }
  if (!small.empty()) {
    double cell = 0;
    Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (int i : small) {
      cell = std::max(cell, extent[i]);
      lo = lo.cwiseMin(box[i].lo);
      hi = hi.cwiseMax(box[i].hi);
    }
    // A block flung far away (by a huge time step, say) must not make the grid huge: at most
    // about 4 cells per block a side squared. Larger cells keep the 3x3 rule below exact, and the
    // pairs are sorted at the end, so the result does not depend on the cell size.
    const double side = std::sqrt(4.0 * static_cast<double>(small.size()) + 16);
    cell = std::max({cell, (hi.x() - lo.x()) / side, (hi.y() - lo.y()) / side});
    const int nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / cell)));
    const int ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / cell)));
    auto cell_of = [&](const Vec2& p) {
      const int cx = std::min(nx - 1, static_cast<int>((p.x() - lo.x()) / cell));
      const int cy = std::min(ny - 1, static_cast<int>((p.y() - lo.y()) / cell));
      return std::pair<int, int>(cx, cy);
    };
    // Counting sort of the blocks by the cell of their box's lower corner (CSR).
    std::vector<int>& start = scratch.start;
    std::vector<int>& members = scratch.members;
    start.assign(static_cast<size_t>(nx) * ny + 1, 0);
    members.resize(small.size());
    for (int i : small) {
      auto [cx, cy] = cell_of(box[i].lo);
      ++start[static_cast<size_t>(cy) * nx + cx + 1];
    }
    for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<int>& fill = scratch.fill;
    fill.assign(start.begin(), start.end() - 1);
    for (int i : small) {
      auto [cx, cy] = cell_of(box[i].lo);
      members[fill[static_cast<size_t>(cy) * nx + cx]++] = i;
    }
    // A box no larger than a cell overlaps only boxes whose lower corner is in the 3x3 cells.
    for (int i : small) {
      auto [cx, cy] = cell_of(box[i].lo);
      for (int y = std::max(0, cy - 1); y <= std::min(ny - 1, cy + 1); ++y) {
        for (int x = std::max(0, cx - 1); x <= std::min(nx - 1, cx + 1); ++x) {
          const size_t c = static_cast<size_t>(y) * nx + x;
          for (int m = start[c]; m < start[c + 1]; ++m) {
            if (members[m] > i) accept(i, members[m]);
          }
        }
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
}

void broad_phase(const World& world, StepContext& ctx) {
  block_bounds(world.blocks(), world.search_distance() / 2, ctx.broad.boxes);
  find_candidate_pairs(world, ctx.broad.boxes, ctx.broad, ctx.pairs);
}

}  // namespace dda
