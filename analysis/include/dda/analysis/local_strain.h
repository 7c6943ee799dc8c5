// SPDX-License-Identifier: MIT
// Local (per-particle) strain from particle kinematics: the best-fit displacement
// gradient over each particle's Delaunay neighbours for a strain window.
//
// Equation. For particle i with Delaunay neighbours j (Delaunay triangulation of the
// centroids of the reference snapshot, CGAL), with reference branch vectors
// dx_ij = x_j - x_i and relative displacements du_ij = (u_j - u_i), u = x_after - x_before,
// the 2x2 displacement gradient L_i = du/dx minimises  sum_j |du_ij - L_i dx_ij|^2:
//   L_i = (sum_j du_ij dx_ij^T) (sum_j dx_ij dx_ij^T)^-1
// (exact for any affine field). It needs two non-parallel branch vectors; otherwise the
// particle is flagged invalid and its fields are NaN.
//
// Strains are infinitesimal (meant for increments over a window; for large windows chain
// increments). With the usual tensor sign convention (extension positive):
//   eps = (L + L^T)/2, omega = (L_yx - L_xy)/2 (continuum spin, counter-clockwise positive).
// Reported, with soil-mechanics signs (compression positive for the volumetric value):
//   volumetric   eps_v = -(eps_xx + eps_yy)      > 0 for contraction, < 0 for dilation
//   deviatoric   eps_d = eps_1 - eps_2 = 2 sqrt(((eps_xx - eps_yy)/2)^2 + eps_xy^2) >= 0
//                (the maximum engineering shear strain gamma_max; simple shear of
//                 amount gamma gives eps_d = |gamma|)
//   principal    theta_1: direction of the most extensional principal strain, [0, pi) rad.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "dda/analysis/snapshot.h"

namespace dda::analysis {

struct LocalStrainOptions {
  // Ignore Delaunay neighbours farther than this (m) in the reference state (long hull
  // edges at the specimen boundary); 0 = no limit.
  double max_neighbour_distance = 0;
};

struct LocalStrain {
  // #particles*4 displacement gradients, row-major per particle: L_xx, L_xy, L_yx, L_yy.
  std::vector<double> gradient;
  std::vector<double> eps_xx, eps_yy, eps_xy;  // #particles tensor strain components (extension positive)
  std::vector<double> volumetric;              // #particles eps_v, compression positive
  std::vector<double> deviatoric;              // #particles eps_d = eps_1 - eps_2 >= 0
  std::vector<double> spin_rad;                // #particles omega (rad, CCW positive)
  std::vector<double> principal_direction_rad; // #particles theta_1 in [0, pi) (rad)
  std::vector<int> neighbour_count;            // #particles neighbours used
  std::vector<char> valid;                     // #particles 1 if L was determined
};

// Local strain between two sets of positions (#points*2 flat, m), matched by index,
// neighbours from the Delaunay triangulation of `before`. Throws std::invalid_argument for
// mismatched or odd sizes, non-finite values, coincident points or a negative distance.
LocalStrain local_strain(std::span<const double> before, std::span<const double> after,
                         const LocalStrainOptions& options = {});

// Same from the centroids of two snapshots (validated; same particle count).
LocalStrain local_strain(const Snapshot& before, const Snapshot& after, const LocalStrainOptions& options = {});

}  // namespace dda::analysis
