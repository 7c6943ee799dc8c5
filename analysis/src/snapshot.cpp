// SPDX-License-Identifier: MIT
#include "dda/analysis/snapshot.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dda::analysis {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("dda::analysis::Snapshot: " + what);
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

void validate(const Snapshot& s) {
  if (s.vertex_begin.empty()) fail("vertex_begin is empty (it needs particles+1 entries, at least {0})");
  if (s.vertex_begin.front() != 0)
    fail("vertex_begin[0] is " + std::to_string(s.vertex_begin.front()) + ", expected 0");
  if (s.xy.size() % 2 != 0) fail("xy has odd size " + std::to_string(s.xy.size()));
  const std::size_t n = s.particle_count();
  for (std::size_t i = 0; i < n; ++i) {
    const int count = s.vertex_begin[i + 1] - s.vertex_begin[i];
    if (count < 3)
      fail("particle " + std::to_string(i) + " has " + std::to_string(count) +
           " vertices (vertex_begin[" + std::to_string(i) + "]=" + std::to_string(s.vertex_begin[i]) +
           ", vertex_begin[" + std::to_string(i + 1) + "]=" + std::to_string(s.vertex_begin[i + 1]) +
           "); a polygon needs at least 3");
  }
  if (static_cast<std::size_t>(s.vertex_begin.back()) != s.xy.size() / 2)
    fail("vertex_begin.back() is " + std::to_string(s.vertex_begin.back()) + " but xy holds " +
         std::to_string(s.xy.size() / 2) + " vertices");
  if (s.centroid.size() != 2 * n)
    fail("centroid has size " + std::to_string(s.centroid.size()) + ", expected 2*particles = " +
         std::to_string(2 * n));
  if (s.rotation_rad.size() != n)
    fail("rotation_rad has size " + std::to_string(s.rotation_rad.size()) + ", expected particles = " +
         std::to_string(n));
  for (std::size_t v = 0; v < s.xy.size(); ++v)
    if (!std::isfinite(s.xy[v]))
      fail("xy[" + std::to_string(v) + "] (a vertex coordinate) is not finite: " + num(s.xy[v]));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.centroid[2 * i]) || !std::isfinite(s.centroid[2 * i + 1]))
      fail("centroid of particle " + std::to_string(i) + " is not finite");
    if (!std::isfinite(s.rotation_rad[i]))
      fail("rotation_rad of particle " + std::to_string(i) + " is not finite: " + num(s.rotation_rad[i]));
    const double a = particle_area(s, i);
    if (!(a > 0))
      fail("particle " + std::to_string(i) + " has signed area " + num(a) +
           " (m^2); vertices must be counter-clockwise and not degenerate");
  }
  if (s.wall_count < 0) fail("wall_count " + std::to_string(s.wall_count) + " is negative");
  const Box& b = s.box;
  if (!std::isfinite(b.xmin) || !std::isfinite(b.xmax) || !std::isfinite(b.ymin) || !std::isfinite(b.ymax))
    fail("box has a non-finite face");
  if (!(b.xmin < b.xmax)) fail("box xmin " + num(b.xmin) + " is not below xmax " + num(b.xmax));
  if (!(b.ymin < b.ymax)) fail("box ymin " + num(b.ymin) + " is not below ymax " + num(b.ymax));
  const int np = static_cast<int>(n);
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    const Contact& c = s.contacts[k];
    const std::string tag = "contact " + std::to_string(k) + " (a=" + std::to_string(c.a) +
                            ", b=" + std::to_string(c.b) + ")";
    if (c.a < 0 || c.a >= np) fail(tag + ": particle a out of range [0, " + std::to_string(np) + ")");
    if (c.b >= np || c.b < -s.wall_count)
      fail(tag + ": b must be a particle in [0, " + std::to_string(np) + ") or a wall id in [" +
           std::to_string(-s.wall_count) + ", -1]");
    if (c.b == c.a) fail(tag + ": a particle cannot touch itself");
    if (!std::isfinite(c.px) || !std::isfinite(c.py)) fail(tag + ": contact point is not finite");
    if (!std::isfinite(c.nx) || !std::isfinite(c.ny)) fail(tag + ": normal is not finite");
    const double len = std::hypot(c.nx, c.ny);
    if (std::abs(len - 1.0) > 1e-6) fail(tag + ": normal has length " + num(len) + ", expected 1");
    if (!std::isfinite(c.normal_force) || !std::isfinite(c.shear_force))
      fail(tag + ": force is not finite");
    if (c.state < 0 || c.state > 2)
      fail(tag + ": state " + std::to_string(c.state) + " is not 0 (open), 1 (sliding) or 2 (locked)");
  }
}

double particle_area(const Snapshot& s, std::size_t i) {
  const int begin = s.vertex_begin[i];
  const int count = s.vertex_begin[i + 1] - begin;
  // Shoelace about the first vertex (better conditioned far from the origin).
  const double x0 = s.xy[2 * begin], y0 = s.xy[2 * begin + 1];
  double twice = 0;
  for (int k = 1; k + 1 < count; ++k) {
    const double x1 = s.xy[2 * (begin + k)] - x0, y1 = s.xy[2 * (begin + k) + 1] - y0;
    const double x2 = s.xy[2 * (begin + k + 1)] - x0, y2 = s.xy[2 * (begin + k + 1) + 1] - y0;
    twice += x1 * y2 - x2 * y1;
  }
  return 0.5 * twice;
}

std::vector<double> particle_areas(const Snapshot& s) {
  std::vector<double> a(s.particle_count());
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = particle_area(s, i);
  return a;
}

std::vector<double> area_equivalent_radii(const Snapshot& s) {
  std::vector<double> r = particle_areas(s);
  for (double& v : r) v = std::sqrt(v / std::numbers::pi);
  return r;
}

void append_regular_polygon(Snapshot& s, double cx, double cy, double radius, int sides,
                            double first_vertex_angle_rad) {
  if (sides < 3) throw std::invalid_argument("append_regular_polygon: sides " + std::to_string(sides) + " < 3");
  if (!(radius > 0)) throw std::invalid_argument("append_regular_polygon: radius must be positive");
  if (s.vertex_begin.empty()) s.vertex_begin.push_back(0);
  for (int k = 0; k < sides; ++k) {
    const double t = first_vertex_angle_rad + 2.0 * std::numbers::pi * k / sides;
    s.xy.push_back(cx + radius * std::cos(t));
    s.xy.push_back(cy + radius * std::sin(t));
  }
  s.vertex_begin.push_back(s.vertex_begin.back() + sides);
  s.centroid.push_back(cx);
  s.centroid.push_back(cy);
  s.rotation_rad.push_back(0.0);
}

}  // namespace dda::analysis
