// SPDX-License-Identifier: MIT
// Per-particle rotation: increments between two snapshots and their statistics.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "dda/analysis/snapshot.h"

namespace dda::analysis {

// #particles rotation increments (rad, counter-clockwise positive) over the window
// [before, after]:  d_theta_i = after.rotation_rad[i] - before.rotation_rad[i].
// The rotations are the engine's cumulative, unwrapped rigid rotations, so increments of
// more than one turn are kept (no wrapping to (-pi, pi]). Particles are matched by index.
// Throws std::invalid_argument if a snapshot is invalid or the particle counts differ.
std::vector<double> rotation_increments_rad(const Snapshot& before, const Snapshot& after);

struct RotationStatistics {
  std::size_t count = 0;    // number of values
  double mean_rad = 0;      // (1/N) sum theta_i (rad)
  double std_dev_rad = 0;   // sample standard deviation, sqrt(sum (theta_i - mean)^2 / (N-1)) (rad); 0 if N = 1
  double mean_abs_rad = 0;  // (1/N) sum |theta_i| (rad)
  double rms_rad = 0;       // sqrt((1/N) sum theta_i^2) (rad)
  double min_rad = 0, max_rad = 0;
  double p05_rad = 0, p25_rad = 0, median_rad = 0, p75_rad = 0, p95_rad = 0;  // percentiles (rad), see percentile
  double fraction_ccw = 0;  // share of values > 0
};

// Statistics of a rotation field (rad) via GSL (gsl_stats_mean, gsl_stats_sd,
// gsl_stats_quantile_from_sorted_data). Throws std::invalid_argument if `rotations_rad` is
// empty or holds a non-finite value.
RotationStatistics rotation_statistics(std::span<const double> rotations_rad);

// Percentile of a field (any unit): fraction f in [0, 1]; GSL's linear interpolation of
// the sorted data, q(f) = x_(i) + (x_(i+1) - x_(i)) (f (N-1) - i) with i = floor(f (N-1)).
// Throws std::invalid_argument if empty, non-finite values, or f outside [0, 1].
double percentile(std::span<const double> values, double fraction);

}  // namespace dda::analysis
