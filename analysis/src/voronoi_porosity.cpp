#include "dda/analysis/voronoi_porosity.h"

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

}  // namespace

VoronoiPorosity voronoi_porosity(const Snapshot& s, const VoronoiOptions& options) {
  validate(s);
  if (!(options.equal_size_tolerance >= 0))
    throw std::invalid_argument("voronoi_porosity: equal_size_tolerance must be >= 0");
  const std::size_t n = s.particle_count();
  const Box& box = s.box;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = s.centroid[2 * i], y = s.centroid[2 * i + 1];
    if (x < box.xmin || x > box.xmax || y < box.ymin || y > box.ymax)
      throw std::invalid_argument("voronoi_porosity: centroid of particle " + std::to_string(i) + " (" +
                                  std::to_string(x) + ", " + std::to_string(y) + ") lies outside the box");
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

  out.box_area = box.area();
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
      // The box, counter-clockwise, relative to the site.
      poly = {{box.xmin - cx, box.ymin - cy}, {box.xmax - cx, box.ymin - cy},
              {box.xmax - cx, box.ymax - cy}, {box.xmin - cx, box.ymax - cy}};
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
