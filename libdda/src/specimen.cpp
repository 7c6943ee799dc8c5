#include "dda/specimen.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "dda/errors.h"
#include "dda/geometry.h"
#include "split_mix64.h"

namespace dda {

Specimen paper_specimen(const SpecimenLayout& l) {
  if (!(l.diameter > 0)) throw InputError("specimen diameter must be positive");
  if (l.order < 3) throw InputError("specimen polygon order must be at least 3, got " + std::to_string(l.order));
  if (l.rows < 1) throw InputError("specimen needs at least one row");
  if (l.long_row < 2) throw InputError("specimen long_row must be at least 2");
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

SpecimenLayout layout_filling(double width, double height, double diameter, int order) {
  SpecimenLayout l;
  l.diameter = diameter;
  l.order = order;
  l.long_row = static_cast<int>(std::floor(width / diameter + 1e-9));
  l.rows = 1 + static_cast<int>(std::floor((height - diameter) / (diameter * std::sqrt(3.0) / 2) + 1e-9));
  return l;
}

Specimen random_specimen(const RandomSpecimenSpec& r) {
  if (r.count < 1) throw InputError("random specimen: count must be at least 1");
  if (!(r.width > 0)) throw InputError("random specimen: width must be positive");
  if (!(r.d_min > 0 && r.d_max >= r.d_min)) throw InputError("random specimen: need 0 < d_min <= d_max");
  if (r.d_max >= r.width) throw InputError("random specimen: d_max must be smaller than the box width");
  if (!(r.loose_coverage > 0 && r.loose_coverage < 0.55))
    throw InputError("random specimen: loose_coverage must be in (0, 0.55): random sequential addition jams near 0.547");
  if (r.order == 0 ? r.order_min < 3 || r.order_max < r.order_min : r.order < 3)
    throw InputError("random specimen: polygon order must be at least 3");
  SplitMix64 rng{r.seed};
  std::vector<double> d(r.count);
  for (double& x : d) {
    const double u = rng.uniform();
    x = r.log_uniform ? r.d_min * std::pow(r.d_max / r.d_min, u) : r.d_min + (r.d_max - r.d_min) * u;
  }
  std::sort(d.begin(), d.end(), std::greater<>());
  double circles = 0;
  for (double x : d) circles += kPi * x * x / 4;
  const double height = circles / (r.loose_coverage * r.width);
  // Uniform grid of placed circles (cell = d_max) for the overlap tests.
  const int nx = std::max(1, static_cast<int>(r.width / r.d_max)), ny = std::max(1, static_cast<int>(height / r.d_max));
  const double cx = r.width / nx, cy = height / ny;
  std::vector<std::vector<int>> grid(static_cast<size_t>(nx) * ny);
  std::vector<Vec2> centre;
  std::vector<double> radius;
  Specimen s;
  for (int k = 0; k < r.count; ++k) {
    const double rad = d[k] / 2;
    bool placed = false;
    for (int a = 0; a < r.attempts_per_particle && !placed; ++a) {
      const Vec2 p(rad + (r.width - 2 * rad) * rng.uniform(), rad + (height - 2 * rad) * rng.uniform());
      const int gx = std::min(nx - 1, static_cast<int>(p.x() / cx)), gy = std::min(ny - 1, static_cast<int>(p.y() / cy));
      bool free = true;
      for (int y = std::max(0, gy - 1); y <= std::min(ny - 1, gy + 1) && free; ++y)
        for (int x = std::max(0, gx - 1); x <= std::min(nx - 1, gx + 1) && free; ++x)
          for (int o : grid[static_cast<size_t>(y) * nx + x])
            if ((centre[o] - p).norm() < radius[o] + rad) {
              free = false;
              break;
            }
      if (!free) continue;
      placed = true;
      grid[static_cast<size_t>(gy) * nx + gx].push_back(static_cast<int>(centre.size()));
      centre.push_back(p);
      radius.push_back(rad);
      const int order = r.order != 0 ? r.order
                                     : r.order_min + static_cast<int>(rng.uniform() * (r.order_max - r.order_min + 1));
      const double angle = r.random_orientation ? 2 * kPi * rng.uniform() : kPi / 2;
      s.particles.push_back(regular_polygon(order, rad, p, angle));
    }
    if (!placed)
      throw InputError("random specimen: could not place particle " + std::to_string(k) + " (d = " + std::to_string(d[k]) +
                       " m) in " + std::to_string(r.attempts_per_particle) + " attempts; lower loose_coverage");
  }
  s.width = r.width;
  s.height = height;
  return s;
}

double CellPorosity::min() const { return *std::min_element(porosity.begin(), porosity.end()); }
double CellPorosity::max() const { return *std::max_element(porosity.begin(), porosity.end()); }

CellPorosity cell_porosity(const Specimen& s, double cell) {
  if (!(cell > 0)) throw InputError("cell_porosity: cell size must be positive (m), got " + std::to_string(cell));
  if (!(s.width > 0 && s.height > 0)) throw InputError("cell_porosity: the specimen's box must have a positive width and height");
  CellPorosity out;
  out.nx = std::max(1, static_cast<int>(std::lround(s.width / cell)));
  out.ny = std::max(1, static_cast<int>(std::lround(s.height / cell)));
  const double cx = s.width / out.nx, cy = s.height / out.ny;
  std::vector<double> solid(static_cast<size_t>(out.nx) * out.ny, 0.0);
  for (size_t k = 0; k < s.particles.size(); ++k) {
    const PolygonMoments m = polygon_moments(s.particles[k]);
    const Vec2 c = m.centroid;
    if (!(c.x() >= 0 && c.x() <= s.width && c.y() >= 0 && c.y() <= s.height))
      throw InputError("cell_porosity: particle " + std::to_string(k) + "'s centroid (" + std::to_string(c.x()) + ", " +
                       std::to_string(c.y()) + ") m lies outside the specimen's box");
    const int ix = std::clamp(static_cast<int>(c.x() / cx), 0, out.nx - 1);  // a centroid on the far edge
    const int iy = std::clamp(static_cast<int>(c.y() / cy), 0, out.ny - 1);  // belongs to the last cell
    solid[static_cast<size_t>(iy) * out.nx + ix] += m.area;
  }
  out.porosity.resize(solid.size());
  for (size_t k = 0; k < solid.size(); ++k) out.porosity[k] = 1 - solid[k] / (cx * cy);
  return out;
}

}  // namespace dda
