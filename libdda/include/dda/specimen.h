// Specimen generators for the biaxial test.
#pragma once
#include <cstdint>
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

// A random polydisperse specimen, stage 1 of its preparation: random sequential addition
// (RSA) of the particles' circumscribed circles, largest first, into a box of the given
// width whose height is set so that the circles cover `loose_coverage` of it. No two circles
// overlap, so no two polygons do. Stage 2 (compaction) is compact_specimen() in biaxial.h.
// Deterministic for a seed on every platform (own SplitMix64 generator and transforms).
struct RandomSpecimenSpec {
  int count = 200;              // number of particles
  double width = 0.1;           // box width (m)
  double d_min = 0.01, d_max = 0.03;  // circumscribed diameters (m), uniform by number in [d_min, d_max]
  bool log_uniform = false;     // uniform in log d instead
  int order = 11;               // vertices per particle; order 0: random in [order_min, order_max]
  int order_min = 8, order_max = 16;
  bool random_orientation = true;  // first vertex direction uniform in [0, 2 pi)
  double loose_coverage = 0.45; // circle area / box area of the loose packing (RSA jams near 0.547)
  std::uint64_t seed = 1;
  int attempts_per_particle = 20000;
};
Specimen random_specimen(const RandomSpecimenSpec& spec);

// Porosity of a specimen's box [0, width] x [0, height] in cells, to see whether a packing is
// even: nx = max(1, round(width / cell)) by ny = max(1, round(height / cell)) cells (cell in
// m), each particle's area counted in the cell of its centroid. At a few grains a cell that is
// noisy: cells of 5-10 grain diameters read the packing. `porosity` is row-major from the
// bottom-left (ny rows of nx); a cell with more area than its own reads below 0.
struct CellPorosity {
  int nx = 0, ny = 0;
  std::vector<double> porosity;  // (-)
  double min() const;
  double max() const;
};
CellPorosity cell_porosity(const Specimen& specimen, double cell);

}  // namespace dda
