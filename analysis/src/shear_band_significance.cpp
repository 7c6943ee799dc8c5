// SPDX-License-Identifier: MIT
// Step 7 of dda/analysis/shear_band.h: is a fitted band more than the strongest strip of a
// homogeneous field? The formulas and the thresholds' reasons are in docs/shear_band.md.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "shear_band_detail.h"

namespace dda::analysis::detail {
namespace {

const double nan = std::numeric_limits<double>::quiet_NaN();

// R^2 of the two-level model f = m_in inside the strip |r| <= t/2 of the band, m_out
// outside, over the particles with a finite value:
//   R^2 = (n_in n_out / n) (m_in - m_out)^2 / sum_i (f_i - m)^2,
// the between-group share of the total sum of squares. It is scale free (a field and any
// multiple of it score alike), bounded by 1 and signed by the band's meaning: a strip whose
// mean is not above the rest explains nothing (0). The strip is the reported band (its line
// and thickness), all particles counted, not only the selected ones: what is tested is the
// band as reported.
double explained_variance(std::span<const double> xy, std::span<const double> field, const ShearBand& b) {
  const double tx = std::cos(b.angle_rad), ty = std::sin(b.angle_rad), half = 0.5 * b.thickness;
  double sum_in = 0, sum_out = 0, sum = 0, sum2 = 0;
  std::size_t n_in = 0, n_out = 0;
  for (std::size_t i = 0; i < field.size(); ++i) {
    const double f = field[i];
    if (!std::isfinite(f)) continue;
    const double r = -(xy[2 * i] - b.cx) * ty + (xy[2 * i + 1] - b.cy) * tx;
    if (std::abs(r) <= half) {
      sum_in += f;
      ++n_in;
    } else {
      sum_out += f;
      ++n_out;
    }
    sum += f;
  }
  const std::size_t n = n_in + n_out;
  if (n_in == 0 || n_out == 0) return 0.0;
  const double mean = sum / n;
  for (double f : field)
    if (std::isfinite(f)) sum2 += (f - mean) * (f - mean);
  const double m_in = sum_in / n_in, m_out = sum_out / n_out;
  if (!(sum2 > 0) || !(m_in > m_out)) return 0.0;
  const double between = static_cast<double>(n_in) * static_cast<double>(n_out) / n * (m_in - m_out) * (m_in - m_out);
  return std::min(1.0, between / sum2);
}

// Uniform integer in [0, k] from mt19937_64 by rejection: std::uniform_int_distribution
// and std::shuffle are implementation defined, so they would give other p-values on
// another standard library; this depends only on the generator, which the standard fixes.
std::uint64_t uniform_upto(std::mt19937_64& g, std::uint64_t k) {
  const std::uint64_t range = k + 1;
  if (range == 0) return g();
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t v;
  do v = g();
  while (v >= limit);
  return v % range;
}

double quantile(const std::vector<double>& sorted, double q) {
  const double pos = q * (sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double frac = pos - i;
  return i + 1 < sorted.size() ? sorted[i] + frac * (sorted[i + 1] - sorted[i]) : sorted[i];
}

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

void assess_significance(std::span<const double> xy, std::span<const double> field, const ShearBandOptions& options,
                         double W, const Rect& domain, ShearBandResult& result) {
  result.specimen_size = std::isfinite(domain.xmin) ? std::min(domain.xmax - domain.xmin, domain.ymax - domain.ymin) : 0.0;
  result.significant = false;
  if (result.bands.empty()) {
    result.reason = "no localisation: no particle above the threshold (a uniform field)";
    return;
  }
  for (ShearBand& b : result.bands) b.explained_variance = explained_variance(xy, field, b);
  result.statistic = result.bands[0].explained_variance;

  // Null distribution: the finite values shuffled among the particles that carry them
  // (positions, NaN pattern and the multiset of values fixed, so the threshold is too),
  // each shuffle detected with the same options; its strongest band's R^2.
  std::vector<std::size_t> slots;
  for (std::size_t i = 0; i < field.size(); ++i)
    if (std::isfinite(field[i])) slots.push_back(i);
  std::vector<double> shuffled(field.begin(), field.end()), null;
  null.reserve(options.permutations);
  std::mt19937_64 gen(options.seed);
  for (int k = 0; k < options.permutations; ++k) {
    for (std::size_t a = slots.size(); a > 1; --a) {
      const std::size_t j = uniform_upto(gen, a - 1);
      std::swap(shuffled[slots[a - 1]], shuffled[slots[j]]);
    }
    const ShearBandResult r = detect_candidates(xy, shuffled, options, W, domain);
    double best = 0;
    for (const ShearBand& b : r.bands) best = std::max(best, explained_variance(xy, shuffled, b));
    null.push_back(best);
  }
  result.permutations = options.permutations;
  if (!null.empty()) {
    std::vector<double> sorted(null);
    std::sort(sorted.begin(), sorted.end());
    result.null_median = quantile(sorted, 0.5);
    result.null_q95 = quantile(sorted, 0.95);
    result.null_q99 = quantile(sorted, 0.99);
  }

  const double max_thickness = options.max_thickness_fraction * result.specimen_size;
  std::string reason;
  for (std::size_t k = 0; k < result.bands.size(); ++k) {
    ShearBand& b = result.bands[k];
    std::string why;
    const auto add = [&](const std::string& w) { why += (why.empty() ? "" : ", ") + w; };
    if (!null.empty()) {
      // p = (1 + #{R2* >= R2}) / (N + 1): the observed field counts as one of the
      // permutations, so p is never 0 and is exact under exchangeability.
      const auto exceed = std::count_if(null.begin(), null.end(), [&](double t) { return t >= b.explained_variance; });
      b.p_value = (1.0 + static_cast<double>(exceed)) / (1.0 + static_cast<double>(null.size()));
      if (!(b.p_value <= options.significance_level))
        add(format("R2 = %.3g is within a homogeneous field's (p = %.3g > %.3g)", b.explained_variance, b.p_value,
                   options.significance_level));
    } else {
      add("not tested (permutations = 0)");
    }
    if (b.thickness > max_thickness)
      add(format("thickness %.3g m is over %.2g of the specimen's smaller side %.3g m (diffuse)", b.thickness,
                 options.max_thickness_fraction, result.specimen_size));
    if (!why.empty()) why = "no localisation: " + why;
    b.significant = why.empty();
    result.significant = result.significant || b.significant;
    if (why.empty()) continue;
    if (!reason.empty()) reason += "; ";
    if (result.bands.size() > 1) reason += "band " + std::to_string(k + 1) + ": ";
    reason += why;
  }
  result.p_value = result.bands[0].p_value;
  result.reason = result.significant ? std::string{} : reason;
}

}  // namespace dda::analysis::detail
