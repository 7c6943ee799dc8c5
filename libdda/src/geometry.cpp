// SPDX-License-Identifier: MIT
#include "dda/geometry.h"
#include "crossing_edges.h"

#include <boost/geometry.hpp>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

namespace dda {

PolygonMoments polygon_moments(const double* xy, int count) {
  PolygonMoments m;
  if (count < 3) return m;
  // Pass 1: area and centroid, relative to vertex 0 to keep round-off small.
  const double ox = xy[0], oy = xy[1];
  double area2 = 0, cx6 = 0, cy6 = 0;
  for (int k = 0; k < count; ++k) {
    const int k1 = (k + 1) % count;
    const double x0 = xy[2 * k] - ox, y0 = xy[2 * k + 1] - oy;
    const double x1 = xy[2 * k1] - ox, y1 = xy[2 * k1 + 1] - oy;
    const double c = x0 * y1 - x1 * y0;  // twice the signed area of (o, v_k, v_k+1)
    area2 += c;
    cx6 += (x0 + x1) * c;
    cy6 += (y0 + y1) * c;
  }
  m.area = area2 / 2;
  if (area2 == 0) return m;
  m.centroid = Vec2(ox + cx6 / (3 * area2), oy + cy6 / (3 * area2));
  // Pass 2: central second moments, integrating triangles (centroid, v_k, v_k+1):
  //   int X^2 = sum c (X0^2 + X0 X1 + X1^2) / 12, int XY = sum c (2 X0 Y0 + X0 Y1 + X1 Y0 + 2 X1 Y1) / 24
  double sxx = 0, syy = 0, sxy = 0;
  for (int k = 0; k < count; ++k) {
    const int k1 = (k + 1) % count;
    const double x0 = xy[2 * k] - m.centroid.x(), y0 = xy[2 * k + 1] - m.centroid.y();
    const double x1 = xy[2 * k1] - m.centroid.x(), y1 = xy[2 * k1 + 1] - m.centroid.y();
    const double c = x0 * y1 - x1 * y0;
    sxx += c * (x0 * x0 + x0 * x1 + x1 * x1);
    syy += c * (y0 * y0 + y0 * y1 + y1 * y1);
    sxy += c * (2 * x0 * y0 + x0 * y1 + x1 * y0 + 2 * x1 * y1);
  }
  m.sxx = sxx / 12;
  m.syy = syy / 12;
  m.sxy = sxy / 24;
  return m;
}

PolygonMoments polygon_moments(const std::vector<Vec2>& v) {
  std::vector<double> flat(2 * v.size());
  for (size_t k = 0; k < v.size(); ++k) {
    flat[2 * k] = v[k].x();
    flat[2 * k + 1] = v[k].y();
  }
  return polygon_moments(flat.data(), static_cast<int>(v.size()));
}

double signed_area(const std::vector<Vec2>& v) {
  double a2 = 0;
  for (size_t k = 0; k < v.size(); ++k) a2 += cross(v[k], v[(k + 1) % v.size()]);
  return a2 / 2;
}

namespace {
// True when closed segments p0p1 and q0q1 share a point.
bool segments_intersect(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  auto orient = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    const double v = cross(b - a, c - a);
    return (v > 0) - (v < 0);
  };
  auto on_segment = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
  };
  const int o1 = orient(p0, p1, q0), o2 = orient(p0, p1, q1);
  const int o3 = orient(q0, q1, p0), o4 = orient(q0, q1, p1);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_segment(p0, p1, q0)) return true;
  if (o2 == 0 && on_segment(p0, p1, q1)) return true;
  if (o3 == 0 && on_segment(q0, q1, p0)) return true;
  if (o4 == 0 && on_segment(q0, q1, p1)) return true;
  return false;
}

int orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double v = cross(b - a, c - a);
  return (v > 0) - (v < 0);
}
bool lex_less(const Vec2& p, const Vec2& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); }
}  // namespace

// A pair of non-adjacent edges of the closed polygon `v` that share a point (edge k runs from
// vertex k to k + 1), as (i, j) with i < j, or (-1, -1) when there is none. Shamos-Hoey
// sweep, O(n log n): edges enter and leave an ordered status at their lexicographically
// first and last endpoints, and only neighbours in the status are tested, which finds a
// crossing if there is one (the leftmost crossing's edges are neighbours just before it).
// Adjacent edges meet only at their shared vertex once collinear neighbours are refused,
// which validate_polygon does before calling this.
std::pair<int, int> crossing_edges(const std::vector<Vec2>& v, SweepWork* work) {
  SweepWork local;
  SweepWork& count = work ? *work : local;
  const int n = static_cast<int>(v.size());
  struct Edge {
    Vec2 a, b;  // a before b lexicographically
    int id;
  };
  std::vector<Edge> edges(n);
  for (int k = 0; k < n; ++k) {
    Vec2 p = v[k], q = v[(k + 1) % n];
    if (lex_less(q, p)) std::swap(p, q);
    edges[k] = {p, q, k};
  }
  // s below t, for two edges that are both in the status (they do not cross, or the sweep
  // would have stopped): the one that entered later is placed by its first endpoint against
  // the other's line, by its second endpoint when the first lies on that line.
  auto below = [&](int s_id, int t_id) {
    ++count.order_comparisons;
    if (s_id == t_id) return false;
    const Edge& s = edges[s_id];
    const Edge& t = edges[t_id];
    const bool t_later = !lex_less(t.a, s.a) && !(t.a == s.a && t_id < s_id);
    const Edge& first = t_later ? s : t;
    const Edge& later = t_later ? t : s;
    int o = orientation(first.a, first.b, later.a);
    if (o == 0) o = orientation(first.a, first.b, later.b);
    if (o == 0) o = later.id > first.id ? 1 : -1;  // collinear overlap: any fixed order
    // o > 0: `later` is above `first`.
    return t_later ? o > 0 : o < 0;
  };
  auto adjacent = [n](int i, int j) {
    const int d = std::abs(i - j);
    return d == 1 || d == n - 1;
  };
  std::pair<int, int> found{-1, -1};
  auto test = [&](int i, int j) {
    if (found.first >= 0 || i == j || adjacent(i, j)) return;
    ++count.segment_tests;
    if (segments_intersect(edges[i].a, edges[i].b, edges[j].a, edges[j].b)) found = {std::min(i, j), std::max(i, j)};
  };
  struct Event {
    Vec2 p;
    bool leaves;
    int id;
  };
  std::vector<Event> events;
  events.reserve(2 * n);
  for (const Edge& e : edges) {
    events.push_back({e.a, false, e.id});
    events.push_back({e.b, true, e.id});
  }
  // By point; at one point edges enter before others leave, so that edges meeting there are
  // in the status together and get tested.
  std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) {
    if (x.p != y.p) return lex_less(x.p, y.p);
    if (x.leaves != y.leaves) return !x.leaves;
    return x.id < y.id;
  });
  std::set<int, decltype(below)> status(below);
  std::vector<std::set<int, decltype(below)>::iterator> where(n, status.end());
  for (const Event& e : events) {
    if (!e.leaves) {
      const auto it = status.insert(e.id).first;
      where[e.id] = it;
      if (it != status.begin()) test(*std::prev(it), e.id);
      if (std::next(it) != status.end()) test(*std::next(it), e.id);
    } else {
      const auto it = where[e.id];
      if (it == status.end()) continue;
      if (it != status.begin() && std::next(it) != status.end()) test(*std::prev(it), *std::next(it));
      status.erase(it);
      where[e.id] = status.end();
    }
    if (found.first >= 0) return found;
  }
  return found;
}

std::string validate_polygon(const std::vector<Vec2>& v, double min_edge) {
  std::ostringstream msg;
  const int n = static_cast<int>(v.size());
  if (n < 3) {
    msg << "has " << n << " vertices; a block needs at least 3";
    return msg.str();
  }
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(v[k].x()) || !std::isfinite(v[k].y())) {
      msg << "vertex " << k << " is not finite (" << v[k].x() << ", " << v[k].y() << ")";
      return msg.str();
    }
  }
  double extent = 0;
  for (int k = 0; k < n; ++k) extent = std::max(extent, (v[k] - v[0]).norm());
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    const double len = (v[k1] - v[k]).norm();
    if (len <= std::max(min_edge, 1e-12 * extent)) {
      msg << "vertices " << k << " and " << k1 << " coincide (edge length " << len << " m)";
      return msg.str();
    }
  }
  for (int k = 0; k < n; ++k) {
    const Vec2& a = v[(k + n - 1) % n];
    const Vec2& b = v[k];
    const Vec2& c = v[(k + 1) % n];
    const double s = std::abs(cross(b - a, c - b)) / ((b - a).norm() * (c - b).norm());
    if (s < 1e-9) {
      msg << "vertex " << k << " is collinear with its neighbours " << (k + n - 1) % n << " and "
          << (k + 1) % n;
      return msg.str();
    }
  }
  if (const auto [i, j] = crossing_edges(v); i >= 0) {
    msg << "is self-intersecting: edge " << i << "-" << (i + 1) % n << " crosses edge " << j << "-" << (j + 1) % n;
    return msg.str();
  }
  const double a = signed_area(v);
  if (a <= 0) {
    msg << "has clockwise vertex order (signed area " << a
        << " m^2): refused, not reordered; give the vertices counter-clockwise";
    return msg.str();
  }
  return "";
}

namespace {
// Whether the counter-clockwise polygon turns left (or goes straight) at every vertex.
bool convex(const std::vector<Vec2>& v) {
  const size_t n = v.size();
  for (size_t k = 0; k < n; ++k) {
    const Vec2 e = v[(k + 1) % n] - v[k], f = v[(k + 2) % n] - v[(k + 1) % n];
    if (e.x() * f.y() - e.y() * f.x() < 0) return false;
  }
  return true;
}

// The part of `subject` inside the convex counter-clockwise `clip` (Sutherland-Hodgman, one
// half-plane per edge of clip): its area and perimeter. A subject that only touches clip, its
// vertices on clip's edges up to rounding, leaves a polygon of no area.
PolygonOverlap clip_by_convex(const std::vector<Vec2>& subject, const std::vector<Vec2>& clip) {
  std::vector<Vec2> poly = subject, next;
  const size_t m = clip.size();
  for (size_t k = 0; k < m && !poly.empty(); ++k) {
    const Vec2 p = clip[k], e = clip[(k + 1) % m] - p;
    auto side = [&](const Vec2& x) { return e.x() * (x.y() - p.y()) - e.y() * (x.x() - p.x()); };  // >= 0: inside
    next.clear();
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec2& u = poly[i];
      const Vec2& w = poly[(i + 1) % poly.size()];
      const double su = side(u), sw = side(w);
      if (su >= 0) next.push_back(u);
      if ((su >= 0) != (sw >= 0)) next.push_back(u + (w - u) * (su / (su - sw)));
    }
    poly.swap(next);
  }
  PolygonOverlap out;
  if (poly.size() < 3) return out;
  // Two that touch leave a sliver of rounding (1e-18 m^2 for 20 mm grains): no area, else its
  // perimeter, as small, would make a mean width of millimetres.
  double extent = 0;
  for (const Vec2& v : clip) extent = std::max(extent, (v - clip[0]).norm());
  out.area = signed_area(poly);
  if (!(out.area > 1e-12 * extent * extent)) return PolygonOverlap{};
  for (size_t i = 0; i < poly.size(); ++i) out.perimeter += (poly[(i + 1) % poly.size()] - poly[i]).norm();
  return out;
}
}  // namespace

PolygonOverlap polygon_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  // A convex one clips the other directly: Boost.Geometry's overlay (1.74) returns the whole of
  // a block whose vertices lie on the other's edge up to rounding (a block resting on a rotated
  // plane: 1 m^2 for two that only touch), where clipping returns no area.
  if (convex(b)) return clip_by_convex(a, b);
  if (convex(a)) return clip_by_convex(b, a);
  namespace bg = boost::geometry;
  using Point = bg::model::d2::point_xy<double>;
  using Polygon = bg::model::polygon<Point, /*clockwise=*/false, /*closed=*/false>;
  auto to_polygon = [](const std::vector<Vec2>& v) {
    Polygon p;
    for (const Vec2& x : v) p.outer().emplace_back(x.x(), x.y());
    return p;
  };
  bg::model::multi_polygon<Polygon> common;
  bg::intersection(to_polygon(a), to_polygon(b), common);
  return {static_cast<double>(bg::area(common)), static_cast<double>(bg::perimeter(common))};
}

std::vector<Vec2> regular_polygon(int n, double circumradius, Vec2 center,
                                  double first_vertex_angle) {
  std::vector<Vec2> v;
  v.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double a = first_vertex_angle + 2 * kPi * k / n;
    v.emplace_back(center.x() + circumradius * std::cos(a), center.y() + circumradius * std::sin(a));
  }
  return v;
}

std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

std::vector<Vec2> rotated(std::vector<Vec2> v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  for (Vec2& p : v) p = Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
  return v;
}

}  // namespace dda
