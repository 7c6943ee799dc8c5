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
#include "dda/step_context.h"

namespace dda {

// Maps a point x of block i by the step's displacement D (exact or linear rotation).
Vec2 move_point(const Vec2& x, const Vec2& centroid, const Vec6& d, bool exact_rotation);

// Largest penetration among closed contacts at the trial solution (m).
double max_penetration(const World& world, const StepContext& ctx);

// Applies the step; returns the penalty for the next step.
double update(World& world, StepContext& ctx);

}  // namespace dda
