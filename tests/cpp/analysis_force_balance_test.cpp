// SPDX-License-Identifier: MIT
// The paper's single-particle force balance (dda/analysis/force_balance.h): closed forms,
// an independent vector check of the free body, and the paper's four numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dda/analysis/force_balance.h"

namespace da = dda::analysis;
using M = da::ForceBalanceMode;

namespace {
constexpr double deg = std::numbers::pi / 180.0;

// Net force on particle 3 (x outward, y up) at the onset of slip for given P1 and P3,
// built from the contact forces directly (not from the ratio formulas).
// sign = +1 loading (friction resists 3 moving out and 1 moving down), -1 unloading.
void net_force_on_3(double p1, double p3, double a, double phi, double sign, double& fx, double& fy) {
  const double N = da::contact_force(p1, a, phi, sign > 0 ? M::loading : M::unloading);
  const double T = N * std::tan(phi);
  // From 1: normal along (sin a, -cos a); friction along -sign (cos a, sin a).
  // From 4 (N4 = N by the vertical balance): normal (sin a, cos a); friction sign (-cos a, sin a).
  fx = N * std::sin(a) - sign * T * std::cos(a) + N * std::sin(a) - sign * T * std::cos(a) - p3;
  fy = -N * std::cos(a) - sign * T * std::sin(a) + N * std::cos(a) + sign * T * std::sin(a);
}

// Net vertical force on particle 1 (two symmetric supports).
double net_vertical_on_1(double p1, double a, double phi, double sign) {
  const double N = da::contact_force(p1, a, phi, sign > 0 ? M::loading : M::unloading);
  return 2 * (N * std::cos(a) + sign * N * std::tan(phi) * std::sin(a)) - p1;
}
}  // namespace

TEST(AnalysisForceBalance, ClosedForms) {
  const double phi = 15 * deg;
  EXPECT_NEAR(da::critical_load_ratio(30 * deg, phi, M::loading), 2 + std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(da::critical_load_ratio(45 * deg, phi, M::loading), std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(da::critical_load_ratio(35 * deg, phi, M::loading), 1 / std::tan(20 * deg), 1e-14);
  EXPECT_NEAR(da::critical_load_ratio(35 * deg, phi, M::unloading), std::tan(50 * deg), 1e-14);
  // Frictionless: P1/P3 = cot(alpha), P3/P1 = tan(alpha).
  EXPECT_NEAR(da::critical_load_ratio(30 * deg, 0, M::loading), std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(da::critical_load_ratio(30 * deg, 0, M::unloading), 1 / std::sqrt(3.0), 1e-15);
  // Self-locking.
  EXPECT_EQ(da::critical_load_ratio(25 * deg, 25 * deg, M::loading), std::numeric_limits<double>::infinity());
  EXPECT_EQ(da::critical_load_ratio(60 * deg, 30 * deg, M::unloading), std::numeric_limits<double>::infinity());
  EXPECT_THROW(da::critical_load_ratio(0, phi, M::loading), std::invalid_argument);
  EXPECT_THROW(da::critical_load_ratio(30 * deg, -1 * deg, M::loading), std::invalid_argument);
}

TEST(AnalysisForceBalance, PaperContactForceAndFreeBodyEquilibrium) {
  // The paper's P' = P1 / (2 cos a (1 + tan a tan phi)).
  const double p1 = 746e3, a = 35 * deg, phi = 15 * deg;
  EXPECT_NEAR(da::contact_force(p1, a, phi, M::loading), p1 / (2 * std::cos(a) * (1 + std::tan(a) * std::tan(phi))),
              1e-9);
  for (double alpha : {30.0, 35.0, 45.0})
    for (double sign : {1.0, -1.0}) {
      const double al = alpha * deg;
      const double ratio = da::critical_load_ratio(al, phi, sign > 0 ? M::loading : M::unloading);
      const double P1 = 1000.0, P3 = sign > 0 ? P1 / ratio : ratio * P1;
      double fx = 0, fy = 0;
      net_force_on_3(P1, P3, al, phi, sign, fx, fy);
      EXPECT_NEAR(fx, 0.0, 1e-10) << alpha << " " << sign;
      EXPECT_NEAR(fy, 0.0, 1e-10) << alpha << " " << sign;
      EXPECT_NEAR(net_vertical_on_1(P1, al, phi, sign), 0.0, 1e-10);
      // Inside the band tan(a - phi) < P3/P1 < tan(a + phi) nothing moves.
      EXPECT_LT(std::tan(al - phi), std::tan(al + phi));
    }
}

TEST(AnalysisForceBalance, PaperNumbersNeedPhi15NotPhi25) {
  const auto rows = da::paper_force_balance_table();
  ASSERT_EQ(rows.size(), 8u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(rows[i].phi_rad, 15 * deg, 1e-15);
    // Within one unit of the paper's last (third) decimal: cot 20 deg = 2.74748 against the
    // paper's 2.748 (tan phi rounded to 0.268 gives 2.74788; the other three agree to 4 digits).
    EXPECT_NEAR(rows[i].value, rows[i].paper_value, 1e-3) << rows[i].label;
  }
  for (int i = 4; i < 8; ++i) {
    EXPECT_NEAR(rows[i].phi_rad, 25 * deg, 1e-15);
    EXPECT_GT(std::abs(rows[i].value - rows[i].paper_value), 0.4) << rows[i].label;
  }
  EXPECT_NEAR(rows[4].value, 1 / std::tan(5 * deg), 1e-12);     // 11.430
  EXPECT_NEAR(rows[5].value, 1 / std::tan(20 * deg), 1e-12);    // 2.747
  EXPECT_NEAR(rows[6].value, 1 / std::tan(10 * deg), 1e-12);    // 5.671
  EXPECT_NEAR(rows[7].value, std::tan(60 * deg), 1e-12);        // 1.732
  // Residual / peak: 1.732 / 3.732 = 0.4641 (the paper says 46.6 %).
  EXPECT_NEAR(rows[1].value / rows[0].value, std::sqrt(3.0) / (2 + std::sqrt(3.0)), 1e-15);
  EXPECT_NEAR(rows[1].value / rows[0].value, 0.4641, 1e-4);
  // P1 = 3.732 x 200 kPa = 746 kPa, as the paper.
  EXPECT_NEAR(rows[0].value * 200.0, 746.4, 0.05);
}

TEST(AnalysisForceBalance, PackingAngleForALoadRatio) {
  const double phi = 15 * deg;
  EXPECT_NEAR(da::loading_packing_angle_rad(2 + std::sqrt(3.0), phi), 30 * deg, 1e-14);
  EXPECT_NEAR(da::loading_packing_angle_rad(std::sqrt(3.0), 25 * deg), 55 * deg, 1e-14);
  EXPECT_THROW(da::loading_packing_angle_rad(0, phi), std::invalid_argument);
}
