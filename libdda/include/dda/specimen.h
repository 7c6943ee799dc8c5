// SPDX-License-Identifier: MIT
// Specimen generators for the biaxial test.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "dda/types.h"

namespace dda {

// How the grains of a SpecimenLayout are turned. An odd polygon is not centrally symmetric: the
// vertex opposite an edge makes its width across vary with direction (an 11-gon's is
// R (1 + cos(pi/11)) = 0.9797 d across a vertex and the edge opposite), so which sides face
// across a lattice bond sets how close two grains can come.
enum class OrientationPattern {
  // Every grain's first vertex at first_vertex_deg (the paper: straight up).
  Uniform,
  // Rows 1, 3, ... turned by pi/n from rows 0, 2, ...: for odd n that is the point reflection of
  // the polygon, so a bond between rows pairs a grain with its mirror image and two edges can
  // face each other (2 R cos(pi/n) = 0.9595 d for n = 11).
  AlternateRows,
  // Each row parity turned (even rows by a, odd rows by b, both in [0, 2 pi/n) from
  // first_vertex_deg) so that lattice neighbours face each other as well as possible: (a, b) is
  // the pair, on a grid of 64 steps of 2 pi/n / 64 each, whose regular 60 deg lattice has the
  // smallest overlap-free spacing (lattice_touching().uniform_spacing); ties go to the smaller
  // turns. faced_orientation() returns the pair.
  Faced,
};
const char* to_string(OrientationPattern p);

// The paper's layout, a triangular stack of regular polygons: rows alternately of `long_row` and
// `odd_row` particles, centre spacing `spacing` along a row, rows `row_pitch` apart, the odd rows
// shifted by spacing / 2; rows of 5 and 4, every first vertex straight up.
// By default (closed_lattice) the spacing and the pitch are the lattice's touching distances, so
// that consolidation closes every lattice bond: the paper's "most compact state with almost
// triangle layout" (docs/specimen.md: 0 open contacts of 146 after consolidation, mean
// coordination 4.76, 5.69 inside). With closed_lattice false they are the circles' (spacing d,
// pitch d sin 60): the polygons do not touch, and 34 of 146 contacts stay open.
struct SpecimenLayout {
  double diameter = 0.02;   // d (m), circumscribed
  int order = 11;           // polygon order n (vertices per particle)
  int rows = 11;            // number of rows
  int long_row = 5;         // particles in the bottom row and every even row
  double first_vertex_deg = 90;  // direction of the first vertex from the centroid (deg)
  // Centre spacing along a row (m); 0: d. Any value in (0, 2 d]; a spacing at which neighbours
  // overlap is refused by paper_specimen (lattice_touching gives the smallest that is not).
  double spacing = 0;
  // true: a spacing and a row pitch left at 0 are the touching ones (lattice_touching: first
  // the row spacing, then the pitch at which the bonds between rows touch too), each times
  // (1 + closure_clearance) so that the grains start apart and perturbations of an ensemble
  // up to closure_clearance d / 4 cannot make them overlap. false: they are d and d sin 60.
  bool closed_lattice = true;
  double closure_clearance = 5e-5;  // (-), fraction of d, in [0, 0.01]
  // Distance between the centre lines of neighbouring rows (m); 0: spacing sin 60 (a regular
  // 60 deg lattice). In (0, 2 d]: a lower pitch lets the bonds between rows close when the
  // bonds along a row already touch (lattice_touching().pitch).
  double row_pitch = 0;
  // Shift of rows 1, 3, ... along a row from rows 0, 2, ... (m); 0: spacing / 2 (the hollows of a
  // regular lattice). In (0, spacing): with unequal bonds on the two sides of a hollow (an odd
  // polygon in alternate rows) a shift off the middle lets both diagonal bonds close
  // (lattice_touching().best_shift).
  double row_shift = 0;
  // Particles in rows 1, 3, ...; 0: long_row - 1 (the paper's 5 / 4). long_row - 1 or long_row.
  int odd_row = 0;
  OrientationPattern orientation = OrientationPattern::Uniform;
  // Seeded perturbations on top of the pattern (0: none). Each grain is turned by a rotation
  // uniform in [-orientation_jitter_deg, orientation_jitter_deg] (deg, in [0, 180 / n]) and its
  // centre moved by a displacement uniform in [-position_jitter, position_jitter]^2 (m, in
  // [0, d / 100]); the box grows by position_jitter on every side so the grains stay inside.
  double orientation_jitter_deg = 0;
  double position_jitter = 0;
  std::uint64_t seed = 1;   // of the perturbations (SplitMix64, the same everywhere)
};

struct Specimen {
  std::vector<std::vector<Vec2>> particles;  // counter-clockwise vertices (m)
  double width = 0, height = 0;              // bounding box of the circumscribed circles (m)
  int count() const { return static_cast<int>(particles.size()); }
};

// The layout with its lower-left corner (of the circles' bounding box) at the origin:
// width = (long_row - 1) s + d, or the odd rows' extent (odd_row - 1) s + x + d when wider (x the
// row shift), height = d + (rows - 1) p, s the spacing and p the row pitch (the paper: width = long_row d, height = d + (rows - 1) d sin 60),
// both + 2 position_jitter. Throws InputError naming the field that is out of range, and when two
// grains overlap (polygons, not circles) by more than 1e-9 d: the pair, the depth, the spacing and
// pitch used.
Specimen paper_specimen(const SpecimenLayout& layout = {});

// The layout with the spacing and row pitch that paper_specimen builds it with: for a closed
// lattice whose spacing or pitch is 0, the touching ones times (1 + closure_clearance);
// otherwise the layout as it is (0 still meaning d and spacing sin 60).
SpecimenLayout resolved_layout(const SpecimenLayout& layout);

// The overlap-free limits of a layout's lattice for its orientation pattern (perturbations left
// out), from the exact separating-axis distance of two regular polygons (touching_distance):
//   row_spacing     smallest centre spacing along a row (m): the bond along a row touches;
//   uniform_spacing smallest spacing of the regular 60 deg lattice (pitch s sin 60, m): the
//                   tightest of the three bond directions touches, the others keep a gap;
//   pitch           smallest row pitch at spacing_used and the layout's row shift (m): the
//                   bonds between rows touch too;
//   spacing_used    the layout's effective spacing (m; d when layout.spacing is 0);
//   best_shift, shifted_pitch  the row shift in (0, spacing_used) (m) with the smallest pitch,
//                   and that pitch (m): a scan of 2,000 shifts refined to 1e-12 of the spacing.
// The touching lattice with every bond closed: spacing = row_spacing, then row_pitch = the pitch
// of lattice_touching at that spacing (two calls).
struct LatticeTouching {
  double row_spacing = 0, uniform_spacing = 0, pitch = 0, spacing_used = 0, best_shift = 0, shifted_pitch = 0;
};
LatticeTouching lattice_touching(const SpecimenLayout& layout);

// Centre distance (m) at which two regular n-gons of circumradius R (m), first vertices at
// angle_a_rad and angle_b_rad, B moved from A's centre along `direction_rad`, first touch: the
// smallest t with the polygons' interiors disjoint, min over separating axes (the edge normals
// of both) of (h_A(m) + h_B(-m)) / (m . u). Between 2 R cos(pi/n) (two edges face) and 2 R.
double touching_distance(int order, double circumradius, double angle_a_rad, double angle_b_rad,
                         double direction_rad);

// The turns (a, b) (rad, in [0, 2 pi / order), counter-clockwise from first_vertex_angle_rad) of
// the even and odd rows that OrientationPattern::Faced uses for polygons of this order.
std::pair<double, double> faced_orientation(int order, double first_vertex_angle_rad);

// The most overlapping pair of convex particles of a specimen: depth is the smallest
// separating-axis overlap (m; 0 when no two particles overlap), a and b their indices (-1: none).
struct SpecimenOverlap {
  int a = -1, b = -1;
  double depth = 0;
};
SpecimenOverlap deepest_overlap(const Specimen& specimen);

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
