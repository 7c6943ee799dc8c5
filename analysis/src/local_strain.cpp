// SPDX-License-Identifier: MIT
#include "dda/analysis/local_strain.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dda/analysis/neighbours.h"

namespace dda::analysis {

LocalStrain local_strain(std::span<const double> before, std::span<const double> after,
                         const LocalStrainOptions& options) {
  if (before.size() != after.size())
    throw std::invalid_argument("local_strain: before has " + std::to_string(before.size()) +
                                " coordinates, after has " + std::to_string(after.size()));
  if (!(options.max_neighbour_distance >= 0))
    throw std::invalid_argument("local_strain: max_neighbour_distance must be >= 0");
  const Adjacency adj = delaunay_neighbours(before);  // checks size, finiteness, coincidence
  for (std::size_t k = 0; k < after.size(); ++k)
    if (!std::isfinite(after[k]))
      throw std::invalid_argument("local_strain: after[" + std::to_string(k) + "] is not finite");
  const std::size_t n = before.size() / 2;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LocalStrain out;
  out.gradient.assign(4 * n, nan);
  out.eps_xx.assign(n, nan);
  out.eps_yy.assign(n, nan);
  out.eps_xy.assign(n, nan);
  out.volumetric.assign(n, nan);
  out.deviatoric.assign(n, nan);
  out.spin_rad.assign(n, nan);
  out.principal_direction_rad.assign(n, nan);
  out.neighbour_count.assign(n, 0);
  out.valid.assign(n, 0);
  const double dmax2 = options.max_neighbour_distance * options.max_neighbour_distance;
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = before[2 * i], yi = before[2 * i + 1];
    const double ui = after[2 * i] - xi, vi = after[2 * i + 1] - yi;
    // A = sum dx dx^T (symmetric), B = sum du dx^T.
    double axx = 0, axy = 0, ayy = 0, bxx = 0, bxy = 0, byx = 0, byy = 0;
    double scale = 0;
    int count = 0;
    for (int j : adj.of(i)) {
      const double dx = before[2 * j] - xi, dy = before[2 * j + 1] - yi;
      const double d2 = dx * dx + dy * dy;
      if (dmax2 > 0 && d2 > dmax2) continue;
      const double du = (after[2 * j] - before[2 * j]) - ui, dv = (after[2 * j + 1] - before[2 * j + 1]) - vi;
      axx += dx * dx;
      axy += dx * dy;
      ayy += dy * dy;
      bxx += du * dx;
      bxy += du * dy;
      byx += dv * dx;
      byy += dv * dy;
      scale += d2;
      ++count;
    }
    out.neighbour_count[i] = count;
    const double det = axx * ayy - axy * axy;
    // Non-parallel branch vectors: det well above rounding relative to (trace A)^2.
    if (count < 2 || !(det > 1e-12 * scale * scale)) continue;
    // L = B A^-1 with A^-1 = [ayy, -axy; -axy, axx] / det.
    const double lxx = (bxx * ayy - bxy * axy) / det;
    const double lxy = (bxy * axx - bxx * axy) / det;
    const double lyx = (byx * ayy - byy * axy) / det;
    const double lyy = (byy * axx - byx * axy) / det;
    out.gradient[4 * i + 0] = lxx;
    out.gradient[4 * i + 1] = lxy;
    out.gradient[4 * i + 2] = lyx;
    out.gradient[4 * i + 3] = lyy;
    const double exx = lxx, eyy = lyy, exy = 0.5 * (lxy + lyx);
    out.eps_xx[i] = exx;
    out.eps_yy[i] = eyy;
    out.eps_xy[i] = exy;
    out.volumetric[i] = -(exx + eyy);
    out.deviatoric[i] = 2.0 * std::hypot(0.5 * (exx - eyy), exy);
    out.spin_rad[i] = 0.5 * (lyx - lxy);
    double t = 0.5 * std::atan2(2.0 * exy, exx - eyy);
    if (t < 0) t += std::numbers::pi;
    if (t >= std::numbers::pi) t -= std::numbers::pi;
    out.principal_direction_rad[i] = t;
    out.valid[i] = 1;
  }
  return out;
}

LocalStrain local_strain(const Snapshot& before, const Snapshot& after, const LocalStrainOptions& options) {
  validate(before);
  validate(after);
  if (before.particle_count() != after.particle_count())
    throw std::invalid_argument("local_strain: before has " + std::to_string(before.particle_count()) +
                                " particles, after has " + std::to_string(after.particle_count()));
  return local_strain(std::span<const double>(before.centroid), std::span<const double>(after.centroid), options);
}

}  // namespace dda::analysis
