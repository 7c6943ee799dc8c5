// SPDX-License-Identifier: MIT
// Macroscopic strength and dilatancy of the biaxial (plane-strain) test.
//
// Sign convention: compression positive for stresses and strains (as the paper):
// sigma1 >= sigma3 > 0, axial strain eps1 > 0 in compression, volumetric strain
// eps_v > 0 for contraction and eps_v < 0 for dilation. Angles in radians, their names
// (and those of the functions that return one) ending in _rad.
#pragma once

#include <cstddef>
#include <span>

namespace dda::analysis {

// Mobilised friction angle phi (rad) from the Mohr circle:
//   sin phi = (sigma1 - sigma3) / (sigma1 + sigma3), stresses in Pa (only their ratio counts).
// Throws std::invalid_argument if sigma1 + sigma3 <= 0, sigma3 < 0 or a value is not finite.
double friction_angle_rad(double sigma1, double sigma3);

// The same (rad) from the deviator q = sigma1 - sigma3:  sin phi = q / (q + 2 sigma3).
double friction_angle_from_deviator_rad(double q, double sigma3);

// Largest mobilised friction angle over a history of deviators q_k and confining stresses
// sigma3_k (same length, non-empty): the peak and its index.
struct PeakFriction {
  double angle_rad = 0;   // rad
  std::size_t index = 0;  // sample of the peak
};
PeakFriction peak_friction_angle(std::span<const double> q, std::span<const double> sigma3);

// Dilatancy angle psi (rad) in plane strain from the slope k = d eps_v / d eps1 (compression positive).
// Plane strain: eps2 = 0, so eps_v = eps1 + eps3, and the shear strain is
// gamma = eps1 - eps3 = 2 eps1 - eps_v. The dilatancy angle is
//   sin psi = -d eps_v / d gamma = -k / (2 - k),
// psi > 0 when the specimen dilates (k < 0), psi = 0 at constant volume (k = 0).
// Throws std::invalid_argument if k >= 1 (d gamma <= 0: not a shearing increment) or
// k is not finite.
double dilatancy_angle_from_slope_rad(double slope);

// Least-squares slope of eps_v against eps1 (gsl_fit_linear) over the given samples
// (at least 3, same length; select the window before calling), and psi from it.
struct DilatancyFit {
  double slope = 0;            // k = d eps_v / d eps1
  double intercept = 0;
  double slope_std_error = 0;  // sqrt(cov11) from the fit residuals
  double angle_rad = 0;        // psi (rad) = dilatancy_angle_from_slope_rad(slope)
  std::size_t samples = 0;
};
DilatancyFit dilatancy_fit(std::span<const double> eps1, std::span<const double> eps_v);

// Rowe's stress-dilatancy relation in plane strain:
//   R = sigma1 / sigma3 = K D,   D = -d eps3 / d eps1 = 1 - k,   K = tan^2(pi/4 + phi_f/2),
// with phi_mu <= phi_f <= phi_cv (phi_mu the inter-particle friction angle). Equivalently,
// in Bolton's form, sin phi = (sin phi_f + sin psi) / (1 + sin phi_f sin psi) with psi from
// dilatancy_angle_from_slope_rad: both give the same phi_f.
struct RoweCheck {
  double stress_ratio = 0;     // R
  double dilatancy_ratio = 0;  // D = 1 - k
  double k_ratio = 0;          // K = R / D
  double phi_mobilised_rad = 0;  // phi from R: sin phi = (R - 1)/(R + 1) (rad)
  double psi_rad = 0;            // dilatancy angle (rad)
  double phi_f_rad = 0;          // Rowe's friction angle from K (rad)
  bool above_phi_mu = false;     // phi_f >= phi_mu (Rowe's lower bound holds)
};
// phi_mu_rad: the inter-particle friction angle (rad). Throws std::invalid_argument as
// friction_angle_rad and dilatancy_angle_from_slope_rad, or if sigma3 <= 0.
RoweCheck rowe_check(double sigma1, double sigma3, double slope, double phi_mu_rad);

// Rowe's predicted stress ratio R = tan^2(pi/4 + phi_f/2) (1 - k) for a given phi_f_rad (rad).
double rowe_stress_ratio(double phi_f_rad, double slope);

}  // namespace dda::analysis
