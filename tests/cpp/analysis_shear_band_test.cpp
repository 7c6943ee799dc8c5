// SPDX-License-Identifier: MIT
// Shear band detection (dda/analysis/shear_band.h) on synthetic displacement fields with
// known bands: one band at 0..180 deg (every 7.5 deg, so the mirror angles 180 - theta are
// covered) and two conjugate bands, recovered within 1 deg through the whole chain
// positions -> local strain (Delaunay) -> indicator -> detection. The significance test
// (step 7): homogeneous deformations (simple shear, pure shear, a uniform field plus
// noise) give a fitted candidate but no significant band; noisy synthetic bands are
// significant at their angle and width; a band as wide as the specimen is diffuse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "dda/analysis/shear_band.h"

namespace da = dda::analysis;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

struct Lcg {
  std::uint64_t state;
  double operator()() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  }
};

// A jittered triangular packing of the unit square (spacing h = 1/40, about 1900 grains)
// and its displacement under simple-shear bands through (0.5, 0.5): for a band of
// direction t = (cos a, sin a), normal n and thickness T, u = gamma clamp(r, -T/2, T/2) t
// with r = (x - c).n, i.e. shear strain gamma inside the band, rigid motion outside.
struct Field {
  std::vector<double> before, after;
  double spacing;
};

Field banded_field(const std::vector<double>& band_angles, double thickness, double noise, std::uint64_t seed) {
  Field f;
  const int n = 40;
  const double h = 1.0 / n, r3 = std::sqrt(3.0) / 2;
  f.spacing = h;
  Lcg rng{seed};
  for (int j = 0; j * h * r3 <= 1.0; ++j)
    for (int i = 0; i < n; ++i) {
      f.before.push_back((i + 0.5 * (j % 2) + 0.2 * (rng() - 0.5)) * h);
      f.before.push_back((j * r3 + 0.2 * (rng() - 0.5)) * h);
    }
  const double gamma = 0.01;
  f.after = f.before;
  for (std::size_t k = 0; k < f.before.size() / 2; ++k) {
    for (double a : band_angles) {
      const double tx = std::cos(a), ty = std::sin(a);
      const double r = std::clamp(-(f.before[2 * k] - 0.5) * ty + (f.before[2 * k + 1] - 0.5) * tx, -thickness / 2,
                                  thickness / 2);
      f.after[2 * k] += gamma * r * tx;
      f.after[2 * k + 1] += gamma * r * ty;
    }
    // Relative displacement noise of +-noise/2 x gamma x spacing (0.5: a quarter of the
    // band's shear offset per grain spacing).
    f.after[2 * k] += noise * gamma * h * (rng() - 0.5);
    f.after[2 * k + 1] += noise * gamma * h * (rng() - 0.5);
  }
  return f;
}

// The same packing deformed homogeneously, u = L (x - 0.5) with L (2x2, row-major), plus
// displacement noise as in banded_field (noise x gamma x spacing, gamma = 0.01).
Field affine_field(const std::vector<double>& L, double noise, std::uint64_t seed) {
  Field f = banded_field({}, 0.1, 0.0, seed);
  Lcg rng{seed + 1000};
  for (std::size_t k = 0; k < f.before.size() / 2; ++k) {
    const double x = f.before[2 * k] - 0.5, y = f.before[2 * k + 1] - 0.5;
    f.after[2 * k] += L[0] * x + L[1] * y + noise * 0.01 * f.spacing * (rng() - 0.5);
    f.after[2 * k + 1] += L[2] * x + L[3] * y + noise * 0.01 * f.spacing * (rng() - 0.5);
  }
  return f;
}

double angle_error(double a, double b) {
  double d = std::fmod(std::abs(a - b), pi);
  return std::min(d, pi - d);
}

}  // namespace

TEST(AnalysisShearBand, SingleBandRecoveredWithinOneDegreeAtAllAngles) {
  const double T = 0.1;
  for (int k = 0; k < 24; ++k) {
    const double theta = 7.5 * k * deg;  // 0 .. 172.5 deg: 0..90 and the mirrors 180 - theta
    const Field f = banded_field({theta}, T, 0.5, 42 + k);
    const da::LocalStrain s = da::local_strain(f.before, f.after);
    // Geometry only: the significance of such bands is NoisySyntheticBandsAre... below.
    const da::ShearBandResult r = da::detect_shear_bands(f.before, da::band_indicator(s), {.permutations = 0});
    ASSERT_EQ(r.bands.size(), 1u) << theta / deg;
    const da::ShearBand& b = r.bands[0];
    EXPECT_LT(angle_error(b.angle_rad, theta), 1.0 * deg) << "band at " << theta / deg << " deg found at " << b.angle_rad / deg;
    EXPECT_GE(b.angle_rad, 0.0);
    EXPECT_LT(b.angle_rad, pi);
    // Thickness: the strain field resolves the band edges to about one grain spacing.
    EXPECT_NEAR(b.thickness, T, 2 * f.spacing) << theta / deg;
    // The centre line passes through (0.5, 0.5).
    EXPECT_NEAR(-(0.5 - b.cx) * std::sin(b.angle_rad) + (0.5 - b.cy) * std::cos(b.angle_rad), 0.0, f.spacing) << theta / deg;
    EXPECT_GT(b.elongation, 0.95);
    EXPECT_GT(b.slices_used, 3);
    EXPECT_LT(b.angle_std_error_rad, 0.5 * deg);
  }
}

TEST(AnalysisShearBand, RotationIndicatorAndAHotSpotDoNotMoveTheBand) {
  const double theta = 52 * deg;  // the paper's band
  Field f = banded_field({theta}, 0.1, 0.5, 7);
  const da::LocalStrain s = da::local_strain(f.before, f.after);
  // Grain rotations follow the continuum spin (-gamma/2 inside a simple-shear band).
  std::vector<double> rotation_rad(s.spin_rad);
  for (double& w : rotation_rad)
    if (std::isnan(w)) w = 0;
  std::vector<double> field = da::band_indicator(s, rotation_rad, 2.0);
  // A hot spot of 6 strongly strained grains in a corner, away from the band.
  int hot = 0;
  for (std::size_t i = 0; i < field.size() && hot < 6; ++i)
    if (f.before[2 * i] > 0.85 && f.before[2 * i + 1] < 0.1) {
      field[i] = 0.03;
      ++hot;
    }
  ASSERT_EQ(hot, 6);
  const da::ShearBandResult r = da::detect_shear_bands(f.before, field);
  ASSERT_EQ(r.bands.size(), 1u);
  EXPECT_LT(angle_error(r.bands[0].angle_rad, theta), 1.0 * deg) << r.bands[0].angle_rad / deg;
  EXPECT_NEAR(da::inclination_to_minor_axis_rad(r.bands[0].angle_rad), 52 * deg, 1.0 * deg);
  EXPECT_LT(r.bands[0].weight_share, 1.0);  // the hot spot is selected but not a member
}

TEST(AnalysisShearBand, TwoConjugateBandsRecoveredWithinOneDegree) {
  // Conjugate pairs theta and 180 - theta, at least 45 deg apart (closer pairs overlap over
  // most of the specimen and are not separable; see the header).
  for (double theta_deg : {22.5, 30.0, 37.5, 45.0, 52.0, 60.0, 67.5}) {
    const double theta = theta_deg * deg;
    const Field f = banded_field({theta, pi - theta}, 0.1, 0.5, 100 + static_cast<int>(theta_deg));
    const da::LocalStrain s = da::local_strain(f.before, f.after);
    const da::ShearBandResult r = da::detect_shear_bands(f.before, da::band_indicator(s), {.bands = 2, .permutations = 99});
    ASSERT_EQ(r.bands.size(), 2u) << theta_deg;
    EXPECT_TRUE(r.bands[0].significant && r.bands[1].significant) << theta_deg << ": " << r.reason;
    const double a0 = r.bands[0].angle_rad, a1 = r.bands[1].angle_rad;
    const double e_direct = std::max(angle_error(a0, theta), angle_error(a1, pi - theta));
    const double e_swapped = std::max(angle_error(a1, theta), angle_error(a0, pi - theta));
    EXPECT_LT(std::min(e_direct, e_swapped), 1.0 * deg)
        << "bands at " << theta_deg << " / " << 180 - theta_deg << " found at " << a0 / deg << " / " << a1 / deg;
    EXPECT_NEAR(r.bands[0].weight_share, 0.5, 0.15) << theta_deg;
    EXPECT_NEAR(r.bands[1].weight_share, 0.5, 0.15) << theta_deg;
  }
}

TEST(AnalysisShearBand, NoiseWithoutBandIsNotElongated) {
  // A random indicator (no band): what is selected is not a line.
  const Field f = banded_field({}, 0.1, 0.0, 3);
  Lcg rng{99};
  std::vector<double> field(f.before.size() / 2);
  for (double& v : field) v = rng();
  const da::ShearBandResult r = da::detect_shear_bands(f.before, field);
  ASSERT_EQ(r.bands.size(), 1u);
  EXPECT_LT(r.bands[0].elongation, 0.8);
  EXPECT_FALSE(r.significant) << r.p_value;
  // A uniform field selects nothing.
  const da::ShearBandResult u = da::detect_shear_bands(f.before, std::vector<double>(field.size(), 0.01));
  EXPECT_TRUE(u.bands.empty());
  EXPECT_FALSE(u.significant);
  EXPECT_NE(u.reason.find("uniform"), std::string::npos) << u.reason;
}

TEST(AnalysisShearBand, ThresholdRules) {
  const Field f = banded_field({30 * deg}, 0.1, 0.0, 5);
  const std::vector<double> field = da::band_indicator(da::local_strain(f.before, f.after));
  const da::ShearBandResult q =
      da::detect_shear_bands(f.before, field, {.threshold_rule = da::ThresholdRule::quantile, .threshold_parameter = 0.9});
  std::size_t selected = std::count(q.selected.begin(), q.selected.end(), 1);
  EXPECT_NEAR(static_cast<double>(selected), 0.1 * field.size(), 2.0);
  const da::ShearBandResult m = da::detect_shear_bands(
      f.before, field, {.threshold_rule = da::ThresholdRule::fraction_of_max, .threshold_parameter = 0.5});
  EXPECT_NEAR(m.threshold, 0.5 * *std::max_element(field.begin(), field.end()), 1e-15);
  ASSERT_EQ(m.bands.size(), 1u);
  EXPECT_LT(angle_error(m.bands[0].angle_rad, 30 * deg), 1.0 * deg);
  EXPECT_THROW(da::detect_shear_bands(f.before, field, {.bands = 3}), std::invalid_argument);
  EXPECT_THROW(da::detect_shear_bands(f.before, std::vector<double>(3, 0.0)), std::invalid_argument);
}

TEST(AnalysisShearBand, ClassicalBandAngles) {
  const da::BandTheory t = da::band_theory_angles(30 * deg, 10 * deg);
  EXPECT_NEAR(t.mohr_coulomb_rad, 60 * deg, 1e-15);
  EXPECT_NEAR(t.roscoe_rad, 50 * deg, 1e-15);
  EXPECT_NEAR(t.arthur_rad, 55 * deg, 1e-15);
  // The paper: phi = 46 deg at peak gives 45 + phi/2 = 68 deg, against the 52 deg band.
  EXPECT_NEAR(da::band_theory_angles(46 * deg, 0).mohr_coulomb_rad, 68 * deg, 1e-15);
  EXPECT_NEAR(da::inclination_to_minor_axis_rad(128 * deg), 52 * deg, 1e-14);
  EXPECT_NEAR(da::inclination_to_minor_axis_rad(52 * deg), 52 * deg, 1e-15);
  EXPECT_NEAR(da::inclination_to_minor_axis_rad(-52 * deg), 52 * deg, 1e-14);
}

// A homogeneous field has no band: the detector still fits its strongest strip (the
// candidate, which is what it used to report as the band), but the permutation test finds
// it within what shuffled fields give, and says why.
void expect_no_band(const da::ShearBandResult& r, const char* what) {
  ASSERT_FALSE(r.bands.empty()) << what << ": a candidate strip is fitted";
  EXPECT_FALSE(r.significant) << what << ": p = " << r.p_value << ", R2 = " << r.statistic << ", thickness "
                              << r.bands[0].thickness;
  EXPECT_FALSE(r.bands[0].significant) << what;
  EXPECT_GT(r.p_value, 0.01) << what;
  EXPECT_EQ(r.permutations, 199) << what;
  EXPECT_NE(r.reason.find("no localisation"), std::string::npos) << what << ": " << r.reason;
}

TEST(AnalysisShearBand, HomogeneousDeformationsHaveNoSignificantBand) {
  for (std::uint64_t seed : {11u, 12u}) {
    // Uniform simple shear gamma = 0.01 and pure shear +-0.005, with displacement noise.
    const Field simple = affine_field({0, 0.01, 0, 0}, 0.5, seed);
    expect_no_band(da::detect_shear_bands(simple.before, da::band_indicator(da::local_strain(simple.before, simple.after))),
                   "simple shear");
    const Field pure = affine_field({0.005, 0, 0, -0.005}, 0.5, seed);
    expect_no_band(da::detect_shear_bands(pure.before, da::band_indicator(da::local_strain(pure.before, pure.after))),
                   "pure shear");
    // A uniform indicator plus 20 % noise.
    Lcg rng{seed};
    std::vector<double> field(simple.before.size() / 2);
    for (double& v : field) v = 0.01 * (1.0 + 0.2 * (rng() - 0.5));
    expect_no_band(da::detect_shear_bands(simple.before, field), "uniform plus noise");
  }
  // Exact simple shear: the strain is uniform to rounding, whose pattern is no band either.
  const Field exact = affine_field({0, 0.01, 0, 0}, 0.0, 5);
  const da::ShearBandResult r =
      da::detect_shear_bands(exact.before, da::band_indicator(da::local_strain(exact.before, exact.after)));
  EXPECT_FALSE(r.significant) << r.p_value;
  EXPECT_FALSE(r.reason.empty());
}

TEST(AnalysisShearBand, NoisySyntheticBandsAreSignificantAtTheirAngleAndWidth) {
  for (double theta_deg : {30.0, 52.0, 60.0, 128.0}) {
    for (double T : {0.08, 0.15}) {
      const double theta = theta_deg * deg;
      const Field f = banded_field({theta}, T, 1.0, 300 + static_cast<int>(theta_deg));
      const da::ShearBandResult r = da::detect_shear_bands(f.before, da::band_indicator(da::local_strain(f.before, f.after)));
      ASSERT_EQ(r.bands.size(), 1u);
      const da::ShearBand& b = r.bands[0];
      EXPECT_TRUE(r.significant) << theta_deg << " " << T << ": " << r.reason;
      EXPECT_TRUE(b.significant);
      EXPECT_TRUE(r.reason.empty()) << r.reason;
      EXPECT_DOUBLE_EQ(r.p_value, 1.0 / 200);  // no shuffle comes close
      EXPECT_GT(r.statistic, 2 * r.null_q99) << theta_deg;
      EXPECT_LE(r.null_median, r.null_q95);
      EXPECT_LE(r.null_q95, r.null_q99);
      EXPECT_LT(angle_error(b.angle_rad, theta), 2.0 * deg) << theta_deg << " found at " << b.angle_rad / deg;
      EXPECT_NEAR(b.thickness, T, 2 * f.spacing) << theta_deg;
      EXPECT_NEAR(r.specimen_size, 1.0, 2 * f.spacing);
    }
  }
}

TEST(AnalysisShearBand, ABandAsWideAsTheSpecimenIsDiffuse) {
  // A horizontal band 0.7 thick in the unit square: far from homogeneous (p minimal), but
  // wider than half the specimen: no localisation, for that reason only.
  const Field f = banded_field({0.0}, 0.7, 0.5, 21);
  const da::ShearBandResult r = da::detect_shear_bands(f.before, da::band_indicator(da::local_strain(f.before, f.after)));
  ASSERT_EQ(r.bands.size(), 1u);
  EXPECT_GT(r.bands[0].thickness, 0.5 * r.specimen_size);
  EXPECT_DOUBLE_EQ(r.p_value, 1.0 / 200);
  EXPECT_FALSE(r.significant);
  EXPECT_NE(r.reason.find("thickness"), std::string::npos) << r.reason;
  EXPECT_EQ(r.reason.find("p ="), std::string::npos) << r.reason;
  // The same band passes when the rule allows it.
  EXPECT_TRUE(da::detect_shear_bands(f.before, da::band_indicator(da::local_strain(f.before, f.after)),
                                     {.max_thickness_fraction = 0.9})
                  .significant);
}

TEST(AnalysisShearBand, SignificanceIsSeededAndDeterministic) {
  const Field f = affine_field({0, 0.01, 0, 0}, 0.5, 31);
  const std::vector<double> field = da::band_indicator(da::local_strain(f.before, f.after));
  const da::ShearBandResult a = da::detect_shear_bands(f.before, field, {.permutations = 49});
  const da::ShearBandResult b = da::detect_shear_bands(f.before, field, {.permutations = 49});
  EXPECT_EQ(a.p_value, b.p_value);
  EXPECT_EQ(a.null_median, b.null_median);
  EXPECT_EQ(a.null_q99, b.null_q99);
  const da::ShearBandResult c = da::detect_shear_bands(f.before, field, {.permutations = 49, .seed = 2});
  EXPECT_NE(a.null_median, c.null_median);  // another seed, other shuffles
  // No permutations: the candidate is fitted, its R^2 known, but nothing is called a band.
  const da::ShearBandResult s = da::detect_shear_bands(f.before, field, {.permutations = 0});
  ASSERT_EQ(s.bands.size(), 1u);
  EXPECT_TRUE(std::isnan(s.p_value));
  EXPECT_FALSE(s.significant);
  EXPECT_NE(s.reason.find("not tested"), std::string::npos);
  EXPECT_GT(s.statistic, 0);
  EXPECT_THROW(da::detect_shear_bands(f.before, field, {.permutations = -1}), std::invalid_argument);
  EXPECT_THROW(da::detect_shear_bands(f.before, field, {.significance_level = 0}), std::invalid_argument);
  EXPECT_THROW(da::detect_shear_bands(f.before, field, {.max_thickness_fraction = 0}), std::invalid_argument);
}
