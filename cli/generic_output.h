// SPDX-License-Identifier: MIT
// The run folder of any scene (`dda run`): history.csv's generic columns, the frames and the
// summary, from a World and its step reports. Formats: docs/user_guide/run_folder.md.
#pragma once
#include <string>
#include <vector>

#include "dda/world.h"

namespace dda::cli {

// The blocks whose resultant contact force history.csv records: every fixed block and every
// block with a prescribed motion, in index order.
std::vector<int> reaction_blocks(const World& world);

// Translational and rotational kinetic energy of the blocks, sum of m |v|^2 / 2 + I w^2 / 2
// with m = rho S0 and I = rho (Sxx + Syy) (J per m of thickness). Strain rates are left out.
double kinetic_energy(const World& world);

// The resultant moment of the contact forces on each block of `blocks`, about the block's
// centroid, counter-clockwise positive: sum over its closed contacts of (p - c) x f, with f the
// contact's force on the block at block a's contact vertex p at the end of the step (N m per m
// of thickness, that is N).
std::vector<double> contact_moments(const World& world, const std::vector<int>& blocks);

// history.csv's header line (with its newline): step (the steps completed: the row of the
// state frame_NNNNNN shows has step NNNNNN), time_s, dt_s, attempts,
// open_close_iterations, converged, friction_solves, friction_settled, contacts, open, sliding,
// locked, max_penetration_m, penalty, kinetic_energy_J_per_m, then blockK_fx_N_per_m,
// blockK_fy_N_per_m and blockK_moment_N for each block of `reactions`.
std::string history_header(const std::vector<int>& reactions);
// One row of history.csv for the step `r` the world just took.
std::string history_row(const World& world, const StepReport& r, const std::vector<int>& reactions);

// A frame: step, time_s; blocks (vertex_begin [N+1], xy [2V] m, centroid [2N] m, velocity
// [2N] m/s, angular_velocity_rad_s [N], rotation_rad [N], stress [3N] Pa (sigma_x, sigma_y,
// tau_xy, tension positive), strain_rate [3N] 1/s, model [N] (0 deformable, 1 rigid, 2 fixed),
// prescribed [N] (bit k: unknown k prescribed; 0 free), material [N]); contacts (a, b, state (0 open, 1 sliding, 2 locked), normal_force, shear_force
// N/m, point [2C] m, normal [2C] from b toward a).
std::string frame_json(const World& world);

// What summary.json says of a run besides the world's state.
struct RunTally {
  long steps = 0;               // steps taken by this run (resumed runs: all of them)
  long steps_with_cuts = 0;     // steps that needed more than one attempt
  long unconverged_steps = 0;   // steps accepted with the open-close iteration unsettled
  long friction_unsettled_steps = 0;
  double wall_seconds = 0;      // of the process that finished the run
  std::string scene_file;       // the scene file it ran
  std::string stop;             // "steps N" or "time T s"
};

// summary.json: steps, simulated_time_s, set_time_step_s, steps_with_cuts, unconverged_steps,
// friction_unsettled_steps, kinetic_energy_J_per_m, blocks, contacts by state, state_hash,
// wall_seconds, scene_file, stop and warnings.
std::string summary_json(const World& world, const RunTally& tally);

}  // namespace dda::cli
