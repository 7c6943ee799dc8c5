// SPDX-License-Identifier: MIT
// Scenes for the hard cases of the stability suite and the speed-against-error study
// (../shared/NUMERICS.md sections 4 and 5; issue 6). Fixed inputs, like verification_scenes.h,
// so that the tests, the examples and the benchmarks see the same numbers.
// Units: SI (m, s, kg, Pa, N per metre of thickness); angles in degrees where named *_deg.
#pragma once
#include <vector>

#include "dda/scene.h"

namespace dda {
class World;
}

namespace dda::scenes {

// A fixed irregular convex hexagon (m, counter-clockwise), about 1 m across, with its centroid
// near the origin and a non-zero product moment Sxy: a shape whose mass matrix couples the
// rotation to the strains (M34, M35, M36 != 0), unlike the square's.
std::vector<Vec2> irregular_hexagon();

// A single free block of the given shape spinning at `omega` (rad/s), dynamic mode, no gravity,
// no contact, fixed time step `dt` (s). `model` is Rigid or Deformable. Block 0.
Scene spinning_block(const std::vector<Vec2>& shape, BlockModel model, double omega, double dt,
                     bool exact_rotation);

// Two deformable squares (side `size`) stacked between a fixed bottom plate and a rigid top
// plate that moves only vertically and carries a downward force `force` (N/m) at its centre;
// the lower block has Young's modulus `e_bottom`, the upper one `e_top` (Pa), both Poisson
// ratio `nu`; frictionless joints, plane strain, no gravity, static mode, fixed penalty.
// Blocks: 0 bottom plate, 1 lower block, 2 upper block, 3 top plate; point load 0.
// Plates use the lower block's material (they are fixed / rigid, so only E_max sees it).
Scene stiffness_contrast(double e_bottom, double e_top, double force, double nu = 0.25,
                         double size = 1.0);

// A rigid square (side `size`) standing on a fixed floor, rotated by `tilt_deg`
// counter-clockwise about its bottom-left corner, which touches the floor at the origin: the
// bottom edge is `tilt_deg` off the floor's top edge (near-parallel edges for small tilts).
// Gravity (0, -9.81); friction `friction_deg`; the mode given. Blocks: 0 floor, 1 square.
Scene tilted_square(double tilt_deg, AnalysisMode mode = AnalysisMode::Static,
                    double friction_deg = 30, double size = 1.0);

// Two squares rotated 45 deg (diamonds, side `size`), corner on corner: the bottom one fixed,
// the top one of the given model pushed down by `force` (N/m) at its centroid, friction 20 deg,
// in the given mode, no gravity. Blocks: 0 bottom, 1 top; point load 0.
Scene loaded_diamonds(double force, BlockModel model, AnalysisMode mode, double size = 1.0);

// `count` deformable slivers (length `length`, thickness `thickness`) on a fixed floor under
// gravity, the first one lying on the floor and each next one on the previous one, each next
// sliver 10 % shorter so that no two corners coincide, the lowest sliver's bottom `lift` (m)
// above the floor (0: touching). Friction `friction_deg`; density 2000 kg/m^3, E = 1e9 Pa.
// Blocks: 0 floor, 1..count the slivers from the bottom up.
Scene slivers(int count, AnalysisMode mode, double length = 1.0, double thickness = 0.01,
              double lift = 0, double friction_deg = 30);

// The dense packing of the stability suite: `columns` x `rows` regular octagons of
// circumscribed diameter `diameter` (m) on a square lattice, flats facing their four
// neighbours, each turned by a fixed pseudo-random angle in [-jitter_deg, +jitter_deg] (so
// that facing edges are near-parallel, within the 3 deg angle tolerance for the default 1 deg),
// spaced just wide enough that no two turned grains overlap. Inside a box: fixed floor
// (block 0) and side walls (blocks 1, 2), and a rigid top plate (block 3, moving only
// vertically) resting on the top row, which carries point load 0 at its centre (set it with
// World::set_point_load). Grains are blocks 4 .. 4 + columns * rows - 1, of the given model,
// E = 1e9 Pa, nu = 0.25, rho = 2650 kg/m^3, friction 25 deg between grains, 5 deg against the
// walls and the plate, gravity on, static mode, adaptive penalty, dt = 1e-3 s, g2 = 0.005.
Scene dense_packing(int columns, int rows, double jitter_deg = 1.0, double diameter = 0.02,
                    BlockModel model = BlockModel::Deformable);
constexpr int kPackingFloor = 0, kPackingLeft = 1, kPackingRight = 2, kPackingTop = 3,
              kPackingFirstGrain = 4;

// `count` rigid squares (side `size`) above a fixed base, each `gap` (m) above the one below
// (the first `gap` above the base), under gravity 9.81, friction 30 deg, density 2000, static
// mode, dt = 1e-2 s: the stack of verification_scenes.h before it has settled.
// Blocks: 0 base, 1..count from the bottom up.
Scene settling_stack(int count, double gap, double size = 1.0);

// `count` rigid squares (side `size`) stacked on a fixed base, and one more square of the same
// size released `drop_height` (m) above the top of the stack (gap between faces), offset
// sideways by `offset` (m); dynamic mode, gravity 9.81, friction 30 deg, density 2000.
// Blocks: 0 base, 1..count the stack from the bottom up, count + 1 the falling block.
Scene drop_on_stack(int count, double drop_height, double size = 0.5, double offset = 0.1);

// `count` rigid unit squares in a row along x, `gap` (m) apart face to face (every other one
// raised by 0.1 m so that no corners coincide), no gravity, static mode, and block 0 driven into
// the row at `push` m per step (prescribed u0; v0, r0 held). With gaps wider than the contacts'
// initial closing band (the detection's initial_closed_gap) and a push that closes them all,
// the first step closes the faces one after the other: each open-close iteration finds the next
// face penetrated, a wave of two contact changes per iteration along the row. Touching faces
// (gap 0) start closed instead. Blocks: 0 the driver, 1..count-1 the row.
Scene pushed_row(int count, double push = 1e-4, double gap = 0);

// Housner's rocking block: a rigid rectangle of half-width `b` and half-height `h` (m) on a
// fixed floor, tilted by `tilt_rad` (0 < tilt_rad < atan(b / h)) about its bottom-right corner,
// which rests on the floor at the origin; released at rest. Dynamic mode, gravity 9.81,
// friction 80 deg (no sliding), fixed penalty (so that the adaptive rule does not perturb the
// reference). Blocks: 0 floor, 1 block. Time step `dt` (s).
Scene rocking_block(double b, double h, double tilt_rad, double dt = 1e-3);

// Tilt of the rocking block (rad): the angle of its bottom edge above the floor, positive while
// it leans on the bottom-right corner (the rocking angle theta of Housner's equation).
double rocking_angle_rad(const World& world);

}  // namespace dda::scenes
