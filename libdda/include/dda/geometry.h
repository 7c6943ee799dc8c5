// SPDX-License-Identifier: MIT
// Polygon geometry: moments by simplex (triangle-fan) integration, validation, regular
// n-gons, and Shi's displacement matrix T.
#pragma once
#include <string>
#include <vector>

#include "dda/types.h"

namespace dda {

// Area, centroid and central second moments of a polygon (per unit thickness).
//   area      S   = integral dA                       (m^2)
//   centroid  (x0, y0) = (Sx / S, Sy / S)             (m)
//   sxx, syy, sxy = integral of X^2, Y^2, X*Y dA with X = x - x0, Y = y - y0 (m^4)
struct PolygonMoments {
  double area = 0;
  Vec2 centroid = Vec2::Zero();
  double sxx = 0, syy = 0, sxy = 0;
};

// Moments of a simple polygon given by its vertices in counter-clockwise order.
//   xy: #V by 2 vertex coordinates (m), flat as x0, y0, x1, y1, ...; count = number of vertices.
// Each triangle (centroid, v_k, v_k+1) is integrated exactly, so the result is exact for
// any simple polygon, convex or concave. Clockwise input gives a negative area.
PolygonMoments polygon_moments(const double* xy, int count);
PolygonMoments polygon_moments(const std::vector<Vec2>& vertices);

// Signed area (m^2): positive for counter-clockwise vertices.
double signed_area(const std::vector<Vec2>& vertices);

// Checks that a vertex list is a valid DDA block: at least 3 vertices, all finite, no two
// consecutive vertices closer than min_edge (m), no three consecutive ones collinear, no two
// edges crossing, counter-clockwise order. Returns "" when valid, otherwise a message that
// names the offending vertex or edge (block index filled in by the caller).
std::string validate_polygon(const std::vector<Vec2>& vertices, double min_edge = 0.0);

// The intersection of two simple counter-clockwise polygons: its area (m^2) and perimeter (m),
// both 0 when they are disjoint or only touch. Clipped directly when either is convex (Boost's
// overlay takes a block resting on a rotated edge for one inside the other); two concave ones go
// through Boost.Geometry's overlay.
struct PolygonOverlap {
  double area = 0, perimeter = 0;
};
PolygonOverlap polygon_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

// Regular n-gon, counter-clockwise, centred at `center` (m), circumscribed radius R (m);
// the first vertex lies at angle `first_vertex_angle` (rad) from the x axis, pi/2 = straight up.
std::vector<Vec2> regular_polygon(int n, double circumradius, Vec2 center,
                                  double first_vertex_angle = kPi / 2);

// Axis-aligned rectangle [x0, x1] x [y0, y1] (m), counter-clockwise from (x0, y0).
std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1);
// The vertices rotated by `angle_rad` (counter-clockwise) about the origin.
std::vector<Vec2> rotated(std::vector<Vec2> vertices, double angle_rad);

// Shi's displacement matrix at offset (X, Y) = (x - x0, y - y0) from the block centroid:
//   [u, v]^T = T D,  T = [[1, 0, -Y, X, 0, Y/2], [0, 1, X, 0, Y, X/2]]
inline Mat26 displacement_matrix(double X, double Y) {
  Mat26 t;
  t << 1, 0, -Y, X, 0, Y / 2, 0, 1, X, 0, Y, X / 2;
  return t;
}

// z component of the cross product a x b.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace dda
