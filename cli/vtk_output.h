// SPDX-License-Identifier: MIT
// ParaView files of any scene's run: each frame as three XML unstructured grids (.vtu) and a
// .pvd time series of each. Written by `dda run --vtk` as the run goes and by
// `python -m dda.scene_vtk RUN` from a finished run's frames (the same code).
//  - blocks_NNNNNN.vtu: the free blocks, one polygon cell each, with cell data velocity
//    (3-vector, m/s, z = 0), angular_velocity_rad_s, rotation_rad (cumulative, CCW +),
//    stress (3 x 3 tensor as nine components row by row, Pa, tension +; zz, xz, yz are 0),
//    mean_stress (Pa, compression +: -(sigma_x + sigma_y) / 2), block (index in the scene),
//    model (0 deformable, 1 rigid) and material;
//  - fixed_NNNNNN.vtu: the fixed blocks and those with a prescribed motion, the same fields;
//  - contacts_NNNNNN.vtu: one vertex cell per contact at its point, with force (3-vector, N/m:
//    the force on block a, normal_force along the normal plus shear_force along the tangent),
//    normal (3-vector, from b toward a), normal_force, shear_force (N/m), state (0 open,
//    1 sliding, 2 locked), a and b.
#pragma once
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace dda::cli {

struct FrameVtu {
  long step = 0;
  double time = 0;  // s
  std::string blocks, fixed, contacts;  // the three files' text
};

// The .vtu texts of one frame (the text of frames/frame_NNNNNN.json as `dda run` writes it).
// `prescribed` gives the flags (one per block) of a frame written before frames held
// blocks.prescribed; asked only for such a frame. Throws InputError naming what is missing.
FrameVtu frame_vtu(const std::string& frame_text, const std::function<std::vector<int>()>& prescribed = {});

// The .pvd series of a run's VTK folder: blocks.pvd, fixed.pvd and contacts.pvd, rewritten
// whole (atomically) at each frame added, so a killed run leaves series that open.
class VtkSeries {
 public:
  // `folder`: where the .vtu and .pvd files go (created). `resume_step` >= 0: a resumed run
  // keeps the entries of blocks.pvd up to that step; < 0: a fresh series.
  VtkSeries(std::string folder, long resume_step = -1);
  // Writes the frame's three .vtu files and the three .pvd files.
  void add(const FrameVtu& frame);
  const std::vector<std::pair<long, double>>& entries() const { return entries_; }
  const std::string& folder() const { return folder_; }

 private:
  std::string folder_;
  std::vector<std::pair<long, double>> entries_;  // (step, time s)
};

// Writes every frame of the run folder `run` (written by `dda run`) into `folder` (default
// RUN/vtk) with the .pvd series; frames written before frames held blocks.prescribed take it
// from RUN/scene.json. Returns the steps written. InputError when there is no frame to export
// or a frame is not a `dda run` frame.
std::vector<long> export_scene_vtk(const std::string& run, const std::string& folder = "");

}  // namespace dda::cli
