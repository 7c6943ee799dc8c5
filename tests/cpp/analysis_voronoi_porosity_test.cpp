// SPDX-License-Identifier: MIT
// Voronoi / power-cell porosity (dda/analysis/voronoi_porosity.h) against closed forms:
// periodic square and triangular lattices of regular n-gons, tilings (porosity 0), a
// two-particle power diagram, and the box-area identity on a random polydisperse packing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dda/analysis/voronoi_porosity.h"

namespace da = dda::analysis;

namespace {

constexpr double pi = std::numbers::pi;

double ngon_area(int n, double R) { return 0.5 * n * R * R * std::sin(2 * pi / n); }

// Deterministic uniform numbers in [0, 1) (64-bit LCG, top 53 bits).
struct Lcg {
  std::uint64_t state;
  double operator()() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  }
};

// Square lattice m x k of n-gons, spacing s, box on the cell boundaries.
da::Snapshot square_lattice(int m, int k, double s, int n, double R, double first_vertex) {
  da::Snapshot snap;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < m; ++i) da::append_regular_polygon(snap, (i + 0.5) * s, (j + 0.5) * s, R, n, first_vertex);
  snap.box = {0.0, m * s, 0.0, k * s};
  return snap;
}

// Triangular lattice, horizontal rows spaced h = s sqrt(3)/2, odd rows shifted by s/2.
da::Snapshot triangular_lattice(int m, int k, double s, int n, double R, double first_vertex) {
  da::Snapshot snap;
  const double h = s * std::sqrt(3.0) / 2;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < m; ++i)
      da::append_regular_polygon(snap, (i + 0.5 + 0.5 * (j % 2)) * s, (j + 0.5) * h, R, n, first_vertex);
  snap.box = {0.0, (m + 0.5) * s, 0.0, k * h};
  return snap;
}

bool inside_convex(const da::VoronoiPorosity& v, std::size_t i, double x, double y, double tol) {
  const int b = v.cell_begin[i], e = v.cell_begin[i + 1];
  if (e - b < 3) return false;
  for (int k = b; k < e; ++k) {
    const int l = (k + 1 < e) ? k + 1 : b;
    const double ax = v.cell_xy[2 * k], ay = v.cell_xy[2 * k + 1];
    const double bx = v.cell_xy[2 * l], by = v.cell_xy[2 * l + 1];
    if ((bx - ax) * (y - ay) - (by - ay) * (x - ax) < -tol) return false;
  }
  return true;
}

}  // namespace

TEST(AnalysisVoronoiPorosity, SquareLatticeOf11GonsMatchesClosedForm) {
  const double s = 0.02, R = 0.45 * s;
  const da::Snapshot snap = square_lattice(7, 9, s, 11, R, pi / 2);
  const da::VoronoiPorosity v = da::voronoi_porosity(snap);
  EXPECT_FALSE(v.weighted);
  const double n_exact = 1.0 - ngon_area(11, R) / (s * s);  // cell area s^2
  for (std::size_t i = 0; i < snap.particle_count(); ++i) {
    EXPECT_NEAR(v.cell_area[i], s * s, 1e-12 * s * s) << i;
    EXPECT_NEAR(v.porosity[i], n_exact, 1e-12) << i;
    EXPECT_NEAR(v.void_ratio[i], n_exact / (1 - n_exact), 1e-12) << i;
  }
  EXPECT_NEAR(v.global_porosity, n_exact, 1e-12);
  EXPECT_NEAR(v.global_void_ratio, n_exact / (1 - n_exact), 1e-12);
  EXPECT_NEAR(v.cell_area_sum, v.box_area, 1e-12 * v.box_area);
}

TEST(AnalysisVoronoiPorosity, TriangularLatticeOf11GonsMatchesClosedForm) {
  const double s = 0.02, R = 0.45 * s;
  const int m = 8, k = 10;
  const da::Snapshot snap = triangular_lattice(m, k, s, 11, R, pi / 2);
  const da::VoronoiPorosity v = da::voronoi_porosity(snap);
  const double cell = std::sqrt(3.0) / 2 * s * s;  // hexagonal cell of the triangular lattice
  const double n_exact = 1.0 - ngon_area(11, R) / cell;
  int interior = 0;
  for (int j = 1; j + 1 < k; ++j)
    for (int i = 1; i + 1 < m; ++i) {
      const int p = j * m + i;
      EXPECT_NEAR(v.cell_area[p], cell, 1e-12 * cell) << p;
      EXPECT_NEAR(v.porosity[p], n_exact, 1e-12) << p;
      ++interior;
    }
  EXPECT_EQ(interior, 48);
  // Global porosity is the closed form 1 - N A / A_box whatever the boundary cells are.
  EXPECT_NEAR(v.global_porosity, 1.0 - m * k * ngon_area(11, R) / snap.box.area(), 1e-14);
  EXPECT_NEAR(v.cell_area_sum, v.box_area, 1e-12 * v.box_area);
}

TEST(AnalysisVoronoiPorosity, HexagonAndSquareTilingsHaveZeroPorosity) {
  // Hexagons of circumradius s/sqrt(3), first vertex up, tile the triangular lattice.
  {
    const double s = 1.0;
    const da::Snapshot snap = triangular_lattice(6, 8, s, 6, s / std::sqrt(3.0), pi / 2);
    const da::VoronoiPorosity v = da::voronoi_porosity(snap);
    for (int j = 1; j < 7; ++j)
      for (int i = 1; i < 5; ++i) EXPECT_NEAR(v.porosity[j * 6 + i], 0.0, 1e-12) << i << "," << j;
  }
  // Axis-aligned squares of side s fill the box: every cell and the whole box have n = 0.
  {
    const double s = 0.5;
    const da::Snapshot snap = square_lattice(5, 4, s, 4, s / std::sqrt(2.0), pi / 4);
    const da::VoronoiPorosity v = da::voronoi_porosity(snap);
    for (double n : v.porosity) EXPECT_NEAR(n, 0.0, 1e-12);
    EXPECT_NEAR(v.global_porosity, 0.0, 1e-12);
    EXPECT_NEAR(v.global_void_ratio, 0.0, 1e-12);
  }
}

TEST(AnalysisVoronoiPorosity, TwoParticlePowerDiagramMatchesClosedForm) {
  da::Snapshot snap;
  const double x1 = 0.25, x2 = 0.6;
  da::append_regular_polygon(snap, x1, 0.25, 0.1, 64, 0.0);
  da::append_regular_polygon(snap, x2, 0.25, 0.2, 64, 0.3);
  snap.box = {0.0, 1.0, 0.0, 0.5};
  const da::VoronoiPorosity v = da::voronoi_porosity(snap);
  ASSERT_TRUE(v.weighted);
  // Power bisector (x - x1)^2 - w1 = (x - x2)^2 - w2 with w = A/pi.
  const double w1 = da::particle_area(snap, 0) / pi, w2 = da::particle_area(snap, 1) / pi;
  const double xs = (x2 * x2 - x1 * x1 + w1 - w2) / (2 * (x2 - x1));
  EXPECT_NEAR(v.cell_area[0], xs * 0.5, 1e-15);
  EXPECT_NEAR(v.cell_area[1], (1 - xs) * 0.5, 1e-15);
  // Plain Voronoi puts the bisector at the midpoint instead.
  const da::VoronoiPorosity u = da::voronoi_porosity(snap, {.weighting = da::CellWeighting::voronoi});
  EXPECT_FALSE(u.weighted);
  EXPECT_NEAR(u.cell_area[0], 0.5 * (x1 + x2) * 0.5, 1e-15);
}

TEST(AnalysisVoronoiPorosity, RandomPolydisperseCellsTileTheBoxAndArePowerCells) {
  Lcg rng{12345};
  da::Snapshot snap;
  snap.box = {0.0, 0.3, 0.0, 0.4};
  std::vector<double> cx, cy, r;
  const double r0 = 0.01;
  int attempts = 0;
  while (cx.size() < 200 && attempts < 200000) {
    ++attempts;
    const double rad = r0 * (0.5 + rng());
    const double x = rad + (snap.box.xmax - 2 * rad) * rng(), y = rad + (snap.box.ymax - 2 * rad) * rng();
    bool free = true;
    for (std::size_t j = 0; j < cx.size() && free; ++j) free = std::hypot(x - cx[j], y - cy[j]) > rad + r[j];
    if (!free) continue;
    cx.push_back(x);
    cy.push_back(y);
    r.push_back(rad);
    da::append_regular_polygon(snap, x, y, rad, 16, 2 * pi * rng());
  }
  ASSERT_EQ(cx.size(), 200u);
  const da::VoronoiPorosity v = da::voronoi_porosity(snap);
  ASSERT_TRUE(v.weighted);
  EXPECT_NEAR(v.cell_area_sum, v.box_area, 1e-9 * v.box_area);
  const std::vector<double> area = da::particle_areas(snap);
  for (std::size_t i = 0; i < cx.size(); ++i) {
    EXPECT_TRUE(inside_convex(v, i, cx[i], cy[i], 0.0)) << "particle " << i << " outside its own cell";
    EXPECT_GT(v.porosity[i], 0.0);
  }
  // Brute force: a sample point belongs to the cell of the site with the least power distance.
  int checked = 0;
  for (int t = 0; t < 4000; ++t) {
    const double x = snap.box.xmax * rng(), y = snap.box.ymax * rng();
    std::size_t best = 0;
    double d1 = std::numeric_limits<double>::infinity(), d2 = d1;
    for (std::size_t i = 0; i < cx.size(); ++i) {
      const double p = (x - cx[i]) * (x - cx[i]) + (y - cy[i]) * (y - cy[i]) - area[i] / pi;
      if (p < d1) {
        d2 = d1;
        d1 = p;
        best = i;
      } else if (p < d2) {
        d2 = p;
      }
    }
    if (d2 - d1 < 1e-12) continue;  // on a bisector
    ++checked;
    EXPECT_TRUE(inside_convex(v, best, x, y, 1e-14)) << "sample (" << x << ", " << y << ") not in cell " << best;
  }
  EXPECT_GT(checked, 3900);
}

TEST(AnalysisVoronoiPorosity, UnboundedAndDegenerateConfigurations) {
  // One particle: its cell is the box.
  {
    da::Snapshot snap;
    da::append_regular_polygon(snap, 0.3, 0.2, 0.05, 11, pi / 2);
    snap.box = {0.0, 1.0, 0.0, 0.5};
    const da::VoronoiPorosity v = da::voronoi_porosity(snap);
    EXPECT_NEAR(v.cell_area[0], 0.5, 1e-15);
    EXPECT_NEAR(v.porosity[0], 1.0 - ngon_area(11, 0.05) / 0.5, 1e-14);
  }
  // Three collinear particles (a 1-D triangulation): vertical strips split at the midpoints.
  {
    da::Snapshot snap;
    for (double x : {0.1, 0.3, 0.7}) da::append_regular_polygon(snap, x, 0.25, 0.05, 11, pi / 2);
    snap.box = {0.0, 1.0, 0.0, 0.5};
    const da::VoronoiPorosity v = da::voronoi_porosity(snap);
    EXPECT_NEAR(v.cell_area[0], 0.2 * 0.5, 1e-15);
    EXPECT_NEAR(v.cell_area[1], 0.3 * 0.5, 1e-15);
    EXPECT_NEAR(v.cell_area[2], 0.5 * 0.5, 1e-15);
  }
  // A tiny grain at the centre of three big, overlapping ones has an empty power cell
  // (its weighted point is hidden in the regular triangulation): area 0, porosity NaN.
  // (With two sites a power cell is never empty: it is a half-plane.)
  {
    da::Snapshot snap;
    for (double t : {90.0, 210.0, 330.0})
      da::append_regular_polygon(snap, 0.5 + 0.2 * std::cos(t * pi / 180), 0.5 + 0.2 * std::sin(t * pi / 180), 0.25, 32,
                                 0.0);
    da::append_regular_polygon(snap, 0.5, 0.5, 0.01, 32, 0.0);
    snap.box = {0.0, 1.0, 0.0, 1.0};
    const da::VoronoiPorosity v = da::voronoi_porosity(snap);
    ASSERT_TRUE(v.weighted);
    EXPECT_EQ(v.cell_area[3], 0.0);
    EXPECT_EQ(v.cell_begin[4] - v.cell_begin[3], 0);
    EXPECT_TRUE(std::isnan(v.porosity[3]));
    EXPECT_NEAR(v.cell_area_sum, 1.0, 1e-15);
  }
}

TEST(AnalysisVoronoiPorosity, RejectsCentroidOutsideBoxAndCoincidentCentroids) {
  da::Snapshot snap;
  da::append_regular_polygon(snap, 0.3, 0.2, 0.05, 11, pi / 2);
  da::append_regular_polygon(snap, 1.3, 0.2, 0.05, 11, pi / 2);
  snap.box = {0.0, 1.0, 0.0, 0.5};
  EXPECT_THROW(da::voronoi_porosity(snap), std::invalid_argument);
  snap.centroid[2] = 0.3;
  EXPECT_THROW(da::voronoi_porosity(snap), std::invalid_argument);
}

TEST(AnalysisVoronoiPorosity, VoidRatioConversions) {
  // The paper's consolidated state: n = 19 % gives e = 0.2346 (the paper's 0.24). Its
  // residual e = 0.46 would be n = 31.5 %, not the 38 % it quotes (e = 0.613).
  EXPECT_NEAR(da::void_ratio_from_porosity(0.19), 0.19 / 0.81, 1e-15);
  EXPECT_NEAR(da::porosity_from_void_ratio(0.46), 0.46 / 1.46, 1e-15);
  EXPECT_NEAR(da::porosity_from_void_ratio(da::void_ratio_from_porosity(0.38)), 0.38, 1e-15);
}

// A domain other than the box: the box given as a polygon gives the box's cells; a triangle's
// cells tile the triangle; the convex hull of a tiling of squares is the tiling's outline
// (porosity 0); a domain that is not convex and counter-clockwise, or that leaves a centroid
// out, is refused by name.
TEST(AnalysisVoronoiPorosity, CellsTileAGivenConvexDomainOrTheConvexHull) {
  const da::Snapshot lattice = square_lattice(3, 3, 1.0, 11, 0.45, pi / 2);
  const da::VoronoiPorosity in_box = da::voronoi_porosity(lattice);
  da::VoronoiOptions as_polygon;
  as_polygon.domain = {0, 0, 3, 0, 3, 3, 0, 3};
  const da::VoronoiPorosity same = da::voronoi_porosity(lattice, as_polygon);
  EXPECT_EQ(same.box_area, 9.0);
  EXPECT_EQ(same.global_porosity, in_box.global_porosity);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(same.cell_area[i], in_box.cell_area[i]) << "particle " << i;

  da::VoronoiOptions triangle;
  triangle.domain = {-1, -1, 7, -1, -1, 7};  // contains every centroid (x + y <= 5 < 6)
  const da::VoronoiPorosity t = da::voronoi_porosity(lattice, triangle);
  EXPECT_DOUBLE_EQ(t.box_area, 32.0);
  EXPECT_NEAR(t.cell_area_sum, 32.0, 1e-12);
  EXPECT_NEAR(t.global_porosity, 1 - 9 * ngon_area(11, 0.45) / 32.0, 1e-15);

  da::Snapshot tiles;  // 2 x 2 unit squares, edge to edge
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) da::append_regular_polygon(tiles, i + 0.5, j + 0.5, std::sqrt(0.5), 4, pi / 4);
  tiles.box = {-5, 5, -5, 5};
  da::VoronoiOptions hull;
  hull.domain = da::convex_hull_domain(tiles);
  ASSERT_GE(hull.domain.size(), 8u);  // the 4 corners, and any edge midpoint rounding moved out
  const da::VoronoiPorosity h = da::voronoi_porosity(tiles, hull);
  EXPECT_NEAR(h.box_area, 4.0, 1e-12);
  EXPECT_NEAR(h.global_porosity, 0.0, 1e-12);
  EXPECT_NEAR(da::voronoi_porosity(tiles).global_porosity, 0.96, 1e-12);  // the 10 x 10 box

  auto refused = [&](const std::vector<double>& domain, const std::string& words) {
    da::VoronoiOptions o;
    o.domain = domain;
    try {
      da::voronoi_porosity(lattice, o);
      ADD_FAILURE() << "accepted a domain that should be refused: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused({0, 0, 0, 3, 3, 3, 3, 0}, "turns clockwise at vertex");        // clockwise
  refused({0, 0, 3, 0, 1.5, 1.5, 3, 3, 0, 3}, "turns clockwise at vertex 2");  // a notch
  refused({0, 0, 3, 0, 3, 2, 0, 2}, "centroid of particle 6");          // the top row left out
  refused({0, 0, 3, 0}, "at least 3 vertices");
  refused({0, 0, 3, 0, NAN, 3}, "vertex 2 is not finite");
}
