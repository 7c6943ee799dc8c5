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

void assemble_contact(const World& world, StepContext& ctx, SolverState& sys);

}  // namespace dda
