// SPDX-License-Identifier: MIT
// Stage 4: contact terms by state, added to the block terms of stage 3.
//   closed (sliding or locked), normal spring pn on the gap:   energy pn/2 gap(D)^2
//       K += pn n n^T,  F -= pn gap0 n           ([S88] Eqs. 4.36-4.46), n = [n_a; n_b]
//   locked, shear spring ks on the elastic shear:              energy ks/2 shear(D)^2
//       K += ks t t^T,  F -= ks shear0 t         ([TCK] Eqs. 56-64)
//   sliding, Coulomb friction as a known force opposing slip, at the normal force N_prev of
//   the previous solve (the friction settling, friction_settle.h, makes it the step's own):
//       F -= slip_sign (N_prev tan(phi) + c L_c) t
#pragma once
#include "solver/linear_solve.h"

namespace dda {

// The springs a contact in `state` puts into K, the one statement of the rule above (the
// solver's low-rank updates take their change from it too, through StepContext::springs): none
// when open; when closed the normal spring, pn on the gap (r = n, r0 = gap0; [S88] Eqs.
// 4.36-4.46); then, when locked, the shear spring, ks on the elastic shear (r = t, r0 = shear0;
// [TCK] Eqs. 56-64).
ContactSprings contact_springs(const ContactKinematics& kin, ContactState state, double pn, double ks);

// Writes ctx.springs (contact_springs of every contact at its state, pn, ks of ctx) and
// assembles K and F from the block terms and those springs, plus the friction of the sliding
// contacts; the solver takes K's contact part from ctx.springs.
void assemble_contact(const World& world, StepContext& ctx, SolverState& sys);

}  // namespace dda
