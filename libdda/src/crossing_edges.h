// SPDX-License-Identifier: MIT
// The polygon check's sweep for crossing edges (geometry.cpp), reachable by the test that pins
// its O(n log n) work.
#pragma once
#include <utility>
#include <vector>

#include "dda/types.h"

namespace dda {

// What one sweep did: segment-pair intersection tests, and comparisons of the ordered status.
struct SweepWork {
  long segment_tests = 0;
  long order_comparisons = 0;
};

// A pair of non-adjacent edges of the closed polygon `v` (edge k from vertex k to k + 1) that
// share a point, as (i, j) with i < j, or (-1, -1) when none do; its work added to `*work` when
// given. Adjacent edges must not be collinear (validate_polygon refuses that first).
std::pair<int, int> crossing_edges(const std::vector<Vec2>& v, SweepWork* work = nullptr);

}  // namespace dda
