// SPDX-License-Identifier: MIT
// Stage 3: per-block submatrices K_ii and load vectors F_i over Shi's six unknowns.
// Only what the scene needs is assembled: the elastic term for deformable blocks, inertia
// unless in pure static mode, body force only with non-zero gravity, point loads and
// anchored points only where there are any. Fixed blocks get nothing.
#pragma once
#include "step_context.h"

namespace dda {

// Elastic matrix C (Pa) for engineering shear strain:
//   plane stress  C = E/(1-nu^2) [[1, nu, 0], [nu, 1, 0], [0, 0, (1-nu)/2]]
//   plane strain  C = E/((1+nu)(1-2nu)) [[1-nu, nu, 0], [nu, 1-nu, 0], [0, 0, (1-2nu)/2]]
Mat3 elastic_matrix(double youngs_modulus, double poisson_ratio, ElasticModel model);

// Shi's mass matrix integral of T^T T dA (m^2, m^3, m^4 entries), times rho gives M
// ([S88] Eq. 2.57). Arguments: area S (m^2) and central moments sxx, syy, sxy (m^4).
Mat6 mass_matrix(double area, double sxx, double syy, double sxy);

// Fills ctx.block_k, ctx.block_f and ctx.prescribed_d for time step ctx.dt:
//   elastic        K_ii(3:6,3:6) += S C
//   initial stress F_i(3:6)      -= S sigma
//   inertia        K_ii += 2 rho M / dt^2,  F_i += 2 rho M v / dt   (dynamic: v = velocity)
//   body force     F_i(0:2)     += rho S g
//   point load     F_i += T(x_p)^T f
//   anchored point K_ii += pf T^T T,  F_i += pf T^T (anchor target - point)
void assemble_block(const World& world, StepContext& ctx);

}  // namespace dda
