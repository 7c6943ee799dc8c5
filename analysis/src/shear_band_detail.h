// SPDX-License-Identifier: MIT
// Internal interface between the band detector (shear_band.cpp) and its significance test
// (shear_band_significance.cpp): the test re-runs the detector on permuted fields, so it
// needs the detection without the input checks and the Delaunay pass (done once).
#pragma once

#include <span>

#include "dda/analysis/shear_band.h"

namespace dda::analysis::detail {

// Axis-aligned bounding rectangle of the particles (m).
struct Rect {
  double xmin, xmax, ymin, ymax;
  bool contains(double x, double y) const { return x >= xmin && x <= xmax && y >= ymin && y <= ymax; }
};

// Steps 2-6 of the header's method on checked input: xy (#particles*2, m), field
// (#particles), strip width W (m) and the particles' bounding rectangle. Fills threshold,
// selected and bands; leaves the significance fields at their defaults.
ShearBandResult detect_candidates(std::span<const double> xy, std::span<const double> field,
                                  const ShearBandOptions& options, double W, const Rect& domain);

// The permutation test and the width rule (docs/shear_band.md): fills each band's
// explained_variance, p_value and significant, and the result's significance fields.
void assess_significance(std::span<const double> xy, std::span<const double> field, const ShearBandOptions& options,
                         double W, const Rect& domain, ShearBandResult& result);

}  // namespace dda::analysis::detail
