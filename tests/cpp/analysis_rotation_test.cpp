// SPDX-License-Identifier: MIT
// Rotation increments and statistics (dda/analysis/rotation.h).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dda/analysis/rotation.h"

namespace da = dda::analysis;

namespace {

da::Snapshot row(int n) {
  da::Snapshot s;
  for (int i = 0; i < n; ++i) da::append_regular_polygon(s, 0.02 * i + 0.01, 0.01, 0.01, 11, std::numbers::pi / 2);
  s.box = {0.0, 0.02 * n, 0.0, 0.02};
  return s;
}

}  // namespace

TEST(AnalysisRotation, IncrementsAreDifferencesOfUnwrappedRotations) {
  da::Snapshot a = row(3), b = row(3);
  a.rotation_rad = {0.1, -0.2, 3.0};
  b.rotation_rad = {0.4, -0.7, 3.0 + 2 * std::numbers::pi + 0.5};  // more than a turn: kept, not wrapped
  const std::vector<double> d = da::rotation_increments_rad(a, b);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d[0], 0.3);
  EXPECT_DOUBLE_EQ(d[1], -0.5);
  EXPECT_NEAR(d[2], 2 * std::numbers::pi + 0.5, 1e-15);
}

TEST(AnalysisRotation, MismatchedSnapshotsThrow) {
  EXPECT_THROW(da::rotation_increments_rad(row(3), row(4)), std::invalid_argument);
}

TEST(AnalysisRotation, StatisticsMatchClosedForms) {
  // Values -5..-1, 1..5 scaled by 0.01 rad: mean 0, sample variance sum(k^2)*2/9 = 110/9.
  std::vector<double> v;
  for (int k = 1; k <= 5; ++k) {
    v.push_back(0.01 * k);
    v.push_back(-0.01 * k);
  }
  const da::RotationStatistics s = da::rotation_statistics(v);
  EXPECT_EQ(s.count, 10u);
  EXPECT_NEAR(s.mean_rad, 0.0, 1e-17);
  EXPECT_NEAR(s.std_dev_rad, 0.01 * std::sqrt(110.0 / 9.0), 1e-15);
  EXPECT_NEAR(s.mean_abs_rad, 0.03, 1e-15);
  EXPECT_NEAR(s.rms_rad, 0.01 * std::sqrt(11.0), 1e-15);
  EXPECT_DOUBLE_EQ(s.min_rad, -0.05);
  EXPECT_DOUBLE_EQ(s.max_rad, 0.05);
  EXPECT_DOUBLE_EQ(s.fraction_ccw, 0.5);
  // Sorted: -5..-1, 1..5 (x0.01). GSL: q(f) = x_i + (x_{i+1}-x_i)(f(N-1)-i), i = floor(f(N-1)).
  EXPECT_NEAR(s.median_rad, 0.0, 1e-17);          // between -1 and 1
  EXPECT_NEAR(s.p25_rad, -0.0275, 1e-15);         // f(N-1) = 2.25: -3 + 0.25*1
  EXPECT_NEAR(s.p75_rad, 0.0275, 1e-15);
  EXPECT_NEAR(s.p05_rad, -0.0455, 1e-15);         // 0.45: -5 + 0.45
  EXPECT_NEAR(s.p95_rad, 0.0455, 1e-15);
}

TEST(AnalysisRotation, PercentileOfUnsortedData) {
  const std::vector<double> v = {9, 1, 5, 3, 7};
  EXPECT_DOUBLE_EQ(da::percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(da::percentile(v, 0.5), 5.0);
  EXPECT_DOUBLE_EQ(da::percentile(v, 0.625), 6.0);
  EXPECT_DOUBLE_EQ(da::percentile(v, 1.0), 9.0);
  EXPECT_THROW(da::percentile(v, 1.5), std::invalid_argument);
  EXPECT_THROW(da::percentile(std::vector<double>{}, 0.5), std::invalid_argument);
  EXPECT_THROW(da::rotation_statistics(std::vector<double>{1.0, std::nan("")}), std::invalid_argument);
}

TEST(AnalysisRotation, SingleValueHasZeroSpread) {
  const da::RotationStatistics s = da::rotation_statistics(std::vector<double>{-0.2});
  EXPECT_DOUBLE_EQ(s.mean_rad, -0.2);
  EXPECT_DOUBLE_EQ(s.std_dev_rad, 0.0);
  EXPECT_DOUBLE_EQ(s.mean_abs_rad, 0.2);
  EXPECT_DOUBLE_EQ(s.median_rad, -0.2);
}
