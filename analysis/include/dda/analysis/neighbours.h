// SPDX-License-Identifier: MIT
// Delaunay and regular (weighted Delaunay) neighbours of points, from CGAL.
// CGAL stays in neighbours.cpp; this header is plain C++.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace dda::analysis {

// Adjacency in CSR form: the neighbours of point i are
// index[begin[i]] .. index[begin[i+1]-1], sorted ascending, without i itself.
struct Adjacency {
  std::vector<int> begin{0};  // #points+1
  std::vector<int> index;     // concatenated neighbour lists
  // Points absent from the triangulation: hidden points of a regular triangulation (their
  // power cell is empty). Empty for a Delaunay triangulation.
  std::vector<int> hidden;

  std::size_t size() const { return begin.empty() ? 0 : begin.size() - 1; }
  std::span<const int> of(std::size_t i) const {
    return {index.data() + begin[i], static_cast<std::size_t>(begin[i + 1] - begin[i])};
  }
};

// Delaunay neighbours (edges of the Delaunay triangulation, CGAL
// Delaunay_triangulation_2 with exact predicates) of #points*2 flat coordinates xy (m).
// Collinear points (a 1-D triangulation) are neighbours of their predecessor and
// successor along the line; a single point has none.
// Throws std::invalid_argument for an odd size, a non-finite value, or two coincident
// points (naming both).
Adjacency delaunay_neighbours(std::span<const double> xy);

// Regular-triangulation neighbours (the dual of the power diagram; CGAL
// Regular_triangulation_2) of points xy with weights w (m^2, usually r_i^2): the
// power distance of x to point i is |x - p_i|^2 - w_i. Points whose power cell is empty
// are listed in `hidden` and have no neighbours. Collinear input gives the 1-D
// triangulation (consecutive non-hidden points along the line).
// Throws std::invalid_argument as delaunay_neighbours, or if weights.size() != #points
// or a weight is not finite.
Adjacency power_neighbours(std::span<const double> xy, std::span<const double> weights);

}  // namespace dda::analysis
