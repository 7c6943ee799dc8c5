// SPDX-License-Identifier: MIT
// Stage 8: the accepted step is applied to the world.
//  - vertices: x <- x0 + (u0, v0) + R(r0) (I + E) X, X = x - x0, E the strain of D: the strain
//    part first, then the exact rotation of the rigid part, so that a spinning block keeps its
//    area ([N] transplacement_apply_exact, [Wu15], [CZ00]); with exact_rotation off, the
//    linear map x <- x + T(x) D (area grows by (1 + r0^2) per step);
//  - moments recomputed by simplex integration; cumulative rotation += r0;
//  - stress sigma += C d(eps), rotated by R(r0) with the block;
//  - velocity v <- 2 D / dt - v (dynamic), zero (static);
//  - contact memory: gap, forces, elastic shear; bonds break on opening or sliding;
//  - load points and anchors move with their blocks;
//  - penalty (paper eq. 6): pn <- max(pm / g3, 1/3) pn, pm = largest penetration / w0, when
//    adaptive and some contact is closed.
#pragma once
#include "step_context.h"

namespace dda {

// Maps a point x of block i by the step's displacement D (exact or linear rotation).
Vec2 move_point(const Vec2& x, const Vec2& centroid, const Vec6& d, bool exact_rotation);

// Determinant of the linear part of a block's map over a step with displacement D: with exact
// rotation det(I + E) = (1 + eps_x)(1 + eps_y) - gamma_xy^2 / 4 (a rotation keeps it); with the
// linear map det(I + E + W) = that + r0^2. The map is affine within the block, so the moved
// polygon's area is det times the old one, and a simple counter-clockwise polygon stays simple
// and counter-clockwise exactly when det > 0 (det < 0 mirrors it, det = 0 flattens it).
double block_map_determinant(const Vec6& d, bool exact_rotation);

// The first deformable block whose map over the step (ctx.d) has det <= 0 (or not finite), so
// that the update would make its area non-positive, turning it inside out; -1 if none. Rigid and
// fixed blocks keep their shape. O(1) per block: no polygon test is needed, since every block
// starts simple and counter-clockwise (World's validation) and each accepted step keeps it so.
// `det` (if given) receives the offending block's determinant.
int first_inverted_block(const World& world, const StepContext& ctx, double* det = nullptr);

// Largest penetration among closed contacts at the trial solution (m).
double max_penetration(const World& world, const StepContext& ctx);

// Applies the step ctx.d, solved at ctx.dt and ctx.penalty from `state` at state.time, to the
// blocks, the contacts' memory, the load points and the anchors of `state`; returns the penalty
// for the next step (N/m per m of thickness). `scene` gives the settings, the materials and the
// blocks the points ride on; w0 (m) scales the penetration target, max_youngs_modulus (Pa) the
// penalty's floor. The clock (step, time, dt) is the caller's to advance.
double update(const Scene& scene, double w0, double max_youngs_modulus, WorldState& state, StepContext& ctx);

}  // namespace dda
