// SPDX-License-Identifier: MIT
#include "dda/analysis/rotation.h"

#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dda::analysis {
namespace {

std::vector<double> sorted_finite(std::span<const double> values, const char* who) {
  if (values.empty()) throw std::invalid_argument(std::string(who) + ": no values");
  std::vector<double> v(values.begin(), values.end());
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string(who) + ": value " + std::to_string(i) + " is not finite");
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

std::vector<double> rotation_increments_rad(const Snapshot& before, const Snapshot& after) {
  validate(before);
  validate(after);
  if (before.particle_count() != after.particle_count())
    throw std::invalid_argument("rotation_increments_rad: before has " + std::to_string(before.particle_count()) +
                                " particles, after has " + std::to_string(after.particle_count()));
  std::vector<double> d(before.particle_count());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = after.rotation_rad[i] - before.rotation_rad[i];
  return d;
}

double percentile(std::span<const double> values, double fraction) {
  if (!(fraction >= 0 && fraction <= 1))
    throw std::invalid_argument("percentile: fraction must lie in [0, 1]");
  const std::vector<double> v = sorted_finite(values, "percentile");
  return gsl_stats_quantile_from_sorted_data(v.data(), 1, v.size(), fraction);
}

RotationStatistics rotation_statistics(std::span<const double> rotations_rad) {
  const std::vector<double> v = sorted_finite(rotations_rad, "rotation_statistics");
  RotationStatistics s;
  const std::size_t n = v.size();
  s.count = n;
  s.mean_rad = gsl_stats_mean(v.data(), 1, n);
  s.std_dev_rad = n > 1 ? gsl_stats_sd_m(v.data(), 1, n, s.mean_rad) : 0.0;
  double abs_sum = 0, sq_sum = 0;
  std::size_t ccw = 0;
  for (double x : v) {
    abs_sum += std::abs(x);
    sq_sum += x * x;
    if (x > 0) ++ccw;
  }
  s.mean_abs_rad = abs_sum / n;
  s.rms_rad = std::sqrt(sq_sum / n);
  s.min_rad = v.front();
  s.max_rad = v.back();
  s.p05_rad = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.05);
  s.p25_rad = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.25);
  s.median_rad = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.50);
  s.p75_rad = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.75);
  s.p95_rad = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.95);
  s.fraction_ccw = static_cast<double>(ccw) / n;
  return s;
}

}  // namespace dda::analysis
