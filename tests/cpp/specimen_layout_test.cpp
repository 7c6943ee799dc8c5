// SPDX-License-Identifier: MIT
// Specimen layout options: the paper's default to the bit, the polygons' touching distances
// against their closed forms, overlaps refused, every variant inside its box.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dda/errors.h"
#include "dda/geometry.h"
#include "dda/specimen.h"

using namespace dda;

namespace {
// The paper's layout as it was built before the layout options: the reference for the bits.
Specimen reference_paper(const SpecimenLayout& l) {
  Specimen s;
  const double d = l.diameter, pitch = d * std::sqrt(3.0) / 2;
  for (int r = 0; r < l.rows; ++r) {
    const bool long_row = r % 2 == 0;
    const int count = long_row ? l.long_row : l.long_row - 1;
    const double x0 = long_row ? d / 2 : d;
    const double y = d / 2 + r * pitch;
    for (int c = 0; c < count; ++c)
      s.particles.push_back(regular_polygon(l.order, d / 2, Vec2(x0 + c * d, y), deg_to_rad(l.first_vertex_deg)));
  }
  s.width = l.long_row * d;
  s.height = d + (l.rows - 1) * pitch;
  return s;
}
void expect_same_bits(const Specimen& a, const Specimen& b) {
  ASSERT_EQ(a.count(), b.count());
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (int i = 0; i < a.count(); ++i)
    for (size_t k = 0; k < a.particles[i].size(); ++k) {
      ASSERT_EQ(a.particles[i][k].x(), b.particles[i][k].x()) << "grain " << i << " vertex " << k;
      ASSERT_EQ(a.particles[i][k].y(), b.particles[i][k].y()) << "grain " << i << " vertex " << k;
    }
}
// Inside to round-off: a first vertex straight up ends at y_c + R, which is the box's top.
void expect_inside_box(const Specimen& s) {
  const double eps = 1e-15;
  for (int i = 0; i < s.count(); ++i)
    for (const Vec2& v : s.particles[i]) {
      EXPECT_GE(v.x(), -eps) << "grain " << i;
      EXPECT_GE(v.y(), -eps) << "grain " << i;
      EXPECT_LE(v.x(), s.width + eps) << "grain " << i;
      EXPECT_LE(v.y(), s.height + eps) << "grain " << i;
    }
}
void expect_refused(const SpecimenLayout& l, const std::string& word) {
  try {
    paper_specimen(l);
    FAIL() << "accepted a layout that should name " << word;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(SpecimenLayout, CirclesLayoutIsThePapersToTheBit) {
  SpecimenLayout circles;
  circles.closed_lattice = false;
  expect_same_bits(paper_specimen(circles), reference_paper(circles));
  SpecimenLayout two_mm = layout_filling(0.100, 0.193, 0.002);
  two_mm.closed_lattice = false;
  expect_same_bits(paper_specimen(two_mm), reference_paper(two_mm));
  SpecimenLayout explicit_d;
  explicit_d.spacing = 0.02;  // spacing d given explicitly: the same specimen, closed or not
  explicit_d.row_pitch = 0.02 * std::sqrt(3.0) / 2;
  expect_same_bits(paper_specimen(explicit_d), reference_paper(circles));
}

TEST(SpecimenLayout, DefaultIsTheClosedLatticeWithItsClearance) {
  const SpecimenLayout l = resolved_layout(SpecimenLayout{});
  const double grow = 1 + SpecimenLayout{}.closure_clearance;
  EXPECT_NEAR(l.spacing, 0.02 * std::cos(kPi / 22) * grow, 1e-15);  // vertex to vertex along a row
  SpecimenLayout at_spacing;
  at_spacing.spacing = l.spacing;
  EXPECT_NEAR(l.row_pitch, lattice_touching(at_spacing).pitch * grow, 1e-15);
  const Specimen s = paper_specimen();
  EXPECT_EQ(s.count(), 50);
  EXPECT_EQ(deepest_overlap(s).depth, 0);
  EXPECT_NEAR(s.width, 4 * l.spacing + 0.02, 1e-15);
  EXPECT_NEAR(s.height, 10 * l.row_pitch + 0.02, 1e-15);
  // Without the clearance the grains touch: the layout is at the overlap limit.
  SpecimenLayout tight;
  tight.closure_clearance = 0;
  EXPECT_LT(deepest_overlap(paper_specimen(tight)).depth, 1e-9 * 0.02);
  SpecimenLayout bad;
  bad.closure_clearance = -1;
  EXPECT_THROW(paper_specimen(bad), InputError);
}

TEST(SpecimenLayout, TouchingDistancesOfTheElevenGon) {
  const double R = 0.01, c = std::cos(kPi / 11);
  // A vertex along the bond meets the edge opposite the other grain's vertex: R (1 + cos(pi/n)).
  EXPECT_NEAR(touching_distance(11, R, 0, 0, 0), R * (1 + c), 1e-15);
  // Turned by pi/n the other grain points a vertex back: vertex to vertex, 2 R.
  EXPECT_NEAR(touching_distance(11, R, 0, kPi / 11, 0), 2 * R, 1e-15);
  // An edge normal along the bond and the mirror image's edge facing it: 2 R cos(pi/n).
  EXPECT_NEAR(touching_distance(11, R, -kPi / 11, 0, 0), 2 * R * c, 1e-15);
  // The paper's grains (first vertex up) along a row: the vertices 8.2 deg below the horizontal
  // meet, 2 R cos(pi / 22) (the vertex at pi/2 + 3 (2 pi / 11) is pi/22 from the horizontal).
  EXPECT_NEAR(touching_distance(11, R, kPi / 2, kPi / 2, 0), 2 * R * std::cos(kPi / 22), 1e-15);
}

TEST(SpecimenLayout, TouchingLatticeOfThePapersOrientation) {
  const LatticeTouching t = lattice_touching(SpecimenLayout{});
  EXPECT_NEAR(t.row_spacing, 0.02 * std::cos(kPi / 22), 1e-15);
  EXPECT_GE(t.uniform_spacing, t.row_spacing - 1e-15);  // the row bond is the tightest
  EXPECT_LT(t.pitch, 0.02 * std::sqrt(3.0) / 2);         // at spacing d the rows can come closer
  SpecimenLayout l;
  l.spacing = t.uniform_spacing;
  EXPECT_NO_THROW(paper_specimen(l));
  l.row_pitch = lattice_touching(l).pitch;  // every bond touches
  const Specimen s = paper_specimen(l);
  EXPECT_LT(deepest_overlap(s).depth, 1e-9 * 0.02);
  expect_inside_box(s);
  l.row_pitch *= 0.999;
  expect_refused(l, "overlap");
  l.row_pitch = 0;
  l.spacing = 0.999 * t.row_spacing;
  expect_refused(l, "overlap");
}

TEST(SpecimenLayout, FacedTurnsPutVerticesAgainstEdges) {
  SpecimenLayout l;
  l.orientation = OrientationPattern::Faced;
  // The best pair of row turns found: rows turned by pi/22 and 3 pi/22 from straight up, so that
  // every bond along a row is vertex to edge, R (1 + cos(pi/11)), and the bonds between rows
  // (a grain and its mirror image) are closer still.
  const auto [a, b] = faced_orientation(11, kPi / 2);
  EXPECT_NEAR(a, kPi / 22, 1e-12);
  EXPECT_NEAR(b, 3 * kPi / 22, 1e-12);
  const LatticeTouching t = lattice_touching(l);
  EXPECT_NEAR(t.uniform_spacing, 0.01 * (1 + std::cos(kPi / 11)), 1e-15);
  l.spacing = t.uniform_spacing;
  expect_inside_box(paper_specimen(l));
  // Between mirror images the two bonds of a hollow differ, so a shift off the middle lowers the
  // rows onto both: a lower pitch than at spacing / 2, and the shifted lattice is overlap-free.
  l.spacing = t.row_spacing;
  const LatticeTouching at_row = lattice_touching(l);
  EXPECT_LT(at_row.shifted_pitch, at_row.pitch - 1e-5);
  EXPECT_NE(at_row.best_shift, l.spacing / 2);
  l.row_shift = at_row.best_shift;
  l.row_pitch = at_row.shifted_pitch;
  const Specimen s = paper_specimen(l);
  EXPECT_LT(deepest_overlap(s).depth, 1e-9 * 0.02);
  expect_inside_box(s);
  EXPECT_NEAR(lattice_touching(l).pitch, at_row.shifted_pitch, 1e-15);
}

TEST(SpecimenLayout, VariantsStayInTheirBox) {
  SpecimenLayout l;
  l.closed_lattice = false;  // jitters on a touching lattice overlap, and are refused
  l.orientation = OrientationPattern::AlternateRows;
  l.odd_row = 5;
  l.position_jitter = 1e-5;
  l.orientation_jitter_deg = 2;
  l.seed = 7;
  const Specimen s = paper_specimen(l);
  EXPECT_EQ(s.count(), 55);
  EXPECT_NEAR(s.width, 4.5 * 0.02 + 0.02 + 2e-5, 1e-15);
  expect_inside_box(s);
  // The same seed gives the same specimen, another seed another one.
  expect_same_bits(paper_specimen(l), s);
  l.seed = 8;
  EXPECT_NE(paper_specimen(l).particles[3][0].x(), s.particles[3][0].x());
}

TEST(SpecimenLayout, BadFieldsAreNamed) {
  SpecimenLayout l;
  l.spacing = -0.01;
  expect_refused(l, "spacing");
  l = {};
  l.row_pitch = 0.05;
  expect_refused(l, "row_pitch");
  l = {};
  l.odd_row = 3;
  expect_refused(l, "odd_row");
  l = {};
  l.position_jitter = 1e-3;
  expect_refused(l, "position_jitter");
  l = {};
  l.orientation_jitter_deg = 20;
  expect_refused(l, "orientation_jitter_deg");
  l = {};
  l.row_shift = 0.02;
  expect_refused(l, "row_shift");
}
