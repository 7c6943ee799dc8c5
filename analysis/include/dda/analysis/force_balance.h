// SPDX-License-Identifier: MIT
// The paper's single-particle force balance (sections 4.4 and 4.5, Figure 6): when does
// particle 3 move outward under the vertical load P1 (loading), and when does the
// lateral load P3 push it back inward (unloading)?
//
// Free body (angles in radians in the API, named *_rad; degrees only in this comment)
// ---------------------------------------------------------------------
// Particle 1 sits on particle 3 (and on its mirror image, particle 2, on the other side)
// and carries the vertical load P1. Particle 3 sits on particle 4. The centre lines 1-3
// and 4-3 both make the packing angle alpha with the vertical loading axis (alpha = 30 deg
// for the triangular packing, 45 deg for the square packing at 45 deg to the axis; see
// packing.h). P3 is the horizontal (confining) force on particle 3, pointing inward.
// phi is the inter-particle friction angle; at the onset of slip every contact carries
// a friction force N tan(phi) opposing the relative slip. Per unit thickness.
//
// Loading (1 moves down, 3 moves outward, 4 is fixed). Unit vectors: from 1 to 3
// n13 = (sin a, -cos a); from 4 to 3 n43 = (sin a, cos a); x outward, y up.
//   Particle 1, vertical:   P1 = 2 (N cos a + N tan(phi) sin a)
//     => N = P' = P1 / (2 cos a (1 + tan a tan phi))            (the paper's P')
//   Particle 3, from 1:     P' n13 - P' tan(phi) (cos a, sin a)
//               from 4:     N4 n43 + N4 tan(phi) (-cos a, sin a)
//               external:   (-P3, 0)
//   vertical:   (N4 - P') (cos a + tan(phi) sin a) = 0  => N4 = P'
//   horizontal: P3 = 2 P' (sin a - tan(phi) cos a)
//   =>  P1 / P3 = (1 + tan a tan phi) / (tan a - tan phi) = cot(a - phi)        (L)
// Particle 3 moves outward once P1 > cot(a - phi) P3; for a <= phi it is self-locked
// (no P1 can push it out; the functions return +infinity).
//
// Unloading (P1 falls, P3 pushes 3 inward and 1 upward): every friction force reverses,
//   P'' = P1 / (2 cos a (1 - tan a tan phi)),  P3 = 2 P'' (sin a + tan(phi) cos a)
//   =>  P3 / P1 = (tan a + tan phi) / (1 - tan a tan phi) = tan(a + phi)         (U)
// (+infinity for a + phi >= 90 deg). Between the two, tan(a - phi) < P3/P1 < tan(a + phi),
// particle 3 does not move: the delay that makes the hysteresis loop (section 4.5).
// Note that the paper writes only P' (with the + sign); the unloading balance needs
// P'' (friction reversed), otherwise 1.192 below cannot be reproduced.
//
// The paper's numbers
// -------------------
// All four are reproduced exactly (to the paper's 3-4 digits) by (L) and (U) with
// phi = 15 deg, not with the inter-particle friction phi = 25 deg stated in section 3:
//   3.732 = cot(30 - 15) = cot 15 deg = 2 + sqrt(3)  compact, triangular (alpha = 30 deg), loading
//   1.732 = cot(45 - 15) = cot 30 deg = sqrt(3)      residual, square (alpha = 45 deg), loading
//   2.748 ~ cot(35 - 15) = cot 20 deg = 2.74748     alpha = 35 deg, loading (P1 > 2.748 P3;
//           one unit off in the last digit; tan(phi) rounded to 0.268 gives 2.74788)
//   1.192 ~ tan(35 + 15) = tan 50 deg = 1.19175     alpha = 35 deg, unloading (P3 > 1.192 P1)
// With phi = 25 deg the same formulas give 11.430, 2.747, 5.671 and 1.732 instead; no
// other single phi, and no reading of alpha from the horizontal, reproduces the set (the
// horizontal reading swaps 2.748 and 1.192 between loading and unloading). The paper's
// "3.732 P3 = 746 kPa for P3 = 200 kPa" treats the force ratio as the stress ratio, and
// its "residual strength about 46.6 % of the peak" is 1.732/3.732 = 0.4641 (46.4 %).
#pragma once

#include <vector>

namespace dda::analysis {

enum class ForceBalanceMode { loading, unloading };

// Contact force between particles 1 and 3 at the onset of slip (N per unit thickness) under
// the vertical load p1 on particle 1 (N per unit thickness):
// loading P' = P1 / (2 cos a (1 + tan a tan phi)), unloading P'' = P1 / (2 cos a (1 - tan a tan phi)).
// alpha_rad, phi_rad in radians. Throws std::invalid_argument for alpha outside (0, pi/2),
// phi outside [0, pi/2), or (unloading) alpha + phi >= pi/2.
double contact_force(double p1, double alpha_rad, double phi_rad, ForceBalanceMode mode);

// Critical load ratio (dimensionless), alpha_rad and phi_rad in radians:
//   loading:   P1/P3 = cot(alpha - phi)   (particle 3 moves outward above it; +inf if alpha <= phi)
//   unloading: P3/P1 = tan(alpha + phi)   (particle 3 moves inward above it; +inf if alpha + phi >= pi/2)
// Throws std::invalid_argument for alpha outside (0, pi/2) or phi outside [0, pi/2).
double critical_load_ratio(double alpha_rad, double phi_rad, ForceBalanceMode mode);

// The packing angle alpha (rad) at which loading starts for a given P1/P3 > 0 and friction
// angle phi_rad (rad): alpha = phi + atan(P3/P1) (inverse of (L)).
double loading_packing_angle_rad(double p1_over_p3, double phi_rad);

// One row of the comparison with the paper.
struct ForceBalanceRow {
  const char* label;        // what the paper says
  ForceBalanceMode mode;
  double alpha_rad;         // rad
  double phi_rad;           // rad
  double paper_value;       // the paper's number (-)
  double value;             // critical_load_ratio(alpha_rad, phi_rad, mode) (-)
  const char* closed_form;  // the exact value, e.g. "cot 15 deg = 2 + sqrt(3)"
};

// The paper's four numbers with the inputs that reproduce them (phi = 15 deg), followed by
// the same four states evaluated with the stated phi = 25 deg.
std::vector<ForceBalanceRow> paper_force_balance_table();

}  // namespace dda::analysis
