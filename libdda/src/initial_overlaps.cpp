// SPDX-License-Identifier: MIT
// World::refuse_initial_overlaps (world.h): part of the scene's validation, kept apart from the
// stepping in world.cpp. Blocks that may interact (the broad phase's candidate pairs at zero
// margin: O(N) pairs) must not start overlapping beyond what a contact can carry.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "broad_phase.h"
#include "dda/errors.h"
#include "dda/geometry.h"
#include "dda/world.h"

namespace dda {

namespace {
// Winding-number test: p strictly inside the counter-clockwise polygon v.
bool inside(const std::vector<Vec2>& v, const Vec2& p) {
  int w = 0;
  for (size_t k = 0; k < v.size(); ++k) {
    const Vec2& a = v[k];
    const Vec2& b = v[(k + 1) % v.size()];
    const double c = cross(b - a, p - a);
    if (a.y() <= p.y()) {
      if (b.y() > p.y() && c > 0) ++w;
    } else if (b.y() <= p.y() && c < 0) {
      --w;
    }
  }
  return w != 0;
}
double distance_to_boundary(const std::vector<Vec2>& v, const Vec2& p) {
  double best = INFINITY;
  for (size_t k = 0; k < v.size(); ++k) {
    const Vec2& a = v[k];
    const Vec2 e = v[(k + 1) % v.size()] - a;
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * e - p).norm());
  }
  return best;
}
}  // namespace

void World::refuse_initial_overlaps() const {
  // Two measures, each against the accepted penetration d9:
  //  - the deepest vertex of either block inside the other: the contact search (vertex-edge
  //    gaps down to -d9) would not see it, and the overlap would never heal;
  //  - the true intersection of the two polygons, for overlaps no vertex reveals (crossing
  //    bars, identical blocks, vertices on the other's boundary): its mean width 2 A / P. An
  //    overlap the contacts can carry is a thin sliver along the contact, whose mean width is
  //    the penetration (area / length); two blocks touching have A = 0.
  std::ostringstream msg;
  int found = 0;
  for (auto [i, j] : find_candidate_pairs(*this, 0.0)) {
    const std::vector<Vec2> vi = state_.blocks.vertices(i), vj = state_.blocks.vertices(j);
    double depth = 0;
    int vertex = -1, owner = -1;
    for (int pass = 0; pass < 2; ++pass) {
      const std::vector<Vec2>& a = pass == 0 ? vi : vj;
      const std::vector<Vec2>& b = pass == 0 ? vj : vi;
      for (size_t k = 0; k < a.size(); ++k) {
        if (!inside(b, a[k])) continue;
        const double d = distance_to_boundary(b, a[k]);
        if (d > depth) {
          depth = d;
          vertex = static_cast<int>(k);
          owner = pass == 0 ? i : j;
        }
      }
    }
    PolygonOverlap common;
    try {
      common = polygon_overlap(vi, vj);
    } catch (const std::exception& e) {
      throw InputError("blocks " + std::to_string(i) + " and " + std::to_string(j) +
                       ": their intersection could not be computed (" + e.what() + ")");
    }
    const double width = common.perimeter > 0 ? 2 * common.area / common.perimeter : 0;
    if (depth > d9_ || width > d9_) {
      if (found < 5) {
        msg << (found ? "; " : "") << "blocks " << i << " and " << j << " overlap: intersection area " << common.area
            << " m^2, mean width " << width << " m";
        if (vertex >= 0) msg << ", vertex " << vertex << " of block " << owner << " lies " << depth << " m inside the other";
        else msg << ", no vertex of either inside the other";
      }
      ++found;
    }
  }
  if (found) {
    std::ostringstream all;
    all << found << " pair" << (found > 1 ? "s" : "") << " of blocks overlap at the start beyond the accepted penetration "
        << d9_ << " m: " << msg.str() << (found > 5 ? "; ..." : "");
    throw InputError(all.str());
  }
}

}  // namespace dda
