// SPDX-License-Identifier: MIT
// Best-fit local displacement gradient over Delaunay neighbours (dda/analysis/local_strain.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dda/analysis/local_strain.h"

namespace da = dda::analysis;

namespace {

struct Lcg {
  std::uint64_t state;
  double operator()() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  }
};

// Jittered square grid of n x n points with spacing h (jitter +-0.3 h).
std::vector<double> jittered_grid(int n, double h, std::uint64_t seed) {
  Lcg rng{seed};
  std::vector<double> xy;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      xy.push_back((i + 0.6 * (rng() - 0.5)) * h);
      xy.push_back((j + 0.6 * (rng() - 0.5)) * h);
    }
  return xy;
}

// x_after = x + L x + u0.
std::vector<double> affine(const std::vector<double>& xy, double lxx, double lxy, double lyx, double lyy) {
  std::vector<double> out(xy.size());
  for (std::size_t i = 0; i < xy.size() / 2; ++i) {
    const double x = xy[2 * i], y = xy[2 * i + 1];
    out[2 * i] = x + lxx * x + lxy * y + 1e-3;
    out[2 * i + 1] = y + lyx * x + lyy * y - 2e-3;
  }
  return out;
}

}  // namespace

TEST(AnalysisLocalStrain, AffineFieldIsRecoveredAtEveryParticle) {
  const std::vector<double> before = jittered_grid(12, 0.01, 7);
  const double lxx = 0.003, lxy = -0.002, lyx = 0.0045, lyy = -0.001;
  const da::LocalStrain s = da::local_strain(before, affine(before, lxx, lxy, lyx, lyy));
  const double exy = 0.5 * (lxy + lyx);
  const double ed = 2 * std::hypot(0.5 * (lxx - lyy), exy);
  const double theta1 = std::fmod(0.5 * std::atan2(2 * exy, lxx - lyy) + std::numbers::pi, std::numbers::pi);
  for (std::size_t i = 0; i < s.valid.size(); ++i) {
    ASSERT_TRUE(s.valid[i]) << i;
    EXPECT_GE(s.neighbour_count[i], 2);
    EXPECT_NEAR(s.gradient[4 * i + 0], lxx, 1e-13) << i;
    EXPECT_NEAR(s.gradient[4 * i + 1], lxy, 1e-13) << i;
    EXPECT_NEAR(s.gradient[4 * i + 2], lyx, 1e-13) << i;
    EXPECT_NEAR(s.gradient[4 * i + 3], lyy, 1e-13) << i;
    EXPECT_NEAR(s.volumetric[i], -(lxx + lyy), 1e-13) << i;
    EXPECT_NEAR(s.deviatoric[i], ed, 1e-13) << i;
    EXPECT_NEAR(s.spin_rad[i], 0.5 * (lyx - lxy), 1e-13) << i;
    EXPECT_NEAR(s.principal_direction_rad[i], theta1, 1e-9) << i;
  }
}

TEST(AnalysisLocalStrain, CompressionIsPositiveVolumetricStrain) {
  const std::vector<double> before = jittered_grid(6, 0.01, 3);
  const double e = 1e-3;
  const da::LocalStrain s = da::local_strain(before, affine(before, -e, 0, 0, -e));
  for (double v : s.volumetric) EXPECT_NEAR(v, 2 * e, 1e-14);
  for (double d : s.deviatoric) EXPECT_NEAR(d, 0.0, 1e-14);
}

TEST(AnalysisLocalStrain, SimpleShearAndRigidRotation) {
  const std::vector<double> before = jittered_grid(8, 0.01, 11);
  const double g = 0.02;
  // Simple shear u = g y: eps_d = g, eps_v = 0, spin = -g/2, extension axis at 45 deg.
  const da::LocalStrain s = da::local_strain(before, affine(before, 0, g, 0, 0));
  for (std::size_t i = 0; i < s.valid.size(); ++i) {
    EXPECT_NEAR(s.deviatoric[i], g, 1e-14);
    EXPECT_NEAR(s.volumetric[i], 0, 1e-14);
    EXPECT_NEAR(s.spin_rad[i], -g / 2, 1e-14);
    EXPECT_NEAR(s.principal_direction_rad[i], std::numbers::pi / 4, 1e-12);
  }
  // Exact rigid rotation by a: L = R - I, so eps = (cos a - 1) I (no deviator) and spin = sin a.
  const double a = 0.05;
  const da::LocalStrain r = da::local_strain(before, affine(before, std::cos(a) - 1, -std::sin(a), std::sin(a),
                                                            std::cos(a) - 1));
  for (std::size_t i = 0; i < r.valid.size(); ++i) {
    EXPECT_NEAR(r.deviatoric[i], 0, 1e-14);
    EXPECT_NEAR(r.spin_rad[i], std::sin(a), 1e-14);
    EXPECT_NEAR(r.volumetric[i], -2 * (std::cos(a) - 1), 1e-14);
  }
}

TEST(AnalysisLocalStrain, UndeterminedParticlesAreFlagged) {
  // Collinear points: no 2-D gradient anywhere.
  const std::vector<double> line = {0, 0, 1, 1, 2, 2, 3, 3};
  const da::LocalStrain s = da::local_strain(line, line);
  for (char v : s.valid) EXPECT_FALSE(v);
  EXPECT_TRUE(std::isnan(s.volumetric[0]));
  // A distance cap below every branch length leaves no neighbours.
  const std::vector<double> grid = jittered_grid(5, 0.01, 5);
  const da::LocalStrain c = da::local_strain(grid, grid, {.max_neighbour_distance = 1e-4});
  for (std::size_t i = 0; i < c.valid.size(); ++i) {
    EXPECT_FALSE(c.valid[i]);
    EXPECT_EQ(c.neighbour_count[i], 0);
  }
}

TEST(AnalysisLocalStrain, RejectsBadInput) {
  const std::vector<double> a = {0, 0, 1, 0, 0, 1};
  EXPECT_THROW(da::local_strain(a, std::vector<double>{0, 0, 1, 0}), std::invalid_argument);
  EXPECT_THROW(da::local_strain(std::vector<double>{0, 0, 0, 0, 1, 1}, a), std::invalid_argument);  // coincident
  EXPECT_THROW(da::local_strain(a, std::vector<double>{0, 0, 1, 0, 0, std::nan("")}), std::invalid_argument);
  da::Snapshot s1, s2;
  da::append_regular_polygon(s1, 0, 0, 0.1, 5, 0);
  s1.box = {-1, 1, -1, 1};
  s2 = s1;
  da::append_regular_polygon(s2, 0.5, 0, 0.1, 5, 0);
  EXPECT_THROW(da::local_strain(s1, s2), std::invalid_argument);
}
