// SPDX-License-Identifier: MIT
// Porosity and void ratio, global and per particle, from Voronoi / power cells of the
// particle centroids clipped to the domain: the specimen box (the plates' inner faces) by
// default, or any convex polygon given (the particles' convex hull for a scene without a box).
//
// Cells. The cell of particle i is
//   V_i = { x in box : |x - c_i|^2 - w_i <= |x - c_j|^2 - w_j for all j },
// the Voronoi cell (w = 0, equal sizes) or the power (Laguerre) cell with w_i = r_i^2,
// r_i = sqrt(A_i / pi) the area-equivalent radius (unequal sizes). The power bisector
// of two touching discs is their common tangent line, so each grain lies in its own
// cell (up to the polygon's corners). Each cell is computed exactly as the domain
// polygon clipped by the half-planes
//   2 (c_j - c_i) . x <= |c_j|^2 - |c_i|^2 - w_j + w_i
// of its neighbours j in the Delaunay / regular triangulation (CGAL, exact predicates):
// a cell's boundary edges are dual to the triangulation's edges, so the other sites
// cannot cut it. This handles bounded and unbounded cells alike, needs no mirror
// points, and the clipped cells tile the domain (sum of cell areas = its area to rounding).
//
// Porosities:
//   per particle  n_i = 1 - A_i / |V_i|;
//   global        n = 1 - sum_i A_i / A_domain,  A_domain = (xmax - xmin)(ymax - ymin) for the box;
//   void ratio    e = n / (1 - n)  (global and per particle).
// A_i is the polygon's area (shoelace), not clipped to the box: a grain that penetrates
// a plate by the contact penalty's overlap counts whole.
#pragma once

#include <cstddef>
#include <vector>

#include "dda/analysis/snapshot.h"

namespace dda::analysis {

enum class CellWeighting {
  automatic,  // power cells if the radii differ by more than equal_size_tolerance, else Voronoi
  voronoi,    // plain Voronoi (Delaunay dual), w_i = 0
  power,      // power diagram (regular triangulation dual), w_i = r_i^2
};

struct VoronoiOptions {
  CellWeighting weighting = CellWeighting::automatic;
  // Relative spread (r_max - r_min) / r_max below which sizes count as equal.
  double equal_size_tolerance = 1e-9;
  // The domain the cells tile: a convex polygon, counter-clockwise, as flat x0,y0,x1,y1,...
  // (m, at least 3 vertices). Empty: the snapshot's box. convex_hull_domain(snapshot) is the
  // particles' convex hull.
  std::vector<double> domain{};
};

struct VoronoiPorosity {
  bool weighted = false;             // true if power cells were used
  // Clipped cells as counter-clockwise polygons in CSR layout: vertex k of cell i is
  // (cell_xy[2*(cell_begin[i]+k)], cell_xy[2*(cell_begin[i]+k)+1]). An empty cell (a hidden
  // site of the power diagram) has no vertices.
  std::vector<int> cell_begin{0};    // #particles+1
  std::vector<double> cell_xy;       // m
  std::vector<double> cell_area;     // #particles |V_i| (m^2)
  std::vector<double> particle_area; // #particles A_i (m^2)
  std::vector<double> porosity;      // #particles n_i = 1 - A_i/|V_i| (NaN for an empty cell)
  std::vector<double> void_ratio;    // #particles e_i = n_i/(1 - n_i) = |V_i|/A_i - 1
  double box_area = 0;               // A_domain (m^2): the box's area, or the given domain's
  double solid_area = 0;             // sum A_i (m^2)
  double cell_area_sum = 0;          // sum |V_i| (m^2); equals box_area to rounding
  double global_porosity = 0;        // n = 1 - solid_area / box_area (the domain's area)
  double global_void_ratio = 0;      // e = n / (1 - n)
};

// Cells and porosities of a snapshot. Throws std::invalid_argument if the snapshot is
// invalid, a centroid lies outside the domain (naming the particle), two centroids coincide,
// the domain is not a convex counter-clockwise polygon (naming the vertex), or options are
// out of range.
VoronoiPorosity voronoi_porosity(const Snapshot& snapshot, const VoronoiOptions& options = {});

// The convex hull of every particle vertex of `snapshot`, counter-clockwise, as flat
// x0,y0,x1,y1,... (m): the domain of a scene without a box (CGAL::convex_hull_2). The cells then
// tile the grains' own outline, and the global porosity counts no void outside it.
std::vector<double> convex_hull_domain(const Snapshot& snapshot);

// Porosity n from the void ratio and back: e = n / (1 - n), n = e / (1 + e).
inline double void_ratio_from_porosity(double n) { return n / (1.0 - n); }
inline double porosity_from_void_ratio(double e) { return e / (1.0 + e); }

}  // namespace dda::analysis
