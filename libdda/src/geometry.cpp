#include "dda/geometry.h"

#include <boost/geometry.hpp>
#include <cmath>
#include <sstream>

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
}  // namespace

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
  for (int i = 0; i < n; ++i) {
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_intersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n])) {
        msg << "is self-intersecting: edge " << i << "-" << (i + 1) % n << " crosses edge " << j
            << "-" << (j + 1) % n;
        return msg.str();
      }
    }
  }
  const double a = signed_area(v);
  if (a <= 0) {
    msg << "has clockwise vertex order (signed area " << a
        << " m^2): refused, not reordered; give the vertices counter-clockwise";
    return msg.str();
  }
  return "";
}

PolygonOverlap polygon_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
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

std::vector<Vec2> rotated(std::vector<Vec2> v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (Vec2& p : v) p = Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
  return v;
}

}  // namespace dda
