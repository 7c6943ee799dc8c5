// SPDX-License-Identifier: MIT
#include "dda/analysis/packing.h"

#include <gsl/gsl_histogram.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace dda::analysis {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double two_pi = 2.0 * std::numbers::pi;

// Orientation of an undirected line in [0, pi).
double fold_orientation(double x, double y) {
  double t = std::atan2(y, x);
  if (t < 0) t += pi;
  if (t >= pi) t -= pi;  // atan2 = pi exactly for (-x, +0)
  return t;
}

// Direction in [0, 2 pi).
double direction(double x, double y) {
  double t = std::atan2(y, x);
  if (t < 0) t += two_pi;
  if (t >= two_pi) t -= two_pi;
  return t;
}

// Distinct closed (particle, wall) pairs, as (particle, wall id) keys.
std::set<std::pair<int, int>> wall_pairs(const Snapshot& s) {
  std::set<std::pair<int, int>> w;
  for (const Contact& c : s.contacts)
    if (c.b < 0 && is_closed(c)) w.emplace(c.a, c.b);
  return w;
}

}  // namespace

std::vector<BranchVector> branch_vectors(const Snapshot& s) {
  validate(s);
  std::map<std::pair<int, int>, BranchVector> pairs;
  for (const Contact& c : s.contacts) {
    if (c.b < 0 || !is_closed(c)) continue;
    const int a = std::min(c.a, c.b), b = std::max(c.a, c.b);
    auto [it, inserted] = pairs.try_emplace({a, b});
    BranchVector& v = it->second;
    if (inserted) {
      v.a = a;
      v.b = b;
      v.x = s.centroid[2 * b] - s.centroid[2 * a];
      v.y = s.centroid[2 * b + 1] - s.centroid[2 * a + 1];
      v.length = std::hypot(v.x, v.y);
      v.orientation_rad = fold_orientation(v.x, v.y);
    }
    v.normal_force += c.normal_force;
    ++v.contacts;
  }
  std::vector<BranchVector> out;
  out.reserve(pairs.size());
  for (auto& [key, v] : pairs) out.push_back(v);
  return out;
}

OrientationHistogram orientation_histogram(std::span<const BranchVector> branches, int bins, bool weight_by_force) {
  if (bins < 1) throw std::invalid_argument("orientation_histogram: bins must be >= 1, got " + std::to_string(bins));
  std::unique_ptr<gsl_histogram, decltype(&gsl_histogram_free)> h(gsl_histogram_alloc(static_cast<size_t>(bins)),
                                                                  &gsl_histogram_free);
  if (!h) throw std::runtime_error("orientation_histogram: gsl_histogram_alloc failed");
  gsl_histogram_set_ranges_uniform(h.get(), 0.0, pi);
  for (const BranchVector& v : branches) {
    double t = v.orientation_rad;
    if (!(t >= 0 && t < pi)) t = fold_orientation(v.x, v.y);  // tolerate hand-made vectors
    // Out-of-range values return GSL_EDOM without calling the error handler; t is in range.
    gsl_histogram_accumulate(h.get(), t, weight_by_force ? v.normal_force : 1.0);
  }
  OrientationHistogram out;
  out.edges_rad.resize(static_cast<std::size_t>(bins) + 1);
  out.counts.resize(static_cast<std::size_t>(bins));
  for (int i = 0; i < bins; ++i) {
    double lo = 0, hi = 0;
    gsl_histogram_get_range(h.get(), static_cast<size_t>(i), &lo, &hi);
    out.edges_rad[i] = lo;
    out.edges_rad[i + 1] = hi;
    out.counts[i] = gsl_histogram_get(h.get(), static_cast<size_t>(i));
  }
  out.total = gsl_histogram_sum(h.get());
  return out;
}

FabricTensor fabric_tensor(std::span<const BranchVector> branches) {
  FabricTensor f;
  std::size_t n = 0;
  for (const BranchVector& v : branches) {
    const double len = std::hypot(v.x, v.y);
    if (!(len > 0)) continue;
    const double nx = v.x / len, ny = v.y / len;
    f.xx += nx * nx;
    f.xy += nx * ny;
    f.yy += ny * ny;
    ++n;
  }
  f.count = n;
  if (n == 0) return f;
  f.xx /= n;
  f.xy /= n;
  f.yy /= n;
  // Eigenvalues of the symmetric 2x2: mean +- radius of Mohr's circle.
  const double mean = 0.5 * (f.xx + f.yy);
  const double radius = std::hypot(0.5 * (f.xx - f.yy), f.xy);
  f.major = mean + radius;
  f.minor = mean - radius;
  // Direction of the major eigenvector: tan 2 theta = 2 Fxy / (Fxx - Fyy).
  double t = 0.5 * std::atan2(2.0 * f.xy, f.xx - f.yy);
  if (t < 0) t += pi;
  if (t >= pi) t -= pi;
  f.major_direction_rad = t;
  f.anisotropy = 2.0 * (f.major - f.minor) / (f.major + f.minor);
  return f;
}

Coordination coordination(const Snapshot& s, const CoordinationOptions& options) {
  if (options.min_contacts < 0)
    throw std::invalid_argument("coordination: min_contacts must be >= 0, got " + std::to_string(options.min_contacts));
  const std::vector<BranchVector> branches = branch_vectors(s);  // validates
  const std::set<std::pair<int, int>> walls = wall_pairs(s);
  const std::size_t n = s.particle_count();
  Coordination out;
  out.partners.assign(n, 0);
  out.rattler.assign(n, 0);
  out.particle_pairs = branches.size();
  out.wall_pairs = walls.size();
  std::vector<std::vector<int>> neighbours(n);
  for (const BranchVector& v : branches) {
    neighbours[v.a].push_back(v.b);
    neighbours[v.b].push_back(v.a);
  }
  std::vector<int> wall_count(n, 0);
  for (const auto& [p, w] : walls) ++wall_count[p];
  for (std::size_t i = 0; i < n; ++i)
    out.partners[i] = static_cast<int>(neighbours[i].size()) + (options.walls_count ? wall_count[i] : 0);
  // Iterative rattler removal: a queue of particles below the threshold.
  std::vector<int> count = out.partners;
  std::vector<int> queue;
  for (std::size_t i = 0; i < n; ++i)
    if (count[i] < options.min_contacts) {
      out.rattler[i] = 1;
      queue.push_back(static_cast<int>(i));
    }
  while (!queue.empty()) {
    const int r = queue.back();
    queue.pop_back();
    for (int j : neighbours[r]) {
      if (out.rattler[j]) continue;
      if (--count[j] < options.min_contacts) {
        out.rattler[j] = 1;
        queue.push_back(j);
      }
    }
  }
  std::size_t kept = 0, kept_pairs = 0, kept_walls = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!out.rattler[i]) {
      ++kept;
      kept_walls += static_cast<std::size_t>(wall_count[i]);
    }
  for (const BranchVector& v : branches)
    if (!out.rattler[v.a] && !out.rattler[v.b]) ++kept_pairs;
  out.rattlers = n - kept;
  if (n > 0) {
    out.z = 2.0 * out.particle_pairs / n;
    out.z_with_walls = (2.0 * out.particle_pairs + out.wall_pairs) / n;
  }
  if (kept > 0) {
    out.z_no_rattlers = 2.0 * kept_pairs / kept;
    out.z_no_rattlers_with_walls = (2.0 * kept_pairs + kept_walls) / kept;
  }
  return out;
}

PackingAngles packing_angles(const Snapshot& s, const PackingAngleOptions& options) {
  const double deg = pi / 180.0;
  if (!(options.tolerance_rad > 0 && options.tolerance_rad < 15.0 * deg))
    throw std::invalid_argument("packing_angles: tolerance_rad must lie in (0, 15 deg), got " +
                                std::to_string(options.tolerance_rad / deg) + " deg");
  if (options.min_contacts < 2)
    throw std::invalid_argument("packing_angles: min_contacts must be >= 2, got " + std::to_string(options.min_contacts));
  const std::vector<BranchVector> branches = branch_vectors(s);  // validates
  const std::size_t n = s.particle_count();
  std::vector<std::vector<double>> dirs(n);
  for (const BranchVector& v : branches) {
    dirs[v.a].push_back(direction(v.x, v.y));
    dirs[v.b].push_back(direction(-v.x, -v.y));
  }
  if (options.include_walls)
    for (const auto& [p, w] : wall_pairs(s)) {
      // The wall normal of any of this pair's closed contacts (they share the plate).
      for (const Contact& c : s.contacts)
        if (c.a == p && c.b == w && is_closed(c)) {
          dirs[p].push_back(direction(-c.nx, -c.ny));
          break;
        }
    }
  PackingAngles out;
  out.gap_begin.assign(n + 1, 0);
  out.median_gap_rad.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.axis_half_angle_rad.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.classes.assign(n, PackingClass::unclassified);
  const double up = 0.5 * pi;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double>& d = dirs[i];
    std::sort(d.begin(), d.end());
    const std::size_t k = d.size();
    std::vector<double> g(k);
    for (std::size_t j = 0; j < k; ++j) g[j] = (j + 1 < k ? d[j + 1] : d[0] + two_pi) - d[j];
    out.gaps_rad.insert(out.gaps_rad.end(), g.begin(), g.end());
    out.directions_rad.insert(out.directions_rad.end(), d.begin(), d.end());
    out.gap_begin[i + 1] = static_cast<int>(out.gaps_rad.size());
    if (k < 2) continue;
    std::vector<double> sorted = g;
    std::sort(sorted.begin(), sorted.end());
    out.median_gap_rad[i] = (k % 2 == 1) ? sorted[k / 2] : 0.5 * (sorted[k / 2 - 1] + sorted[k / 2]);
    // The gap [d_j, d_j + g_j) that contains the +y direction (wrapping round 2 pi).
    for (std::size_t j = 0; j < k; ++j) {
      double offset = up - d[j];
      if (offset < 0) offset += two_pi;
      if (offset < g[j]) {
        out.axis_half_angle_rad[i] = 0.5 * g[j];
        break;
      }
    }
    if (static_cast<int>(k) < options.min_contacts) continue;
    int n60 = 0, n90 = 0;
    for (double gap : g) {
      if (std::abs(gap - pi / 3.0) <= options.tolerance_rad) ++n60;
      if (std::abs(gap - pi / 2.0) <= options.tolerance_rad) ++n90;
    }
    const int need = std::max(2, static_cast<int>(k) - 1);
    if (n60 >= need)
      out.classes[i] = PackingClass::triangular;
    else if (n90 >= need)
      out.classes[i] = PackingClass::square;
    else
      out.classes[i] = PackingClass::other;
  }
  return out;
}

PackingSummary summarize(const PackingAngles& a) {
  PackingSummary s;
  double sum_gap = 0, sum_axis = 0;
  std::size_t n_axis = 0;
  for (std::size_t i = 0; i < a.classes.size(); ++i) {
    switch (a.classes[i]) {
      case PackingClass::unclassified: ++s.unclassified; continue;
      case PackingClass::triangular: ++s.triangular; break;
      case PackingClass::square: ++s.square; break;
      case PackingClass::other: ++s.other; break;
    }
    sum_gap += a.median_gap_rad[i];
    if (std::isfinite(a.axis_half_angle_rad[i])) {
      sum_axis += a.axis_half_angle_rad[i];
      ++n_axis;
    }
  }
  const std::size_t classified = s.triangular + s.square + s.other;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (classified > 0) {
    s.fraction_triangular = static_cast<double>(s.triangular) / classified;
    s.fraction_square = static_cast<double>(s.square) / classified;
    s.fraction_other = static_cast<double>(s.other) / classified;
    s.mean_median_gap_rad = sum_gap / classified;
  } else {
    s.mean_median_gap_rad = nan;
  }
  s.mean_axis_half_angle_rad = n_axis > 0 ? sum_axis / n_axis : nan;
  return s;
}

}  // namespace dda::analysis
