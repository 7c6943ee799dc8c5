// SPDX-License-Identifier: MIT
// Branch vectors, orientation histogram, fabric tensor, coordination number and packing
// angle (dda/analysis/packing.h), checked on lattices and hand-made networks.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dda/analysis/packing.h"

namespace da = dda::analysis;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

// Closed contact from b to a (normal from b to a), force f.
da::Contact touch(const da::Snapshot& s, int a, int b, double f = 1.0, int state = 2) {
  da::Contact c;
  c.a = a;
  c.b = b;
  const double dx = s.centroid[2 * a] - s.centroid[2 * b], dy = s.centroid[2 * a + 1] - s.centroid[2 * b + 1];
  const double d = std::hypot(dx, dy);
  c.nx = dx / d;
  c.ny = dy / d;
  c.px = 0.5 * (s.centroid[2 * a] + s.centroid[2 * b]);
  c.py = 0.5 * (s.centroid[2 * a + 1] + s.centroid[2 * b + 1]);
  c.normal_force = f;
  c.state = state;
  return c;
}

// Particles at the given centres (11-gons of circumradius 0.4 s), all pairs at distance
// s (to 1e-9 s) in contact.
da::Snapshot lattice(const std::vector<std::pair<double, double>>& centres, double s) {
  da::Snapshot snap;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (auto [x, y] : centres) {
    da::append_regular_polygon(snap, x, y, 0.4 * s, 11, pi / 2);
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  }
  snap.box = {xmin - s, xmax + s, ymin - s, ymax + s};
  const int n = static_cast<int>(centres.size());
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < a; ++b) {
      const double d = std::hypot(centres[a].first - centres[b].first, centres[a].second - centres[b].second);
      if (std::abs(d - s) < 1e-9 * s) snap.contacts.push_back(touch(snap, a, b));
    }
  return snap;
}

// Triangular lattice with horizontal rows (the paper's consolidated layout), rotated by `turn`.
std::vector<std::pair<double, double>> triangular(int cols, int rows, double s, double turn = 0) {
  std::vector<std::pair<double, double>> c;
  const double h = s * std::sqrt(3.0) / 2;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const double x = (i + 0.5 * (j % 2)) * s, y = j * h;
      c.emplace_back(std::cos(turn) * x - std::sin(turn) * y, std::sin(turn) * x + std::cos(turn) * y);
    }
  return c;
}

// Square lattice at 45 deg to the axes (the paper's residual "diamond" layout).
std::vector<std::pair<double, double>> diamond(int cols, int rows, double s) {
  std::vector<std::pair<double, double>> c;
  const double r = s / std::sqrt(2.0);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) c.emplace_back((i - j) * r, (i + j) * r);
  return c;
}

da::BranchVector branch_at(double angle_deg) {
  da::BranchVector v;
  v.x = std::cos(angle_deg * deg);
  v.y = std::sin(angle_deg * deg);
  v.length = 1;
  v.orientation_rad = std::fmod(angle_deg * deg + pi, pi);
  return v;
}

}  // namespace

TEST(AnalysisPacking, BranchVectorsMergeContactsAndSkipOpenOnes) {
  da::Snapshot s = lattice({{0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}}, 1.0);
  ASSERT_EQ(s.contacts.size(), 3u);
  s.contacts.push_back(touch(s, 1, 0, 2.5));           // second contact of pair (0,1): merged
  s.contacts.push_back(touch(s, 2, 0, 0.0));           // zero force: not closed
  s.contacts[2].state = 0;                             // open: pair (1,2) or (0,2) disappears
  da::Contact wall = touch(s, 0, 1);
  wall.b = da::wall_bottom;
  s.contacts.push_back(wall);                          // walls are not branch vectors
  const std::vector<da::BranchVector> b = da::branch_vectors(s);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].a, 0);
  EXPECT_EQ(b[0].b, 1);
  EXPECT_EQ(b[0].contacts, 2);
  EXPECT_DOUBLE_EQ(b[0].normal_force, 3.5);
  EXPECT_DOUBLE_EQ(b[0].x, 1.0);
  EXPECT_DOUBLE_EQ(b[0].orientation_rad, 0.0);
  EXPECT_EQ(b[1].a, 0);
  EXPECT_EQ(b[1].b, 2);
  EXPECT_NEAR(b[1].orientation_rad, 60 * deg, 1e-12);
}

TEST(AnalysisPacking, HistogramOfTriangularLatticeHasThreePeaks) {
  const da::Snapshot s = lattice(triangular(6, 6, 0.02), 0.02);
  const std::vector<da::BranchVector> b = da::branch_vectors(s);
  // 6x6 rows of 6: horizontal pairs 6*5 = 30, inclined pairs 5 rows x (6 + 5) = 55, split
  // 30 at 60 deg / 25 at 120 deg or the reverse by row parity.
  ASSERT_EQ(b.size(), 85u);
  const da::OrientationHistogram h = da::orientation_histogram(b, 7);  // bin width 25.7 deg
  ASSERT_EQ(h.counts.size(), 7u);
  EXPECT_DOUBLE_EQ(h.edges_rad.front(), 0.0);
  EXPECT_DOUBLE_EQ(h.edges_rad.back(), pi);
  EXPECT_DOUBLE_EQ(h.total, 85.0);
  EXPECT_DOUBLE_EQ(h.counts[0], 30.0);                  // 0 deg
  EXPECT_DOUBLE_EQ(h.counts[2] + h.counts[4], 55.0);    // 60 deg in [51.4, 77.1), 120 deg in [102.9, 128.6)
  EXPECT_DOUBLE_EQ(h.counts[1] + h.counts[3] + h.counts[5] + h.counts[6], 0.0);
  const da::OrientationHistogram hf = da::orientation_histogram(b, 7, true);
  EXPECT_DOUBLE_EQ(hf.total, 85.0);  // unit forces
  EXPECT_THROW(da::orientation_histogram(b, 0), std::invalid_argument);
}

TEST(AnalysisPacking, FabricTensorClosedForms) {
  // Hexagonal star {0, 60, 120} and square {45, 135}: F = I/2, a = 0.
  for (const std::vector<double>& angles : {std::vector<double>{0, 60, 120}, std::vector<double>{45, 135}}) {
    std::vector<da::BranchVector> b;
    for (double a : angles) b.push_back(branch_at(a));
    const da::FabricTensor f = da::fabric_tensor(b);
    EXPECT_NEAR(f.xx, 0.5, 1e-15);
    EXPECT_NEAR(f.yy, 0.5, 1e-15);
    EXPECT_NEAR(f.xy, 0.0, 1e-15);
    EXPECT_NEAR(f.anisotropy, 0.0, 1e-14);
  }
  // {0, 0, 90}: F = diag(2/3, 1/3), a = 2 (1/3) / 1 = 2/3, major along x.
  {
    const std::vector<da::BranchVector> b = {branch_at(0), branch_at(0), branch_at(90)};
    const da::FabricTensor f = da::fabric_tensor(b);
    EXPECT_NEAR(f.major, 2.0 / 3.0, 1e-15);
    EXPECT_NEAR(f.minor, 1.0 / 3.0, 1e-15);
    EXPECT_NEAR(f.anisotropy, 2.0 / 3.0, 1e-15);
    EXPECT_NEAR(f.major_direction_rad, 0.0, 1e-15);
  }
  // All parallel at 30 deg: a = 2, major direction 30 deg; direction sign irrelevant.
  {
    const std::vector<da::BranchVector> b = {branch_at(30), branch_at(210)};
    const da::FabricTensor f = da::fabric_tensor(b);
    EXPECT_NEAR(f.anisotropy, 2.0, 1e-14);
    EXPECT_NEAR(f.major_direction_rad, 30 * deg, 1e-14);
    EXPECT_EQ(f.count, 2u);
  }
  EXPECT_EQ(da::fabric_tensor(std::vector<da::BranchVector>{}).count, 0u);
}

TEST(AnalysisPacking, CoordinationRemovesRattlersIteratively) {
  // Triangle 0-1-2, chain 2-3-4: 4 has one partner, then 3 has one: both are rattlers.
  da::Snapshot s = lattice({{0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}, {0.5, std::sqrt(3.0) / 2 + 1},
                            {0.5, std::sqrt(3.0) / 2 + 2}},
                           1.0);
  ASSERT_EQ(s.contacts.size(), 5u);
  da::Coordination c = da::coordination(s);
  EXPECT_EQ(c.particle_pairs, 5u);
  EXPECT_DOUBLE_EQ(c.z, 2.0 * 5 / 5);
  EXPECT_EQ(c.rattlers, 2u);
  EXPECT_TRUE(c.rattler[3] && c.rattler[4]);
  EXPECT_DOUBLE_EQ(c.z_no_rattlers, 2.0 * 3 / 3);
  // Particle 3 also presses on the left plate: with walls counted it keeps 2 partners after 4 goes.
  da::Contact w = touch(s, 3, 2);
  w.b = da::wall_left;
  w.nx = 1;
  w.ny = 0;
  s.contacts.push_back(w);
  s.contacts.push_back(w);  // a duplicate contact with the same plate counts once
  c = da::coordination(s);
  EXPECT_EQ(c.wall_pairs, 1u);
  EXPECT_EQ(c.rattlers, 1u);
  EXPECT_TRUE(c.rattler[4]);
  EXPECT_FALSE(c.rattler[3]);
  EXPECT_DOUBLE_EQ(c.z_with_walls, (2.0 * 5 + 1) / 5);
  EXPECT_DOUBLE_EQ(c.z_no_rattlers, 2.0 * 4 / 4);
  EXPECT_DOUBLE_EQ(c.z_no_rattlers_with_walls, (2.0 * 4 + 1) / 4);
  // Without walls, 3 is a rattler again.
  c = da::coordination(s, {.min_contacts = 2, .walls_count = false});
  EXPECT_EQ(c.rattlers, 2u);
}

TEST(AnalysisPacking, TriangularLatticeInteriorHasSixPartners) {
  const da::Snapshot s = lattice(triangular(7, 7, 1.0), 1.0);
  const da::Coordination c = da::coordination(s);
  EXPECT_EQ(c.rattlers, 0u);
  int six = 0;
  for (int p : c.partners) six += (p == 6);
  EXPECT_EQ(six, 5 * 5);  // rows 1..5, columns 1..5
}

TEST(AnalysisPacking, TriangularLatticeIsTriangularAtAnyOrientation) {
  for (double turn : {0.0, 17.0 * deg}) {
    const da::Snapshot s = lattice(triangular(7, 7, 0.02, turn), 0.02);
    const da::PackingAngles a = da::packing_angles(s);
    const da::PackingSummary sum = da::summarize(a);
    // Every particle with >= 3 contacts is triangular (an edge particle has gaps 60, 60, 240
    // or 60 x4 + 120: one open gap is allowed); only the two 2-contact corners are unclassified.
    EXPECT_EQ(sum.unclassified, 2u) << turn;
    EXPECT_EQ(sum.triangular, 47u) << turn;
    EXPECT_EQ(sum.square + sum.other, 0u) << turn;
    EXPECT_NEAR(sum.mean_median_gap_rad, 60 * deg, 1e-12) << turn;
    EXPECT_DOUBLE_EQ(sum.fraction_triangular, 1.0);
    if (turn == 0.0) {
      // Interior particle (row 3, column 3): upper neighbours at 60 and 120 deg, alpha = 30 deg.
      EXPECT_NEAR(a.axis_half_angle_rad[3 * 7 + 3], 30 * deg, 1e-12);
      EXPECT_EQ(a.gap_begin[3 * 7 + 4] - a.gap_begin[3 * 7 + 3], 6);
    }
  }
}

TEST(AnalysisPacking, DiamondLatticeIsSquareWithAlpha45) {
  const da::Snapshot s = lattice(diamond(6, 6, 0.02), 0.02);
  const da::PackingAngles a = da::packing_angles(s);
  const da::PackingSummary sum = da::summarize(a);
  EXPECT_EQ(sum.triangular + sum.other, 0u);
  EXPECT_EQ(sum.square, 36u - 4u);  // the 4 corners have 2 contacts
  EXPECT_NEAR(sum.mean_median_gap_rad, 90 * deg, 1e-12);
  // Interior: neighbours at 45, 135, 225, 315 deg; the gap containing +y is 90: alpha = 45.
  EXPECT_NEAR(a.axis_half_angle_rad[2 * 6 + 2], 45 * deg, 1e-12);
}

TEST(AnalysisPacking, ToleranceDecidesTheClass) {
  // One centre particle with six neighbours at 0, 60, 120, 180, 247, 300 deg: gaps
  // 60, 60, 60, 67, 53, 60.
  std::vector<std::pair<double, double>> c = {{0, 0}};
  for (double t : {0.0, 60.0, 120.0, 180.0, 247.0, 300.0}) c.emplace_back(std::cos(t * deg), std::sin(t * deg));
  const da::Snapshot s = lattice(c, 1.0);
  auto cls = [&](double tol_deg) { return da::packing_angles(s, {.tolerance_rad = tol_deg * deg}).classes[0]; };
  EXPECT_EQ(cls(7.5), da::PackingClass::triangular);  // |67-60| = 7 <= 7.5, |53-60| = 7
  EXPECT_EQ(cls(6.9), da::PackingClass::other);       // two gaps out: more than the one allowed
  const da::PackingAngles a = da::packing_angles(s);
  EXPECT_EQ(a.gap_begin[1] - a.gap_begin[0], 6);
  EXPECT_NEAR(a.median_gap_rad[0], 60 * deg, 1e-12);
  EXPECT_THROW(da::packing_angles(s, {.tolerance_rad = 15 * deg}), std::invalid_argument);
  EXPECT_THROW(da::packing_angles(s, {.tolerance_rad = 5 * deg, .min_contacts = 1}), std::invalid_argument);
}

TEST(AnalysisPacking, WallDirectionsAreOptional) {
  // A particle on the bottom plate with neighbours at 60 and 120 deg: k = 2 < 3 without the
  // plate; with it the directions are 60, 120, 270: gaps 60, 150, 150 -> other.
  std::vector<std::pair<double, double>> c = {{0, 0}, {0.5, std::sqrt(3.0) / 2}, {-0.5, std::sqrt(3.0) / 2}};
  da::Snapshot s = lattice(c, 1.0);
  da::Contact w = touch(s, 0, 1);
  w.b = da::wall_bottom;
  w.nx = 0;
  w.ny = 1;
  s.contacts.push_back(w);
  EXPECT_EQ(da::packing_angles(s).classes[0], da::PackingClass::unclassified);
  const da::PackingAngles a = da::packing_angles(s, {.include_walls = true});
  EXPECT_EQ(a.classes[0], da::PackingClass::other);
  ASSERT_EQ(a.gap_begin[1] - a.gap_begin[0], 3);
  EXPECT_NEAR(a.gaps_rad[0], 60 * deg, 1e-12);
  EXPECT_NEAR(a.gaps_rad[1], 150 * deg, 1e-12);
}
