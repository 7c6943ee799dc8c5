// SPDX-License-Identifier: MIT
#include "dda/analysis/macro.h"

#include <gsl/gsl_fit.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dda::analysis {
namespace {

void require_finite(double v, const char* who, const char* name) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(who) + ": " + name + " is not finite");
}

}  // namespace

double friction_angle_rad(double sigma1, double sigma3) {
  require_finite(sigma1, "friction_angle_rad", "sigma1");
  require_finite(sigma3, "friction_angle_rad", "sigma3");
  if (sigma3 < 0) throw std::invalid_argument("friction_angle_rad: sigma3 must be >= 0 (compression positive)");
  if (!(sigma1 + sigma3 > 0)) throw std::invalid_argument("friction_angle_rad: sigma1 + sigma3 must be > 0");
  double s = (sigma1 - sigma3) / (sigma1 + sigma3);
  if (s > 1) s = 1;  // sigma3 = 0 gives exactly 1; guard rounding
  return std::asin(s);
}

double friction_angle_from_deviator_rad(double q, double sigma3) { return friction_angle_rad(sigma3 + q, sigma3); }

PeakFriction peak_friction_angle(std::span<const double> q, std::span<const double> sigma3) {
  if (q.empty() || q.size() != sigma3.size())
    throw std::invalid_argument("peak_friction_angle: q and sigma3 must be non-empty and of equal length");
  PeakFriction p;
  p.angle_rad = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double a = friction_angle_from_deviator_rad(q[k], sigma3[k]);
    if (a > p.angle_rad) {
      p.angle_rad = a;
      p.index = k;
    }
  }
  return p;
}

double dilatancy_angle_from_slope_rad(double k) {
  require_finite(k, "dilatancy_angle_from_slope_rad", "slope");
  if (!(k < 1))
    throw std::invalid_argument("dilatancy_angle_from_slope_rad: slope d eps_v/d eps1 = " + std::to_string(k) +
                                " >= 1 gives d gamma <= 0");
  return std::asin(-k / (2.0 - k));
}

DilatancyFit dilatancy_fit(std::span<const double> eps1, std::span<const double> eps_v) {
  if (eps1.size() != eps_v.size() || eps1.size() < 3)
    throw std::invalid_argument("dilatancy_fit: eps1 and eps_v need equal length >= 3 (got " +
                                std::to_string(eps1.size()) + " and " + std::to_string(eps_v.size()) + ")");
  for (std::size_t i = 0; i < eps1.size(); ++i)
    if (!std::isfinite(eps1[i]) || !std::isfinite(eps_v[i]))
      throw std::invalid_argument("dilatancy_fit: sample " + std::to_string(i) + " is not finite");
  bool spread = false;
  for (std::size_t i = 1; i < eps1.size(); ++i)
    if (eps1[i] != eps1[0]) spread = true;
  if (!spread) throw std::invalid_argument("dilatancy_fit: all eps1 are equal");
  DilatancyFit f;
  double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
  gsl_fit_linear(eps1.data(), 1, eps_v.data(), 1, eps1.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  f.intercept = c0;
  f.slope = c1;
  f.slope_std_error = std::sqrt(cov11);
  f.samples = eps1.size();
  f.angle_rad = dilatancy_angle_from_slope_rad(c1);
  return f;
}

RoweCheck rowe_check(double sigma1, double sigma3, double slope, double phi_mu_rad) {
  require_finite(phi_mu_rad, "rowe_check", "phi_mu_rad");
  if (!(sigma3 > 0)) throw std::invalid_argument("rowe_check: sigma3 must be > 0");
  RoweCheck r;
  r.phi_mobilised_rad = friction_angle_rad(sigma1, sigma3);
  r.psi_rad = dilatancy_angle_from_slope_rad(slope);
  r.stress_ratio = sigma1 / sigma3;
  r.dilatancy_ratio = 1.0 - slope;
  r.k_ratio = r.stress_ratio / r.dilatancy_ratio;
  // K = tan^2(pi/4 + phi_f/2)  <=>  phi_f = 2 atan(sqrt K) - pi/2.
  r.phi_f_rad = 2.0 * std::atan(std::sqrt(r.k_ratio)) - 0.5 * std::numbers::pi;
  r.above_phi_mu = r.phi_f_rad >= phi_mu_rad;
  return r;
}

double rowe_stress_ratio(double phi_f_rad, double slope) {
  const double t = std::tan(0.25 * std::numbers::pi + 0.5 * phi_f_rad);
  return t * t * (1.0 - slope);
}

}  // namespace dda::analysis
