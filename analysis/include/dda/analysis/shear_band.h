// SPDX-License-Identifier: MIT
// Shear band detection: where the incremental deviatoric strain (and particle rotation)
// localises, the orientation and thickness of the zone, a confidence measure, one band
// or two conjugate bands, and the classical predictions of the band angle.
//
// Angles are radians, named *_rad; a band's angle is the direction of its centre line measured
// counter-clockwise from the horizontal (+x, the minor principal stress direction of the
// biaxial test), folded to [0, pi). Mirror bands have angles theta and pi - theta.
//
// Method (detect_shear_bands):
//  1. Indicator field f_i per particle (e.g. band_indicator: eps_d + w |d theta|); NaN
//     values are ignored.
//  2. Threshold: Otsu's split of the values (maximises the between-class variance
//     w0 w1 (mu0 - mu1)^2; parameter free), or a fraction of the maximum, or a quantile.
//     Particles above it are "selected"; their weight is f_i.
//  3. Initial line: a Hough scan over angles (step `angle_step_rad`): for each angle, the
//     largest selected weight inside a strip of width `window_width`; the best strip.
//  4. Members: selected particles within h of the line, h = max(W, 2.5 sigma_perp)
//     iterated (a uniform band of thickness t has sigma_perp = t / sqrt(12)).
//  5. Orientation: the members are cut into slices across the band (width W); each slice
//     that lies completely inside the domain (the bounding rectangle of all particles)
//     and clear of the other band (two-band mode) is a parallelogram cut from the strip,
//     whose weighted centroid lies on the band's centre line; a weighted least-squares
//     line through the slice centroids (gsl_fit_wlinear, weights = slice weights) gives the
//     direction. (A plain PCA of the members is biased by how the box cuts the band's ends
//     by about c t^2 / L^2 rad; the slice fit is not.) Falls back to weighted PCA when
//     fewer than 3 slices qualify. Steps 4-5 are repeated to convergence.
//  6. Thickness t = sqrt(12) * weighted std of the members' offsets from the line;
//     confidence: the angle's standard error from the fit (scaled by the fit residuals),
//     the elongation 1 - l2/l1 of the members' weighted covariance, the contrast (mean
//     f of members / mean f of non-selected particles) and the members' share of the
//     selected weight.
// Two-band mode finds a second line with the strongest Hough strip among the selected
// particles that are not members of the first and at least `min_separation_rad` away in angle,
// then refits both alternately. Two bands need to be roughly 45 deg or more apart: closer
// pairs overlap over most of the specimen and come out as one wide band (measured on a
// square of ~1900 grains: pairs at 22.5/157.5 .. 67.5/112.5 deg recovered within 0.6 deg,
// pairs 15 or 30 deg apart not separated).
//  7. Significance (docs/shear_band.md): every fitted band is only a candidate, since steps
//     2-4 find the strongest strip of any field, noise included. The statistic is the share
//     of the field's variance that the band explains, R^2 of the two-level model "one mean
//     inside the strip |r| <= t/2, another outside" (0 if the inside mean is not the higher);
//     the null model is a homogeneous field: the same values at the same positions, shuffled
//     among the particles (seeded, `permutations` times), each shuffle run through steps 2-6,
//     so the null carries the search over all angles, offsets and widths. p = (1 + #{R2* >=
//     R2}) / (N + 1). A band is significant if p <= significance_level and its thickness is
//     at most max_thickness_fraction of the specimen's smaller side: a "band" as wide as the
//     specimen is diffuse deformation, not localisation.
// Resolution: the angle error is set by how many grain spacings the band spans; on ~1900
// grains (band 4 spacings thick) it is below 0.35 deg, on the paper's 50 grains several
// degrees (the reported angle_std_error_rad says so).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "dda/analysis/local_strain.h"

namespace dda::analysis {

// Indicator f_i = eps_d_i + w |d theta_i - median(d theta)| (NaN where the strain is
// invalid), w = rotation_weight_per_rad (per rad: d theta in rad, f dimensionless).
// rotation_increments_rad may be empty (strain only) or have #particles entries (rad). For a
// simple-shear band of amount gamma, eps_d = gamma and the grains spin by about gamma/2 rad
// relative to the rest, so w = 2 per rad weighs both alike.
// Throws std::invalid_argument for a size mismatch or a negative weight.
std::vector<double> band_indicator(const LocalStrain& strain, std::span<const double> rotation_increments_rad = {},
                                   double rotation_weight_per_rad = 0.0);

enum class ThresholdRule {
  otsu,             // Otsu's two-class split (parameter ignored)
  fraction_of_max,  // f > parameter * max f
  quantile,         // f > quantile(parameter)
};

struct ShearBandOptions {
  int bands = 1;  // 1, or 2 for a conjugate pair
  ThresholdRule threshold_rule = ThresholdRule::otsu;
  double threshold_parameter = 0.5;
  // Hough angle step (rad), default 0.5 deg = 0.008727 rad, at most 10 deg = 0.1745 rad; the
  // final angle is refined by the fit, not limited by it.
  double angle_step_rad = 0.5 * std::numbers::pi / 180.0;
  // Strip and slice width W (m); 0 = 3 x the median nearest-neighbour distance.
  double window_width = 0;
  // Smallest angle between two conjugate bands (rad), default 20 deg = 0.3491 rad, in
  // (0, pi/2).
  double min_separation_rad = 20.0 * std::numbers::pi / 180.0;
  // Permutation test (step 7). N shuffles of the field; 0 skips the test (then no band is
  // significant). 199 resolves p down to 0.005, enough to decide at the 1 % level.
  int permutations = 199;
  // A band is significant at p <= this. 1 %, not 5 %: a run is read over tens of strain
  // windows, and at 5 % one in twenty homogeneous windows would show a "band".
  double significance_level = 0.01;
  // Seed of the shuffles (std::mt19937_64): the same input and seed give the same p-value.
  std::uint64_t seed = 1;
  // Largest band thickness, as a fraction of the smaller side of the particles' bounding
  // rectangle, that still counts as localisation (0.5: the band is no thicker than the
  // undeformed material beside it).
  double max_thickness_fraction = 0.5;
};

struct ShearBand {
  double angle_rad = 0;         // centre-line direction in [0, pi) from +x (rad)
  double cx = 0, cy = 0;        // a point of the centre line (m): the members' projected centroid
  double thickness = 0;         // sqrt(12) * weighted std of the members' offsets (m)
  double length = 0;            // extent of the members along the band (m)
  double angle_std_error_rad = 0;  // standard error of angle_rad (rad); NaN if it could not be estimated
  double elongation = 0;        // 1 - l2/l1 of the members' weighted covariance, in [0, 1]
  double contrast = 0;          // mean f of members / mean f of non-selected (inf if that is 0)
  double weight_share = 0;      // members' weight / total selected weight
  int slices_used = 0;          // slices in the final line fit (0: PCA fallback)
  std::vector<int> members;     // particle indices
  // R^2 in [0, 1]: share of the field's variance explained by "inside |r| <= thickness/2
  // vs outside" (step 7; 0 when the inside mean is not the higher).
  double explained_variance = 0;
  double p_value = std::numeric_limits<double>::quiet_NaN();  // permutation p; NaN if not tested
  bool significant = false;     // p <= significance_level and thickness within the width rule
};

struct ShearBandResult {
  double threshold = 0;             // the field value that separates selected particles
  std::vector<char> selected;       // #particles 1 if f_i > threshold
  // 1 or 2 candidate bands (strongest first); empty if nothing selected. A candidate is a
  // band only if its `significant` is set.
  std::vector<ShearBand> bands;
  bool significant = false;         // at least one band is significant
  // Of bands[0] (NaN if there is none or the test was skipped): R^2 and its p-value.
  double statistic = std::numeric_limits<double>::quiet_NaN();
  double p_value = std::numeric_limits<double>::quiet_NaN();
  // Quantiles 0.5, 0.95, 0.99 of the null distribution of R^2 (the strongest band of each
  // shuffled field); NaN if the test was skipped.
  double null_median = std::numeric_limits<double>::quiet_NaN();
  double null_q95 = std::numeric_limits<double>::quiet_NaN();
  double null_q99 = std::numeric_limits<double>::quiet_NaN();
  int permutations = 0;             // shuffles run
  double specimen_size = 0;         // smaller side of the particles' bounding rectangle (m)
  std::string reason;               // why there is no localisation; empty if significant
};

// Detects bands from #particles*2 positions xy (m; use the reference positions of the
// strain window) and #particles indicator values (any unit; NaN ignored), and tests each
// against a homogeneous field (step 7; cost about (permutations + 1) detections).
// Throws std::invalid_argument for mismatched sizes, non-finite positions, coincident
// points, bands not 1 or 2, or an option out of range.
ShearBandResult detect_shear_bands(std::span<const double> xy, std::span<const double> field,
                                   const ShearBandOptions& options = {});

// Classical band inclinations to the minor principal stress direction (rad), from the
// friction angle phi_rad and the dilatancy angle psi_rad (rad); in degrees these are
// Mohr-Coulomb 45 + phi/2, Roscoe 45 + psi/2 and Arthur et al. 45 + (phi + psi)/4.
struct BandTheory {
  double mohr_coulomb_rad = 0;  // pi/4 + phi_rad/2
  double roscoe_rad = 0;        // pi/4 + psi_rad/2
  double arthur_rad = 0;        // pi/4 + (phi_rad + psi_rad)/4
};
BandTheory band_theory_angles(double phi_rad, double psi_rad);

// Acute inclination (rad) of a band of angle theta_rad (rad) to the horizontal minor
// principal direction, min(theta, pi - theta) in [0, pi/2]: the value to compare with
// BandTheory when sigma1 is vertical (theta and its mirror pi - theta give the same
// inclination).
double inclination_to_minor_axis_rad(double theta_rad);

}  // namespace dda::analysis
