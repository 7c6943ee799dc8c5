// SPDX-License-Identifier: MIT
#include "dda/analysis/shear_band.h"

#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "dda/analysis/neighbours.h"
#include "shear_band_detail.h"

namespace dda::analysis {
namespace {

constexpr double pi = std::numbers::pi;
const double nan = std::numeric_limits<double>::quiet_NaN();

struct Point {
  double x, y, w;
  int index;
};

using detail::Rect;

// A line through (cx, cy) with direction t = (cos theta, sin theta), normal n = (-sin theta, cos theta).
struct Line {
  double theta = 0, cx = 0, cy = 0;
  double tx() const { return std::cos(theta); }
  double ty() const { return std::sin(theta); }
  double offset(double x, double y) const { return -(x - cx) * ty() + (y - cy) * tx(); }
  double along(double x, double y) const { return (x - cx) * tx() + (y - cy) * ty(); }
};

// A strip: a line and the half-width h of its members.
struct Strip {
  Line line;
  double h = 0;
};

double fold(double theta) {
  theta = std::fmod(theta, pi);
  if (theta < 0) theta += pi;
  if (theta >= pi) theta -= pi;
  return theta;
}

double angle_distance(double a, double b) {
  const double d = std::abs(fold(a) - fold(b));
  return std::min(d, pi - d);
}

// Otsu: the split of the sorted values that maximises w0 w1 (mu0 - mu1)^2; returns the
// largest value of the lower class (selected: f > threshold).
double otsu_threshold(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double total = std::accumulate(v.begin(), v.end(), 0.0);
  double best = -1, threshold = v.back();
  double lower = 0;
  for (std::size_t k = 1; k < n; ++k) {
    lower += v[k - 1];
    if (!(v[k - 1] < v[k])) continue;  // split only between distinct values
    const double w0 = static_cast<double>(k) / n, w1 = 1.0 - w0;
    const double mu0 = lower / k, mu1 = (total - lower) / (n - k);
    const double between = w0 * w1 * (mu0 - mu1) * (mu0 - mu1);
    if (between > best) {
      best = between;
      threshold = v[k - 1];
    }
  }
  return threshold;
}

// Hough scan: the strip of width W with the largest weight; angles closer than
// min_separation to `avoid` are skipped.
std::optional<Line> hough(const std::vector<Point>& pts, double W, double step, std::optional<double> avoid,
                          double min_separation) {
  if (pts.empty()) return std::nullopt;
  std::vector<std::pair<double, double>> proj(pts.size());
  std::vector<int> order(pts.size());
  std::iota(order.begin(), order.end(), 0);
  bool first_angle = true;
  double best = -1;
  Line line;
  const int steps = std::max(1, static_cast<int>(std::ceil(pi / step)));
  for (int a = 0; a < steps; ++a) {
    const double theta = a * pi / steps;
    if (avoid && angle_distance(theta, *avoid) < min_separation) continue;
    const double nx = -std::sin(theta), ny = std::cos(theta);
    // The projections stay in the previous angle's order and are insertion-sorted: from one
    // angle to the next only nearly collinear pairs swap, so this costs about m, not
    // m log m (the scan runs once per permutation of the significance test).
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Point& p = pts[order[i]];
      proj[i] = {p.x * nx + p.y * ny, p.w};
    }
    if (first_angle) {  // the first order comes from a full sort
      std::vector<std::size_t> perm(proj.size());
      std::iota(perm.begin(), perm.end(), std::size_t{0});
      std::sort(perm.begin(), perm.end(), [&](std::size_t a, std::size_t b) { return proj[a] < proj[b]; });
      std::vector<std::pair<double, double>> p2(proj.size());
      std::vector<int> o2(proj.size());
      for (std::size_t i = 0; i < perm.size(); ++i) {
        p2[i] = proj[perm[i]];
        o2[i] = order[perm[i]];
      }
      proj.swap(p2);
      order.swap(o2);
      first_angle = false;
    }
    for (std::size_t i = 1; i < proj.size(); ++i) {
      const auto key = proj[i];
      const int ki = order[i];
      std::size_t j = i;
      for (; j > 0 && key < proj[j - 1]; --j) {
        proj[j] = proj[j - 1];
        order[j] = order[j - 1];
      }
      proj[j] = key;
      order[j] = ki;
    }
    double sum = 0, wrho = 0;
    std::size_t lo = 0;
    for (std::size_t hi = 0; hi < proj.size(); ++hi) {
      sum += proj[hi].second;
      wrho += proj[hi].second * proj[hi].first;
      while (proj[hi].first - proj[lo].first > W) {
        sum -= proj[lo].second;
        wrho -= proj[lo].second * proj[lo].first;
        ++lo;
      }
      if (sum > best) {
        best = sum;
        const double rho = wrho / sum;
        line.theta = theta;
        line.cx = rho * nx;
        line.cy = rho * ny;
      }
    }
  }
  if (best <= 0) return std::nullopt;
  return line;
}

struct Moments {
  double w = 0, w2 = 0, mx = 0, my = 0, sxx = 0, sxy = 0, syy = 0;
  double l1 = 0, l2 = 0, major = 0;  // eigenvalues and major direction
};

Moments moments(const std::vector<Point>& pts, const std::vector<int>& idx) {
  Moments m;
  for (int i : idx) {
    m.w += pts[i].w;
    m.w2 += pts[i].w * pts[i].w;
    m.mx += pts[i].w * pts[i].x;
    m.my += pts[i].w * pts[i].y;
  }
  if (!(m.w > 0)) return m;
  m.mx /= m.w;
  m.my /= m.w;
  for (int i : idx) {
    const double dx = pts[i].x - m.mx, dy = pts[i].y - m.my;
    m.sxx += pts[i].w * dx * dx;
    m.sxy += pts[i].w * dx * dy;
    m.syy += pts[i].w * dy * dy;
  }
  m.sxx /= m.w;
  m.sxy /= m.w;
  m.syy /= m.w;
  const double mean = 0.5 * (m.sxx + m.syy), radius = std::hypot(0.5 * (m.sxx - m.syy), m.sxy);
  m.l1 = mean + radius;
  m.l2 = mean - radius;
  m.major = fold(0.5 * std::atan2(2.0 * m.sxy, m.sxx - m.syy));
  return m;
}

std::vector<int> members_of(const std::vector<Point>& pts, const Strip& s) {
  std::vector<int> idx;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (std::abs(s.line.offset(pts[i].x, pts[i].y)) <= s.h) idx.push_back(static_cast<int>(i));
  return idx;
}

struct Fit {
  Line line;
  double angle_std_error_rad = nan;
  int slices = 0;
};

// Slice fit of the centre line (see the header), PCA fallback.
Fit fit_line(const std::vector<Point>& pts, const std::vector<int>& idx, const Strip& strip, double W,
             const Rect& domain, const std::optional<Strip>& other) {
  Fit fit;
  const Moments m = moments(pts, idx);
  Line base = strip.line;
  // Re-anchor the line at the members' centroid projected onto it.
  {
    const double s0 = base.along(m.mx, m.my);
    const double cx = base.cx + s0 * base.tx(), cy = base.cy + s0 * base.ty();
    base.cx = cx;
    base.cy = cy;
  }
  double smin = std::numeric_limits<double>::infinity(), smax = -smin;
  for (int i : idx) {
    const double s = base.along(pts[i].x, pts[i].y);
    smin = std::min(smin, s);
    smax = std::max(smax, s);
  }
  const int nslices = std::max(1, static_cast<int>(std::floor((smax - smin) / W)));
  const double ds = (smax - smin) / nslices;
  std::vector<double> sw(nslices, 0), ss(nslices, 0), sr(nslices, 0);
  std::vector<int> count(nslices, 0);
  for (int i : idx) {
    const double s = base.along(pts[i].x, pts[i].y), r = base.offset(pts[i].x, pts[i].y);
    int k = ds > 0 ? static_cast<int>((s - smin) / ds) : 0;
    k = std::clamp(k, 0, nslices - 1);
    sw[k] += pts[i].w;
    ss[k] += pts[i].w * s;
    sr[k] += pts[i].w * r;
    ++count[k];
  }
  std::vector<double> xs, ys, ws;
  const double tx = base.tx(), ty = base.ty(), nx = -ty, ny = tx;
  for (int k = 0; k < nslices; ++k) {
    if (count[k] < 2 || !(sw[k] > 0)) continue;
    const double s_lo = smin + k * ds, s_hi = s_lo + ds;
    bool ok = true;
    double r2min = std::numeric_limits<double>::infinity(), r2max = -r2min;
    for (double s : {s_lo, s_hi})
      for (double r : {-strip.h, strip.h}) {
        const double x = base.cx + s * tx + r * nx, y = base.cy + s * ty + r * ny;
        if (!domain.contains(x, y)) ok = false;
        if (other) {
          const double r2 = other->line.offset(x, y);
          r2min = std::min(r2min, r2);
          r2max = std::max(r2max, r2);
        }
      }
    if (other && r2min <= other->h && r2max >= -other->h) ok = false;  // crosses the other band
    if (!ok) continue;
    xs.push_back(ss[k] / sw[k]);
    ys.push_back(sr[k] / sw[k]);
    ws.push_back(sw[k]);
  }
  if (xs.size() >= 3) {
    double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, chisq = 0;
    gsl_fit_wlinear(xs.data(), 1, ws.data(), 1, ys.data(), 1, xs.size(), &c0, &c1, &cov00, &cov01, &cov11, &chisq);
    fit.line.theta = fold(base.theta + std::atan(c1));
    fit.line.cx = base.cx + c0 * nx;
    fit.line.cy = base.cy + c0 * ny;
    const double dof = static_cast<double>(xs.size()) - 2.0;
    fit.angle_std_error_rad = std::sqrt(cov11 * chisq / dof) / (1.0 + c1 * c1);
    fit.slices = static_cast<int>(xs.size());
    return fit;
  }
  // Weighted PCA fallback; standard error of a principal axis ~ sqrt(l1 l2 / ((n-1)(l1-l2)^2)).
  fit.line.theta = m.major;
  fit.line.cx = m.mx;
  fit.line.cy = m.my;
  const double n_eff = m.w2 > 0 ? m.w * m.w / m.w2 : 0;
  if (n_eff > 1 && m.l1 > m.l2) fit.angle_std_error_rad = std::sqrt(m.l1 * m.l2 / ((n_eff - 1) * (m.l1 - m.l2) * (m.l1 - m.l2)));
  fit.slices = 0;
  return fit;
}

struct BandState {
  Strip strip;
  Fit fit;
  std::vector<int> idx;
};

// Steps 4-5 of the header, iterated from an initial line.
BandState refine(const std::vector<Point>& pts, Line start, double W, const Rect& domain,
                 const std::optional<Strip>& other, double h0) {
  BandState b;
  b.strip = {start, h0};
  for (int iter = 0; iter < 30; ++iter) {
    std::vector<int> idx = members_of(pts, b.strip);
    if (idx.size() < 3) {
      b.idx = idx;
      break;
    }
    Fit fit = fit_line(pts, idx, b.strip, W, domain, other);
    double sw = 0, srr = 0;
    for (int i : idx) {
      const double r = fit.line.offset(pts[i].x, pts[i].y);
      sw += pts[i].w;
      srr += pts[i].w * r * r;
    }
    const double sigma = sw > 0 ? std::sqrt(srr / sw) : 0;
    const Strip next{fit.line, std::max(W, 2.5 * sigma)};
    const bool settled = idx == b.idx && angle_distance(next.line.theta, b.strip.line.theta) < 1e-12 &&
                         std::abs(next.h - b.strip.h) <= 1e-12 * W;
    b.idx = std::move(idx);
    b.fit = fit;
    b.strip = next;
    if (settled) break;
  }
  return b;
}

ShearBand describe(const std::vector<Point>& pts, const BandState& b, double mean_unselected, double selected_weight) {
  ShearBand band;
  const Line& line = b.strip.line;
  band.angle_rad = fold(line.theta);
  band.angle_std_error_rad = b.fit.angle_std_error_rad;
  band.slices_used = b.fit.slices;
  double sw = 0, srr = 0, smin = std::numeric_limits<double>::infinity(), smax = -smin, sf = 0, ss = 0;
  for (int i : b.idx) {
    const double r = line.offset(pts[i].x, pts[i].y), s = line.along(pts[i].x, pts[i].y);
    sw += pts[i].w;
    srr += pts[i].w * r * r;
    ss += pts[i].w * s;
    smin = std::min(smin, s);
    smax = std::max(smax, s);
    sf += pts[i].w;
    band.members.push_back(pts[i].index);
  }
  std::sort(band.members.begin(), band.members.end());
  if (sw > 0) {
    const double s0 = ss / sw;
    band.cx = line.cx + s0 * line.tx();
    band.cy = line.cy + s0 * line.ty();
    band.thickness = std::sqrt(12.0 * srr / sw);
    band.length = smax - smin;
  } else {
    band.cx = line.cx;
    band.cy = line.cy;
  }
  const Moments m = moments(pts, b.idx);
  band.elongation = m.l1 > 0 ? 1.0 - m.l2 / m.l1 : 0.0;
  const double mean_members = b.idx.empty() ? 0.0 : sf / b.idx.size();
  band.contrast = mean_unselected > 0 ? mean_members / mean_unselected : std::numeric_limits<double>::infinity();
  band.weight_share = selected_weight > 0 ? sf / selected_weight : 0.0;
  return band;
}

}  // namespace

std::vector<double> band_indicator(const LocalStrain& strain, std::span<const double> rotation_increments_rad,
                                   double rotation_weight_per_rad) {
  const std::size_t n = strain.deviatoric.size();
  if (!rotation_increments_rad.empty() && rotation_increments_rad.size() != n)
    throw std::invalid_argument("band_indicator: " + std::to_string(rotation_increments_rad.size()) +
                                " rotation increments for " + std::to_string(n) + " particles");
  if (!(rotation_weight_per_rad >= 0))
    throw std::invalid_argument("band_indicator: rotation_weight_per_rad must be >= 0");
  std::vector<double> f(strain.deviatoric);
  if (rotation_increments_rad.empty() || rotation_weight_per_rad == 0) return f;
  std::vector<double> sorted(rotation_increments_rad.begin(), rotation_increments_rad.end());
  for (double r : sorted)
    if (!std::isfinite(r)) throw std::invalid_argument("band_indicator: a rotation increment is not finite");
  std::sort(sorted.begin(), sorted.end());
  const std::size_t m = sorted.size();
  const double median = m % 2 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
  for (std::size_t i = 0; i < n; ++i) f[i] += rotation_weight_per_rad * std::abs(rotation_increments_rad[i] - median);
  return f;
}

ShearBandResult detect_shear_bands(std::span<const double> xy, std::span<const double> field,
                                   const ShearBandOptions& options) {
  if (xy.size() % 2 != 0 || field.size() != xy.size() / 2)
    throw std::invalid_argument("detect_shear_bands: " + std::to_string(xy.size()) + " coordinates for " +
                                std::to_string(field.size()) + " field values");
  if (options.bands != 1 && options.bands != 2)
    throw std::invalid_argument("detect_shear_bands: bands must be 1 or 2, got " + std::to_string(options.bands));
  if (!(options.angle_step_rad > 0 && options.angle_step_rad <= pi / 18))
    throw std::invalid_argument("detect_shear_bands: angle_step_rad must lie in (0, 10 deg]");
  if (!(options.window_width >= 0)) throw std::invalid_argument("detect_shear_bands: window_width must be >= 0");
  if (!(options.min_separation_rad > 0 && options.min_separation_rad < pi / 2))
    throw std::invalid_argument("detect_shear_bands: min_separation_rad must lie in (0, pi/2)");
  if (options.threshold_rule != ThresholdRule::otsu &&
      !(options.threshold_parameter >= 0 && options.threshold_parameter <= 1))
    throw std::invalid_argument("detect_shear_bands: threshold_parameter must lie in [0, 1]");
  if (!(options.permutations >= 0 && options.permutations <= 1000000))
    throw std::invalid_argument("detect_shear_bands: permutations must lie in [0, 1e6]");
  if (!(options.significance_level > 0 && options.significance_level < 1))
    throw std::invalid_argument("detect_shear_bands: significance_level must lie in (0, 1)");
  if (!(options.max_thickness_fraction > 0))
    throw std::invalid_argument("detect_shear_bands: max_thickness_fraction must be > 0");

  const std::size_t n = field.size();
  const Adjacency adj = delaunay_neighbours(xy);  // checks finiteness and coincident points
  Rect domain{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
              std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  std::size_t finite = 0;
  for (std::size_t i = 0; i < n; ++i) {
    domain.xmin = std::min(domain.xmin, xy[2 * i]);
    domain.xmax = std::max(domain.xmax, xy[2 * i]);
    domain.ymin = std::min(domain.ymin, xy[2 * i + 1]);
    domain.ymax = std::max(domain.ymax, xy[2 * i + 1]);
    if (std::isfinite(field[i])) ++finite;
  }
  // Strip width: 3 x median nearest-neighbour distance (the nearest neighbour is a Delaunay neighbour).
  double W = options.window_width;
  if (W == 0 && finite >= 3) {
    std::vector<double> nn;
    for (std::size_t i = 0; i < n; ++i) {
      double d = std::numeric_limits<double>::infinity();
      for (int j : adj.of(i)) d = std::min(d, std::hypot(xy[2 * j] - xy[2 * i], xy[2 * j + 1] - xy[2 * i + 1]));
      if (std::isfinite(d)) nn.push_back(d);
    }
    if (!nn.empty()) {
      std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
      W = 3.0 * nn[nn.size() / 2];
    }
  }
  ShearBandResult out;
  if (finite < 3 || W == 0) {
    out.selected.assign(n, 0);
    out.threshold = nan;
  } else {
    out = detail::detect_candidates(xy, field, options, W, domain);
  }
  detail::assess_significance(xy, field, options, W, domain, out);
  return out;
}

namespace detail {

ShearBandResult detect_candidates(std::span<const double> xy, std::span<const double> field,
                                  const ShearBandOptions& options, double W, const Rect& domain) {
  const std::size_t n = field.size();
  ShearBandResult out;
  out.selected.assign(n, 0);
  std::vector<double> values;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(field[i])) values.push_back(field[i]);
  if (values.size() < 3) {
    out.threshold = nan;
    return out;
  }
  switch (options.threshold_rule) {
    case ThresholdRule::otsu: out.threshold = otsu_threshold(values); break;
    case ThresholdRule::fraction_of_max:
      out.threshold = options.threshold_parameter * *std::max_element(values.begin(), values.end());
      break;
    case ThresholdRule::quantile: {
      std::sort(values.begin(), values.end());
      const double pos = options.threshold_parameter * (values.size() - 1);
      const std::size_t i = static_cast<std::size_t>(pos);
      const double frac = pos - i;
      out.threshold = i + 1 < values.size() ? values[i] + frac * (values[i + 1] - values[i]) : values[i];
      break;
    }
  }
  std::vector<Point> pts;
  double selected_weight = 0, unselected_sum = 0;
  std::size_t unselected = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(field[i])) continue;
    if (field[i] > out.threshold) {
      out.selected[i] = 1;
      pts.push_back({xy[2 * i], xy[2 * i + 1], field[i], static_cast<int>(i)});
      selected_weight += field[i];
    } else {
      unselected_sum += field[i];
      ++unselected;
    }
  }
  const double mean_unselected = unselected > 0 ? unselected_sum / unselected : 0.0;
  if (pts.size() < 3 || !(selected_weight > 0)) return out;

  const std::optional<Line> first = hough(pts, W, options.angle_step_rad, std::nullopt, options.min_separation_rad);
  if (!first) return out;
  BandState b1 = refine(pts, *first, W, domain, std::nullopt, W);
  if (options.bands == 1) {
    out.bands.push_back(describe(pts, b1, mean_unselected, selected_weight));
    return out;
  }
  // Second band: the strongest strip among the points the first band does not hold.
  std::vector<Point> rest;
  {
    std::vector<char> in1(pts.size(), 0);
    for (int i : b1.idx) in1[i] = 1;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (!in1[i]) rest.push_back(pts[i]);
  }
  const std::optional<Line> second =
      rest.size() >= 3 ? hough(rest, W, options.angle_step_rad, b1.strip.line.theta, options.min_separation_rad) : std::nullopt;
  if (!second) {
    out.bands.push_back(describe(pts, b1, mean_unselected, selected_weight));
    return out;
  }
  BandState b2 = refine(pts, *second, W, domain, b1.strip, W);
  for (int round = 0; round < 3; ++round) {
    b1 = refine(pts, b1.strip.line, W, domain, b2.strip, b1.strip.h);
    b2 = refine(pts, b2.strip.line, W, domain, b1.strip, b2.strip.h);
  }
  ShearBand s1 = describe(pts, b1, mean_unselected, selected_weight);
  ShearBand s2 = describe(pts, b2, mean_unselected, selected_weight);
  if (s2.weight_share > s1.weight_share) std::swap(s1, s2);
  out.bands.push_back(std::move(s1));
  out.bands.push_back(std::move(s2));
  return out;
}

}  // namespace detail

BandTheory band_theory_angles(double phi_rad, double psi_rad) {
  if (!std::isfinite(phi_rad) || !std::isfinite(psi_rad))
    throw std::invalid_argument("band_theory_angles: phi_rad and psi_rad must be finite");
  BandTheory t;
  t.mohr_coulomb_rad = 0.25 * pi + 0.5 * phi_rad;
  t.roscoe_rad = 0.25 * pi + 0.5 * psi_rad;
  t.arthur_rad = 0.25 * pi + 0.25 * (phi_rad + psi_rad);
  return t;
}

double inclination_to_minor_axis_rad(double theta_rad) {
  const double t = fold(theta_rad);
  return std::min(t, pi - t);
}

}  // namespace dda::analysis
