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

std::vector<double> rotation_increments(const Snapshot& before, const Snapshot& after) {
  validate(before);
  validate(after);
  if (before.particle_count() != after.particle_count())
    throw std::invalid_argument("rotation_increments: before has " + std::to_string(before.particle_count()) +
                                " particles, after has " + std::to_string(after.particle_count()));
  std::vector<double> d(before.particle_count());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = after.rotation[i] - before.rotation[i];
  return d;
}

double percentile(std::span<const double> values, double fraction) {
  if (!(fraction >= 0 && fraction <= 1))
    throw std::invalid_argument("percentile: fraction must lie in [0, 1]");
  const std::vector<double> v = sorted_finite(values, "percentile");
  return gsl_stats_quantile_from_sorted_data(v.data(), 1, v.size(), fraction);
}

RotationStatistics rotation_statistics(std::span<const double> rotations) {
  const std::vector<double> v = sorted_finite(rotations, "rotation_statistics");
  RotationStatistics s;
  const std::size_t n = v.size();
  s.count = n;
  s.mean = gsl_stats_mean(v.data(), 1, n);
  s.std_dev = n > 1 ? gsl_stats_sd_m(v.data(), 1, n, s.mean) : 0.0;
  double abs_sum = 0, sq_sum = 0;
  std::size_t ccw = 0;
  for (double x : v) {
    abs_sum += std::abs(x);
    sq_sum += x * x;
    if (x > 0) ++ccw;
  }
  s.mean_abs = abs_sum / n;
  s.rms = std::sqrt(sq_sum / n);
  s.min = v.front();
  s.max = v.back();
  s.p05 = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.05);
  s.p25 = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.25);
  s.median = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.50);
  s.p75 = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.75);
  s.p95 = gsl_stats_quantile_from_sorted_data(v.data(), 1, n, 0.95);
  s.fraction_ccw = static_cast<double>(ccw) / n;
  return s;
}

}  // namespace dda::analysis
