// SPDX-License-Identifier: MIT
// Friction angle, dilatancy angle and Rowe's stress-dilatancy (dda/analysis/macro.h).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dda/analysis/macro.h"

namespace da = dda::analysis;

namespace {
constexpr double deg = std::numbers::pi / 180.0;
}

TEST(AnalysisMacro, FrictionAngleFromMohrCircle) {
  // sigma1 = 3 sigma3: sin phi = 2/4, phi = 30 deg.
  EXPECT_NEAR(da::friction_angle_rad(600e3, 200e3), 30 * deg, 1e-15);
  EXPECT_NEAR(da::friction_angle_from_deviator_rad(400e3, 200e3), 30 * deg, 1e-15);
  EXPECT_DOUBLE_EQ(da::friction_angle_rad(200e3, 200e3), 0.0);
  // The paper's 46 deg at sigma3 = 200 kPa needs q = 2 sigma3 sin(phi)/(1 - sin(phi)).
  const double s = std::sin(46 * deg);
  EXPECT_NEAR(da::friction_angle_from_deviator_rad(2 * 200e3 * s / (1 - s), 200e3), 46 * deg, 1e-14);
  EXPECT_THROW(da::friction_angle_rad(-1, -1), std::invalid_argument);
  EXPECT_THROW(da::friction_angle_rad(1, -0.5), std::invalid_argument);
  EXPECT_THROW(da::friction_angle_rad(std::nan(""), 1), std::invalid_argument);
}

TEST(AnalysisMacro, PeakFrictionAngle) {
  const std::vector<double> q = {0, 300e3, 600e3, 450e3, 280e3};
  const std::vector<double> s3(q.size(), 200e3);
  const da::PeakFriction p = da::peak_friction_angle(q, s3);
  EXPECT_EQ(p.index, 2u);
  EXPECT_NEAR(p.angle_rad, std::asin(0.6), 1e-15);  // sigma1 = 800 kPa: sin phi = 600 / 1000
  EXPECT_THROW(da::peak_friction_angle(q, std::vector<double>{1.0}), std::invalid_argument);
}

TEST(AnalysisMacro, DilatancyAngleInPlaneStrain) {
  // sin psi = -k / (2 - k), k = d eps_v / d eps1, compression positive.
  EXPECT_DOUBLE_EQ(da::dilatancy_angle_from_slope_rad(0.0), 0.0);
  EXPECT_NEAR(da::dilatancy_angle_from_slope_rad(-1.0), std::asin(1.0 / 3.0), 1e-15);
  EXPECT_NEAR(da::dilatancy_angle_from_slope_rad(0.5), -std::asin(1.0 / 3.0), 1e-15);  // contraction: psi < 0
  // Isochoric-free limit: eps3 = 0 (k = 1) is not a shearing increment.
  EXPECT_THROW(da::dilatancy_angle_from_slope_rad(1.0), std::invalid_argument);
  // Check of the derivation: eps3 = -eps1 (pure shear at constant volume) and
  // eps3 = -2 eps1 (k = -1): sin psi = -(de1 + de3) / (de1 - de3).
  const double de1 = 1e-3, de3 = -2e-3;
  const double k = (de1 + de3) / de1;
  EXPECT_NEAR(std::sin(da::dilatancy_angle_from_slope_rad(k)), -(de1 + de3) / (de1 - de3), 1e-15);
}

TEST(AnalysisMacro, DilatancyFitRecoversALinearBranch) {
  std::vector<double> e1, ev;
  for (int i = 0; i < 20; ++i) {
    e1.push_back(0.01 + 0.001 * i);
    ev.push_back(0.002 - 0.5 * (e1.back() - 0.01));
  }
  const da::DilatancyFit f = da::dilatancy_fit(e1, ev);
  EXPECT_NEAR(f.slope, -0.5, 1e-12);
  EXPECT_NEAR(f.intercept, 0.007, 1e-14);
  EXPECT_NEAR(f.slope_std_error, 0.0, 1e-10);
  EXPECT_NEAR(f.angle_rad, std::asin(0.5 / 2.5), 1e-12);
  EXPECT_EQ(f.samples, 20u);
  EXPECT_THROW(da::dilatancy_fit(std::vector<double>{1, 1, 1}, std::vector<double>{0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(da::dilatancy_fit(std::vector<double>{1, 2}, std::vector<double>{0, 1}), std::invalid_argument);
}

TEST(AnalysisMacro, RoweStressDilatancyIsConsistentWithBoltonsForm) {
  // phi_cv = 30 deg, psi = 10 deg: sin phi = (sin phi_cv + sin psi)/(1 + sin phi_cv sin psi).
  const double phi_cv = 30 * deg, psi = 10 * deg;
  const double sphi = (std::sin(phi_cv) + std::sin(psi)) / (1 + std::sin(phi_cv) * std::sin(psi));
  const double R = (1 + sphi) / (1 - sphi);
  const double k = -2 * std::sin(psi) / (1 - std::sin(psi));  // inverse of sin psi = -k/(2-k)
  const double sigma3 = 200e3;
  const da::RoweCheck r = da::rowe_check(R * sigma3, sigma3, k, 25 * deg);
  EXPECT_NEAR(r.psi_rad, psi, 1e-14);
  EXPECT_NEAR(r.phi_f_rad, phi_cv, 1e-14);
  EXPECT_NEAR(r.phi_mobilised_rad, std::asin(sphi), 1e-14);
  EXPECT_NEAR(r.dilatancy_ratio, (1 + std::sin(psi)) / (1 - std::sin(psi)), 1e-14);
  EXPECT_TRUE(r.above_phi_mu);
  EXPECT_FALSE(da::rowe_check(R * sigma3, sigma3, k, 31 * deg).above_phi_mu);
  EXPECT_NEAR(da::rowe_stress_ratio(phi_cv, k), R, 1e-13);
  EXPECT_THROW(da::rowe_check(1, 0, 0, 0), std::invalid_argument);
}
