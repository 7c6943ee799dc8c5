// SPDX-License-Identifier: MIT
// Verification scenes with analytic answers, shared by the tests, the examples and the
// benchmarks (fixed inputs, so that every user of a scene sees the same numbers).
#pragma once
#include "dda/scene.h"

namespace dda {
class World;
}

namespace dda::scenes {

// A square block of side `size` (m) resting on a fixed plank inclined at `slope_deg`.
// Block 1 is the sliding block, block 0 the plank. The block's bottom face touches the
// plank's top face, `start` (m) up the slope from the plank's lower end. Gravity (0, -g).
// Friction `friction_deg` between block and plank. Fixed penalty (so that the analytic answer
// is not perturbed by the adaptive rule's target penetration).
Scene incline(double slope_deg, double friction_deg, AnalysisMode mode, double g = 9.81,
              double size = 0.5, double length = 4.0, double start = 3.0);

// The same incline in the slope's own frame: a level fixed plank (block 0, top face y = 0,
// x in [0, length]) and gravity tilted by the slope, g (sin a, -cos a), so that down the slope
// is +x. The square block (block 1, rigid, side `size`) sits `gap` (m) above the plank, its
// left face at x = `start`: level coordinates place it at an exact gap (0 exactly, or 1e-12 m
// either way), which rotated ones cannot (round-off puts a vertex 1e-16 m in or out).
// Its displacement down the slope is the centroid's x displacement.
Scene level_incline(double slope_deg, double friction_deg, double gap, double size = 1.0, double g = 9.81,
                    double length = 40.0, double start = 1.0);

// Displacement of the block along the slope, down-slope positive (m), from its centroid.
double incline_displacement(const World& world, double slope_deg);

// A free square (side 1 m) spinning at `omega` (rad/s) in dynamic mode, no gravity, no contact.
Scene spinning_square(double omega, double dt, bool exact_rotation);

// A deformable square (side `size`) between a fixed bottom plate and a rigid top plate that
// moves only vertically and carries a downward force `force` (N/m) at its centre; frictionless
// plates, plane strain. Blocks: 0 bottom plate, 1 specimen, 2 top plate; point load 0.
Scene compressed_block(double force, double youngs_modulus = 1e8, double poisson_ratio = 0.25,
                       double size = 1.0);

// `count` rigid squares (side `size`) stacked on a fixed base under gravity g, static mode.
// Blocks: 0 base, 1..count the stack from the bottom up.
Scene stack(int count, double size = 1.0, double g = 9.81, double density = 2000);

// Two squares rotated 45 deg (diamonds), corner on corner: the bottom one fixed, the top one
// rigid and pushed down by `force` (N/m) at its centroid, static mode. Blocks: 0 bottom, 1 top.
Scene diamonds(double force, double size = 1.0);

// `rows` x `columns` deformable squares of side `size` (m) stacked in columns on a fixed base,
// touching (no gaps), under gravity (0, -9.81) in static mode: the static grids of the small- and
// mid-size benchmarks (columns = rows = 5, 10, 20, 40, 80 give 26, 101, 401, 1,601 and 6,401
// blocks). Material E 1e10 Pa, nu 0.25, rho 2600 kg/m^3; friction 30 deg. Block 0 is the base
// (a slab of thickness `size`, reaching `size` past the grid on either side); block 1 + r *
// columns + c is the square of row r (from the bottom) and column c (from the left).
Scene square_grid(int rows, int columns, double size = 1.0);

// A 10 x 10 lattice of slightly jittered 11-gons (deterministic) falling under gravity into a
// fixed box, dynamic mode: the determinism scene (100 particles + 3 walls).
Scene granular_box(int rows = 10, int columns = 10);

}  // namespace dda::scenes
