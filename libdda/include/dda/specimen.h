// Specimen generators for the biaxial test.
#pragma once
#include <vector>

#include "dda/types.h"

namespace dda {

// The paper's layout: a triangular stack of regular polygons, rows alternately of
// `long_row` and `long_row - 1` particles, centre spacing = circumscribed diameter d both
// along a row and between rows' centre lines at 60 deg (row pitch d sin 60).
struct SpecimenLayout {
  double diameter = 0.02;   // d (m), circumscribed
  int order = 11;           // polygon order n (vertices per particle)
  int rows = 11;            // number of rows
  int long_row = 5;         // particles in the bottom row (the next has one fewer)
  double first_vertex_deg = 90;  // direction of the first vertex from the centroid (deg)
};

struct Specimen {
  std::vector<std::vector<Vec2>> particles;  // counter-clockwise vertices (m)
  double width = 0, height = 0;              // bounding box of the circumscribed circles (m)
  int count() const { return static_cast<int>(particles.size()); }
};

// Paper layout with its lower-left corner (of the circles' bounding box) at the origin:
// width = long_row d, height = d + (rows - 1) d sin 60.
Specimen paper_specimen(const SpecimenLayout& layout = {});

// The layout that fills a width x height box with particles of diameter d (same pattern):
// long_row = floor(width / d), rows = 1 + floor((height - d) / (d sin 60)).
SpecimenLayout layout_filling(double width, double height, double diameter, int order = 11);

}  // namespace dda
