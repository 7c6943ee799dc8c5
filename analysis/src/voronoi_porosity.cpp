// SPDX-License-Identifier: MIT
#include "dda/analysis/voronoi_porosity.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dda/analysis/neighbours.h"

namespace dda::analysis {
namespace {

struct Pt {
  double x, y;
};

// Keep the part of the convex polygon `poly` with  a x + b y <= c  (Sutherland-Hodgman
// for one half-plane). Coordinates are relative to the cell's own site, so that the
// products stay well conditioned far from the origin.
void clip(std::vector<Pt>& poly, double a, double b, double c, std::vector<Pt>& scratch) {
  scratch.clear();
  const std::size_t n = poly.size();
  if (n == 0) return;
  for (std::size_t k = 0; k < n; ++k) {
    const Pt& p = poly[k];
    const Pt& q = poly[(k + 1) % n];
    const double fp = a * p.x + b * p.y - c;
    const double fq = a * q.x + b * q.y - c;
    const bool in_p = fp <= 0, in_q = fq <= 0;
    if (in_p) scratch.push_back(p);
    if (in_p != in_q) {
      const double t = fp / (fp - fq);  // fp and fq have opposite signs: 0 <= t <= 1
      scratch.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
    }
  }
  poly.swap(scratch);
}

double polygon_area(const std::vector<Pt>& poly) {
  double twice = 0;
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Pt& p = poly[k];
    const Pt& q = poly[(k + 1) % n];
    twice += p.x * q.y - q.x * p.y;
  }
  return 0.5 * twice;
}

// The domain as points: the given convex polygon, checked, or the box's rectangle.
std::vector<Pt> domain_polygon(const Snapshot& s, const std::vector<double>& flat) {
  if (flat.empty()) {
    const Box& b = s.box;
    return {{b.xmin, b.ymin}, {b.xmax, b.ymin}, {b.xmax, b.ymax}, {b.xmin, b.ymax}};
  }
  if (flat.size() % 2 != 0 || flat.size() < 6)
    throw std::invalid_argument("voronoi_porosity: domain needs x, y pairs of at least 3 vertices, got " +
                                std::to_string(flat.size()) + " numbers");
  std::vector<Pt> poly;
  for (std::size_t k = 0; k < flat.size(); k += 2) {
    if (!std::isfinite(flat[k]) || !std::isfinite(flat[k + 1]))
      throw std::invalid_argument("voronoi_porosity: domain vertex " + std::to_string(k / 2) + " is not finite");
    poly.push_back({flat[k], flat[k + 1]});
  }
  const std::size_t m = poly.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Pt& p = poly[k];
    const Pt& q = poly[(k + 1) % m];
    const Pt& r = poly[(k + 2) % m];
    // Clockwise beyond rounding: a hull's nearly collinear vertices may turn by 1e-16 either way.
    const double turn = (q.x - p.x) * (r.y - q.y) - (q.y - p.y) * (r.x - q.x);
    if (turn < -1e-12 * std::hypot(q.x - p.x, q.y - p.y) * std::hypot(r.x - q.x, r.y - q.y))
      throw std::invalid_argument("voronoi_porosity: the domain turns clockwise at vertex " + std::to_string((k + 1) % m) +
                                  ": it must be convex and counter-clockwise");
  }
  if (!(polygon_area(poly) > 0)) throw std::invalid_argument("voronoi_porosity: the domain has no area");
  return poly;
}

// Whether p lies in the convex counter-clockwise polygon (its boundary included).
bool inside(const std::vector<Pt>& poly, double x, double y) {
  const std::size_t m = poly.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Pt& p = poly[k];
    const Pt& q = poly[(k + 1) % m];
    if ((q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x) < 0) return false;
  }
  return true;
}

}  // namespace

std::vector<double> convex_hull_domain(const Snapshot& s) {
  validate(s);
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_2> points, hull;
  for (std::size_t k = 0; k + 1 < s.xy.size(); k += 2) points.emplace_back(s.xy[k], s.xy[k + 1]);
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull));  // counter-clockwise
  std::vector<double> out;
  for (const K::Point_2& p : hull) out.insert(out.end(), {p.x(), p.y()});
  return out;
}

VoronoiPorosity voronoi_porosity(const Snapshot& s, const VoronoiOptions& options) {
  validate(s);
  if (!(options.equal_size_tolerance >= 0))
    throw std::invalid_argument("voronoi_porosity: equal_size_tolerance must be >= 0");
  const std::size_t n = s.particle_count();
  const std::vector<Pt> domain = domain_polygon(s, options.domain);
  const char* where = options.domain.empty() ? "the box" : "the domain";
  for (std::size_t i = 0; i < n; ++i) {
    const double x = s.centroid[2 * i], y = s.centroid[2 * i + 1];
    if (!inside(domain, x, y))
      throw std::invalid_argument("voronoi_porosity: centroid of particle " + std::to_string(i) + " (" +
                                  std::to_string(x) + ", " + std::to_string(y) + ") lies outside " + where);
  }

  VoronoiPorosity out;
  out.particle_area = particle_areas(s);
  std::vector<double> weight(n, 0.0);
  if (n > 0) {
    bool weighted = options.weighting == CellWeighting::power;
    if (options.weighting == CellWeighting::automatic) {
      double rmin = std::numeric_limits<double>::infinity(), rmax = 0;
      for (double a : out.particle_area) {
        const double r = std::sqrt(a / std::numbers::pi);
        rmin = std::min(rmin, r);
        rmax = std::max(rmax, r);
      }
      weighted = (rmax - rmin) > options.equal_size_tolerance * rmax;
    }
    out.weighted = weighted;
    if (weighted)
      for (std::size_t i = 0; i < n; ++i) weight[i] = out.particle_area[i] / std::numbers::pi;  // r_i^2
  }
  const Adjacency adj = out.weighted ? power_neighbours(s.centroid, weight) : delaunay_neighbours(s.centroid);

  out.box_area = options.domain.empty() ? s.box.area() : polygon_area(domain);
  out.cell_begin.assign(n + 1, 0);
  out.cell_area.assign(n, 0.0);
  out.porosity.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.void_ratio.assign(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<char> hidden(n, 0);
  for (int h : adj.hidden) hidden[h] = 1;
  std::vector<Pt> poly, scratch;
  for (std::size_t i = 0; i < n; ++i) {
    const double cx = s.centroid[2 * i], cy = s.centroid[2 * i + 1];
    poly.clear();
    if (!hidden[i]) {
      // The domain, counter-clockwise, relative to the site.
      for (const Pt& p : domain) poly.push_back({p.x - cx, p.y - cy});
      for (int j : adj.of(i)) {
        // With d = c_j - c_i and x measured from c_i:  2 d . x <= |d|^2 - w_j + w_i.
        const double dx = s.centroid[2 * j] - cx, dy = s.centroid[2 * j + 1] - cy;
        clip(poly, 2.0 * dx, 2.0 * dy, dx * dx + dy * dy - weight[j] + weight[i], scratch);
        if (poly.empty()) break;
      }
    }
    const double area = poly.size() >= 3 ? polygon_area(poly) : 0.0;
    out.cell_area[i] = area;
    for (const Pt& p : poly) {
      out.cell_xy.push_back(p.x + cx);
      out.cell_xy.push_back(p.y + cy);
    }
    out.cell_begin[i + 1] = static_cast<int>(out.cell_xy.size() / 2);
    out.cell_area_sum += area;
    out.solid_area += out.particle_area[i];
    if (area > 0) {
      out.porosity[i] = 1.0 - out.particle_area[i] / area;
      out.void_ratio[i] = area / out.particle_area[i] - 1.0;
    }
  }
  out.global_porosity = 1.0 - out.solid_area / out.box_area;
  out.global_void_ratio = out.global_porosity / (1.0 - out.global_porosity);
  return out;
}

}  // namespace dda::analysis
