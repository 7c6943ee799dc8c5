// SPDX-License-Identifier: MIT
// Snapshot validation and basic geometry (dda/analysis/snapshot.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dda/analysis/analysis.h"  // the umbrella header must compile on its own

namespace da = dda::analysis;

namespace {

da::Snapshot two_squares() {
  da::Snapshot s;
  da::append_regular_polygon(s, 0.25, 0.5, 0.2, 4, std::numbers::pi / 4);
  da::append_regular_polygon(s, 0.75, 0.5, 0.2, 4, std::numbers::pi / 4);
  s.box = {0.0, 1.0, 0.0, 1.0};
  da::Contact c;
  c.a = 1;
  c.b = 0;
  c.px = 0.5;
  c.py = 0.5;
  c.nx = 1;
  c.ny = 0;
  c.normal_force = 10;
  c.state = 2;
  s.contacts.push_back(c);
  da::Contact w = c;
  w.a = 0;
  w.b = da::wall_bottom;
  w.nx = 0;
  w.ny = 1;
  s.contacts.push_back(w);
  return s;
}

// Expects validate to throw std::invalid_argument whose message contains `needle`.
void expect_invalid(const da::Snapshot& s, const std::string& needle) {
  try {
    da::validate(s);
    FAIL() << "no exception, expected one mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(AnalysisSnapshot, ValidSnapshotPasses) {
  const da::Snapshot s = two_squares();
  EXPECT_NO_THROW(da::validate(s));
  EXPECT_EQ(s.particle_count(), 2u);
}

TEST(AnalysisSnapshot, RegularPolygonAreaMatchesClosedForm) {
  // A = (n/2) R^2 sin(2 pi / n) for a regular n-gon of circumradius R.
  for (int n : {3, 4, 6, 11, 32}) {
    da::Snapshot s;
    const double R = 0.01;
    da::append_regular_polygon(s, 3.0, -2.0, R, n, std::numbers::pi / 2);
    const double exact = 0.5 * n * R * R * std::sin(2 * std::numbers::pi / n);
    // The vertices at |x| ~ 3 m carry rounding ~ 3 eps = 7e-16 m, i.e. 7e-14 of R: the
    // area is exact to that relative level (measured 3e-14).
    EXPECT_NEAR(da::particle_area(s, 0), exact, 1e-13 * exact) << n;
    EXPECT_NEAR(da::area_equivalent_radii(s)[0], std::sqrt(exact / std::numbers::pi), 1e-15) << n;
  }
}

TEST(AnalysisSnapshot, RejectsInconsistentSizes) {
  da::Snapshot s = two_squares();
  s.centroid.pop_back();
  expect_invalid(s, "centroid has size 3");
  s = two_squares();
  s.rotation_rad.push_back(0.0);
  expect_invalid(s, "rotation_rad has size 3");
  s = two_squares();
  s.vertex_begin.back() = 7;
  expect_invalid(s, "vertex_begin.back() is 7");  // 7 - 4 = 3 vertices is legal; the xy count is not
}

TEST(AnalysisSnapshot, RejectsVertexBeginMismatch) {
  da::Snapshot s = two_squares();
  s.xy.push_back(0.0);
  s.xy.push_back(0.0);
  expect_invalid(s, "vertex_begin.back() is 8 but xy holds 9 vertices");
  s = two_squares();
  s.vertex_begin = {0, 2, 8};
  expect_invalid(s, "particle 0 has 2 vertices");
}

TEST(AnalysisSnapshot, RejectsNonFiniteValues) {
  da::Snapshot s = two_squares();
  s.xy[5] = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(s, "xy[5]");
  s = two_squares();
  s.rotation_rad[1] = std::numeric_limits<double>::infinity();
  expect_invalid(s, "rotation_rad of particle 1");
  s = two_squares();
  s.centroid[0] = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(s, "centroid of particle 0");
  s = two_squares();
  s.contacts[0].normal_force = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(s, "contact 0");
}

TEST(AnalysisSnapshot, RejectsClockwiseParticle) {
  da::Snapshot s = two_squares();
  // Reverse the vertex order of particle 1.
  for (int k = 0; k < 2; ++k) {
    std::swap(s.xy[2 * (4 + k)], s.xy[2 * (7 - k)]);
    std::swap(s.xy[2 * (4 + k) + 1], s.xy[2 * (7 - k) + 1]);
  }
  expect_invalid(s, "particle 1 has signed area");
}

TEST(AnalysisSnapshot, RejectsBadContacts) {
  da::Snapshot s = two_squares();
  s.contacts[0].a = 2;
  expect_invalid(s, "contact 0 (a=2, b=0): particle a out of range");
  s = two_squares();
  s.contacts[1].b = -5;
  expect_invalid(s, "contact 1 (a=0, b=-5)");
  s = two_squares();
  s.contacts[0].b = 1;
  expect_invalid(s, "cannot touch itself");
  s = two_squares();
  s.contacts[0].nx = 2;
  expect_invalid(s, "normal has length 2");
  s = two_squares();
  s.contacts[1].state = 3;
  expect_invalid(s, "state 3");
}

TEST(AnalysisSnapshot, RejectsBadBox) {
  da::Snapshot s = two_squares();
  s.box.xmax = s.box.xmin;
  expect_invalid(s, "box xmin");
  s = two_squares();
  s.box.ymin = 2;
  expect_invalid(s, "box ymin");
}

TEST(AnalysisSnapshot, ClosedContactNeedsStateAndCompression) {
  da::Contact c;
  c.state = 2;
  c.normal_force = 1;
  EXPECT_TRUE(da::is_closed(c));
  c.state = 0;
  EXPECT_FALSE(da::is_closed(c));
  c.state = 1;
  c.normal_force = 0;
  EXPECT_FALSE(da::is_closed(c));
}
