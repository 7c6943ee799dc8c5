// Reading a saved biaxial run folder (format: libdda's dda/run_output.h) into Snapshots and
// a macro history, so that every analysis function runs on a saved run as on a live world.
#pragma once
#include <string>
#include <vector>

#include "dda/analysis/snapshot.h"

namespace dda::analysis {

struct Frame {
  long step = 0;
  double eps1 = 0, q = 0, sigma1 = 0, sigma3 = 0;  // (-), Pa
  Snapshot snapshot;
  std::vector<double> stress;  // #particles x 3: sigma_x, sigma_y, tau_xy (Pa, tension positive)
};

// One frame file (frames/frame_NNNNNN.json). Throws std::invalid_argument naming the file and
// the field that is missing or malformed.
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
