// SPDX-License-Identifier: MIT
#include "dda/specimen.h"

#include "dda/biaxial_settings.h"
#include "dda/settings_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "dda/errors.h"
#include "dda/geometry.h"
#include "split_mix64.h"

namespace dda {

const char* to_string(OrientationPattern p) {
  switch (p) {
    case OrientationPattern::Uniform: return "uniform";
    case OrientationPattern::AlternateRows: return "alternate-rows";
    case OrientationPattern::Faced: return "faced";
  }
  return "?";
}

namespace {
// The separating-axis bound of one axis m (unit, pointing from A toward B): with B's centre at
// offset o from A's, the axis separates the polygons when m . o >= h_A(m) + h_B(-m), h the
// support functions about each centre. Both polygons are given about their own centres.
double support(const std::vector<Vec2>& p, const Vec2& m) {
  double h = -INFINITY;
  for (const Vec2& v : p) h = std::max(h, v.dot(m));
  return h;
}
// Outward unit edge normals of A and the inward ones of B: the candidate separating axes from A
// toward B (for an odd polygon -m_B is no normal of B's own, so both sets are needed).
std::vector<Vec2> axes(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  std::vector<Vec2> out;
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<Vec2>& p = pass == 0 ? a : b;
    for (size_t k = 0; k < p.size(); ++k) {
      const Vec2 e = p[(k + 1) % p.size()] - p[k];
      const Vec2 m = Vec2(e.y(), -e.x()).normalized();  // outward for counter-clockwise vertices
      out.push_back(pass == 0 ? m : Vec2(-m));
    }
  }
  return out;
}
std::vector<Vec2> centred(int order, double circumradius, double angle) {
  return regular_polygon(order, circumradius, Vec2::Zero(), angle);
}
// Smallest y-offset h with B at (x, h) from A clear of A: the union over axes with m_y > 0 of
// h >= (c_m - m_x x) / m_y, so the least of those bounds.
double lowest_clear_offset(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double x) {
  double best = INFINITY;
  for (const Vec2& m : axes(a, b)) {
    if (m.y() <= 1e-12) continue;
    const double c = support(a, m) + support(b, -m);
    best = std::min(best, (c - m.x() * x) / m.y());
  }
  return best;
}
// The grains' turns from first_vertex_deg (rad) for even and odd rows.
std::pair<double, double> row_turns(const SpecimenLayout& l) {
  switch (l.orientation) {
    case OrientationPattern::Uniform: return {0.0, 0.0};
    case OrientationPattern::AlternateRows: return {0.0, kPi / l.order};
    case OrientationPattern::Faced: return faced_orientation(l.order, deg_to_rad(l.first_vertex_deg));
  }
  return {0.0, 0.0};
}
// Touching distance of two polygons about their centres, B moved along the unit vector u.
double touch(const std::vector<Vec2>& a, const std::vector<Vec2>& b, const Vec2& u) {
  double best = INFINITY;
  for (const Vec2& m : axes(a, b)) {
    const double mu = m.dot(u);
    if (mu <= 1e-12) continue;
    best = std::min(best, (support(a, m) + support(b, -m)) / mu);
  }
  return best;
}
// The smallest spacing of a regular 60 deg lattice whose even rows' grains are `a` and odd
// rows' `b` (about their centres): the largest of the touching distances of its bonds (along
// each row; from an even row up to the odd one at 60 and 120 deg, and from an odd row up).
double uniform_lattice_spacing(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  const double sixty = kPi / 3;
  const Vec2 row(1, 0);
  double t = std::max(touch(a, a, row), touch(b, b, row));
  for (double dir : {sixty, 2 * sixty}) {
    const Vec2 u(std::cos(dir), std::sin(dir));
    t = std::max({t, touch(a, b, u), touch(b, a, u)});
  }
  return t;
}
void check_layout(const SpecimenLayout& l) {
  auto num = [](double x) { return std::to_string(x); };
  validate_layout_sizes(l);
  if (!(l.closure_clearance >= 0 && l.closure_clearance <= 0.01))
    throw InputError("specimen closure_clearance must be in [0, 0.01] (fraction of d), got " + num(l.closure_clearance));
  const double d = l.diameter;
  if (!(l.spacing == 0 || (l.spacing > 0 && l.spacing <= 2 * d)))
    throw InputError("specimen spacing must be 0 (= d) or in (0, 2 d] = (0, " + num(2 * d) + "] m, got " + num(l.spacing));
  if (!(l.row_pitch == 0 || (l.row_pitch > 0 && l.row_pitch <= 2 * d)))
    throw InputError("specimen row_pitch must be 0 (= spacing sin 60) or in (0, 2 d] = (0, " + num(2 * d) + "] m, got " +
                     num(l.row_pitch));
  const double sp = l.spacing > 0 ? l.spacing : d;
  if (!(l.row_shift == 0 || (l.row_shift > 0 && l.row_shift < sp)))
    throw InputError("specimen row_shift must be 0 (= spacing / 2) or in (0, spacing) = (0, " + num(sp) + ") m, got " +
                     num(l.row_shift));
  if (!(l.odd_row == 0 || l.odd_row == l.long_row - 1 || l.odd_row == l.long_row))
    throw InputError("specimen odd_row must be 0 (= long_row - 1), long_row - 1 or long_row (" + std::to_string(l.long_row) +
                     "), got " + std::to_string(l.odd_row));
  if (!(l.orientation_jitter_deg >= 0 && l.orientation_jitter_deg <= 180.0 / l.order))
    throw InputError("specimen orientation_jitter_deg must be in [0, 180 / n] = [0, " + num(180.0 / l.order) + "] deg, got " +
                     num(l.orientation_jitter_deg));
  if (!(l.position_jitter >= 0 && l.position_jitter <= d / 100))
    throw InputError("specimen position_jitter must be in [0, d / 100] = [0, " + num(d / 100) + "] m, got " +
                     num(l.position_jitter));
  if (!std::isfinite(l.first_vertex_deg)) throw InputError("specimen first_vertex_deg must be finite");
}
}  // namespace

double touching_distance(int n, double r, double angle_a_rad, double angle_b_rad, double direction_rad) {
  if (n < 3) throw InputError("touching_distance: order must be at least 3, got " + std::to_string(n));
  if (!(r > 0)) throw InputError("touching_distance: circumradius must be positive (m), got " + std::to_string(r));
  return touch(centred(n, r, angle_a_rad), centred(n, r, angle_b_rad), Vec2(std::cos(direction_rad), std::sin(direction_rad)));
}

std::pair<double, double> faced_orientation(int n, double first_vertex_angle_rad) {
  if (n < 3) throw InputError("faced_orientation: order must be at least 3, got " + std::to_string(n));
  constexpr int kSteps = 64;  // even, so the grid holds the half turn pi/n
  const double step = 2 * kPi / n / kSteps;
  std::vector<std::vector<Vec2>> turned(kSteps);
  for (int i = 0; i < kSteps; ++i) turned[i] = centred(n, 0.5, first_vertex_angle_rad + i * step);
  std::pair<double, double> best{0, 0};
  double best_t = INFINITY;
  for (int i = 0; i < kSteps; ++i)
    for (int j = 0; j < kSteps; ++j) {
      const double t = uniform_lattice_spacing(turned[i], turned[j]);
      if (t < best_t * (1 - 1e-12)) {  // strictly better: ties keep the smaller turns
        best_t = t;
        best = {i * step, j * step};
      }
    }
  return best;
}

SpecimenLayout resolved_layout(const SpecimenLayout& layout) {
  check_layout(layout);
  SpecimenLayout l = layout;
  if (!l.closed_lattice) return l;
  const double grow = 1 + l.closure_clearance;
  if (l.spacing == 0) {
    SpecimenLayout tight = l;
    tight.spacing = 0;
    l.spacing = lattice_touching(tight).row_spacing * grow;
  }
  if (l.row_pitch == 0) l.row_pitch = lattice_touching(l).pitch * grow;
  return l;
}

Specimen paper_specimen(const SpecimenLayout& layout) {
  const SpecimenLayout l = resolved_layout(layout);
  Specimen s;
  const double d = l.diameter;
  const double sp = l.spacing > 0 ? l.spacing : d;
  const double pitch = l.row_pitch > 0 ? l.row_pitch : sp * std::sqrt(3.0) / 2;
  const int odd_count = l.odd_row > 0 ? l.odd_row : l.long_row - 1;
  const double shift = l.row_shift > 0 ? l.row_shift : sp / 2;
  const auto [even_turn, odd_turn] = row_turns(l);
  const double base = deg_to_rad(l.first_vertex_deg);
  const double jp = l.position_jitter, jr = deg_to_rad(l.orientation_jitter_deg);
  SplitMix64 rng{l.seed};
  for (int r = 0; r < l.rows; ++r) {
    const bool long_row = r % 2 == 0;
    const int count = long_row ? l.long_row : odd_count;
    // The odd rows sit in the even rows' hollows, shifted by half a spacing; the 4-grain odd rows
    // of the paper keep half a spacing to each side plate, a full odd row touches the right one.
    const double x0 = long_row ? d / 2 : d / 2 + shift;
    const double y = d / 2 + r * pitch;
    const double turn = base + (long_row ? even_turn : odd_turn);
    for (int c = 0; c < count; ++c) {
      Vec2 centre(x0 + c * sp, y);
      double angle = turn;
      if (jp > 0 || jr > 0) {
        // Three draws per grain, always, so that one perturbation does not move the other's stream.
        const double ux = rng.uniform(), uy = rng.uniform(), ua = rng.uniform();
        centre += Vec2(jp + jp * (2 * ux - 1), jp + jp * (2 * uy - 1));
        angle += jr * (2 * ua - 1);
      }
      s.particles.push_back(regular_polygon(l.order, d / 2, centre, angle));
    }
  }
  // At spacing d these are the paper's long_row d and d + (rows - 1) d sin 60, to the bit.
  s.width = sp == d && l.row_shift == 0 && odd_count < l.long_row ? l.long_row * d : (l.long_row - 1) * sp + d;
  if (l.rows > 1) s.width = std::max(s.width, (odd_count - 1) * sp + shift + d);
  s.height = d + (l.rows - 1) * pitch;
  s.width += 2 * jp;
  s.height += 2 * jp;
  // Refused beyond round-off: a touching layout (lattice_touching) meets at zero gap, which the
  // separating-axis sums reproduce to a few ulps of d.
  const SpecimenOverlap o = deepest_overlap(s);
  if (o.depth > 1e-9 * d) {
    std::ostringstream m;
    m << "specimen layout: grains " << o.a << " and " << o.b << " overlap by " << o.depth << " m at spacing " << sp
      << " m, row pitch " << pitch << " m and row shift " << shift << " m (" << to_string(l.orientation) << " orientation); the smallest overlap-free "
      << "spacing along a row is " << lattice_touching(l).row_spacing << " m (lattice_touching)";
    throw InputError(m.str());
  }
  return s;
}

LatticeTouching lattice_touching(const SpecimenLayout& l) {
  check_layout(l);
  LatticeTouching t;
  const int n = l.order;
  const double d = l.diameter, r = d / 2;
  const auto [even_turn, odd_turn] = row_turns(l);
  const double base = deg_to_rad(l.first_vertex_deg);
  const double a = base + even_turn, b = base + odd_turn;
  t.row_spacing = std::max(touching_distance(n, r, a, a, 0), touching_distance(n, r, b, b, 0));
  const std::vector<Vec2> pa = centred(n, r, a), pb = centred(n, r, b);
  t.uniform_spacing = uniform_lattice_spacing(pa, pb);
  const double s = t.spacing_used = l.spacing > 0 ? l.spacing : d;
  // An odd row's grain at shift x above an even row's has its neighbours below at -x and s - x;
  // an even row's grain above an odd row's at x - s and x.
  auto pitch_at = [&](double x) {
    return std::max({lowest_clear_offset(pa, pb, x), lowest_clear_offset(pa, pb, x - s),
                     lowest_clear_offset(pb, pa, s - x), lowest_clear_offset(pb, pa, -x)});
  };
  t.pitch = pitch_at(l.row_shift > 0 ? l.row_shift : s / 2);
  constexpr int kScan = 2000;
  double best_x = s / 2, best_h = pitch_at(best_x);
  for (int k = 1; k < kScan; ++k) {
    const double x = s * k / kScan, h = pitch_at(x);
    if (h < best_h * (1 - 1e-12)) best_x = x, best_h = h;
  }
  // The pitch is a maximum of piecewise-smooth bounds: unimodal near its minimum, so a ternary
  // search within one scan step of the best scanned shift refines it.
  double lo = std::max(best_x - s / kScan, 0.0), hi = std::min(best_x + s / kScan, s);
  while (hi - lo > 1e-12 * s) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (pitch_at(m1) <= pitch_at(m2))
      hi = m2;
    else
      lo = m1;
  }
  const double x = 0.5 * (lo + hi);
  if (pitch_at(x) < best_h) best_x = x, best_h = pitch_at(x);
  t.best_shift = best_x;
  t.shifted_pitch = best_h;
  return t;
}

SpecimenOverlap deepest_overlap(const Specimen& s) {
  SpecimenOverlap out;
  const int n = s.count();
  std::vector<Vec2> centre(n);
  std::vector<double> radius(n);
  std::vector<std::vector<Vec2>> local(n);
  for (int i = 0; i < n; ++i) {
    centre[i] = polygon_moments(s.particles[i]).centroid;
    radius[i] = 0;
    for (const Vec2& v : s.particles[i]) {
      local[i].push_back(v - centre[i]);
      radius[i] = std::max(radius[i], (v - centre[i]).norm());
    }
  }
  // Sweep in x: only pairs whose circumscribed circles overlap can overlap.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int p, int q) { return centre[p].x() < centre[q].x(); });
  const double r_max = n ? *std::max_element(radius.begin(), radius.end()) : 0;
  for (int p = 0; p < n; ++p) {
    const int i = order[p];
    for (int q = p + 1; q < n; ++q) {
      const int j = order[q];
      if (centre[j].x() - centre[i].x() > radius[i] + r_max) break;
      const Vec2 o = centre[j] - centre[i];
      if (o.norm() >= radius[i] + radius[j]) continue;
      // Overlap depth along an axis: h_A(m) + h_B(-m) - m . o; the pair is clear when any axis
      // leaves no overlap, and otherwise overlaps by the least of them.
      double depth = INFINITY;
      for (const Vec2& m : axes(local[i], local[j]))
        depth = std::min(depth, support(local[i], m) + support(local[j], -m) - m.dot(o));
      if (depth > out.depth) out = {std::min(i, j), std::max(i, j), depth};
    }
  }
  return out;
}

SpecimenLayout layout_filling(double width, double height, double diameter, int order) {
  check_setting("layout", "diameter", diameter, biaxial_settings_table());
  if (!(width >= diameter && height >= diameter && width <= 1e3 && height <= 1e3))
    throw InputError("layout_filling: the box (" + std::to_string(width) + " x " + std::to_string(height) +
                     " m) must hold one grain of " + std::to_string(diameter) + " m and be at most 1000 m a side");
  // Counted in double and checked against the table before the conversion to int can overflow.
  const double long_row = std::floor(width / diameter + 1e-9);
  const double rows = 1 + std::floor((height - diameter) / (diameter * std::sqrt(3.0) / 2) + 1e-9);
  check_setting("layout", "particles", long_row * rows, biaxial_settings_table());
  SpecimenLayout l;
  l.diameter = diameter;
  l.order = order;
  l.long_row = static_cast<int>(long_row);
  l.rows = static_cast<int>(rows);
  return l;
}

Specimen random_specimen(const RandomSpecimenSpec& r) {
  validate_random_specimen(r);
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
  if (!(height > r.d_max)) {
    std::ostringstream m;
    m << "random specimen: the loose box would be " << height << " m high, not above d_max = " << r.d_max
      << " m: " << r.count << " particles do not fill a box " << r.width << " m wide (narrow it or add particles)";
    throw InputError(m.str());
  }
  // Cells of d_max, or larger when that would make more cells than about 4 per particle (a
  // wide box of few grains): a cell of at least d_max finds every overlap either way, and
  // the grid's size stays bounded by the count, computed in double before any cast.
  const double cell = std::max(r.d_max, std::sqrt(r.width * height / (4.0 * r.count)));
  const int nx = static_cast<int>(std::clamp(r.width / cell, 1.0, 4.0 * r.count + 1));
  const int ny = static_cast<int>(std::clamp(height / cell, 1.0, 4.0 * r.count + 1));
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
