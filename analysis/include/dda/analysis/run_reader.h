// SPDX-License-Identifier: MIT
// Reading a saved run folder into Snapshots and a history, so that every analysis function
// runs on a saved run as on a live world: a biaxial run's (format: libdda's dda/run_output.h)
// or any scene's (`dda run`, docs/user_guide/run_folder.md).
#pragma once
#include <string>
#include <vector>

#include "dda/analysis/snapshot.h"

namespace dda::analysis {

struct Frame {
  long step = 0;
  bool biaxial = true;  // a biaxial test's frame (eps1, q, sigma1, sigma3 set), or any scene's
  double eps1 = 0, q = 0, sigma1 = 0, sigma3 = 0;  // (-), Pa; 0 in a scene's frame
  double time = 0;                                 // s (a scene's frame; 0 in a biaxial one)
  Snapshot snapshot;
  std::vector<double> stress;  // #particles x 3: sigma_x, sigma_y, tau_xy (Pa, tension positive)
  // A scene's frame: the block of each particle, and of each wall k (contact code -(k + 1)):
  // the fixed blocks and those with a prescribed motion. Empty in a biaxial frame.
  std::vector<int> particle_block, wall_block;
};

// One frame file (frames/frame_NNNNNN.json), either format. A scene's frame becomes a snapshot
// whose particles are its free blocks, whose walls are its fixed and prescribed blocks and
// whose box is the particles' bounding box; contacts between two walls are left out. Throws
// std::invalid_argument naming the file and the field that is missing or malformed.
Frame read_frame(const std::string& path);

// Paths of all frames of a run folder, in step order.
std::vector<std::string> list_frames(const std::string& run_dir);

// history.csv as columns by name (every column numeric).
struct History {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  const std::vector<double>& column(const std::string& name) const;  // throws if absent
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
};
History read_history(const std::string& path);

}  // namespace dda::analysis
