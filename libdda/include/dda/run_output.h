// SPDX-License-Identifier: MIT
// The run folder of a biaxial test, read back by the analysis and Python code:
//   history.csv            one row per step (BiaxialSample; header names the columns and units)
//   frames/frame_NNNNNN.json  periodic snapshots:
//     {"step", "eps1", "q" (Pa), "box": [xmin, xmax, ymin, ymax] (plates' inner faces, m),
//      "particles": {"vertex_begin": [N+1], "xy": [2V] (m), "centroid": [2N] (m),
//                    "rotation_rad": [N] (rad, cumulative), "stress": [3N] (Pa, sx, sy, txy, tension +)},
//      "contacts": {"a", "b": [M] (particle index; plates -1 bottom, -2 top, -3 left, -4 right),
//                   "state": [M] (0 open, 1 sliding, 2 locked), "normal_force", "shear_force": [M] (N/m),
//                   "point", "normal": [2M]}}
//   summary.json           figures of the run beside the paper's (summary_json, below)
// Files are written to a temporary name and renamed, so a killed run never leaves half a file;
// history.csv, which a killed run should keep, is appended row by row instead (HistoryWriter,
// run_folder.h: its last row may be cut by a kill). The folder's lock, its previous run's files
// and its run id: run_folder.h.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "dda/biaxial.h"

namespace dda {

// Writes `text` to `path` atomically: to path + ".tmp", fsync'ed, then renamed over `path`. Every
// write, the fsync and the close are checked; on any failure the temporary is removed, `path`
// is left as it was, and an InputError names the file and the system's reason (errno text).
void write_file_atomic(const std::string& path, const std::string& text);
// Writes all of `text` to the open file descriptor `fd` (retrying short writes); throws
// InputError naming `path` and the errno text when a write fails.
void write_all(int fd, const std::string& path, std::string_view text);

// The CSV header and one row of history.csv.
std::string history_csv_header();
std::string history_csv_row(const BiaxialSample& s);

// One frame as JSON text (format above).
std::string frame_json(const BiaxialTest& test, const BiaxialSample& sample);

// What a run's writer knows besides the test: the steps of its consolidation and the wall
// time of the process that finished it (s).
struct RunRecord {
  int consolidation_steps = 0;
  double wall_seconds = 0;
};

// summary.json of a finished run (every field in docs/biaxial_summary.md): the run's settings
// and perturbation, the consolidated state, the first and the largest peak, the residual, the
// loops, the servo's deviation, the warnings (the test's and the summary's) and the table
// against the paper (paper_comparison). NaN figures are written as null.
std::string summary_json(const BiaxialTest& test, const BiaxialSummary& summary, const RunRecord& record);

// The rows of the table against the paper: (quantity, the paper's value, the summary's
// figure), in the order of summary.json's "vs_paper".
struct PaperRow {
  std::string quantity;
  double paper = 0;
  double model = 0;
};
std::vector<PaperRow> paper_comparison(const BiaxialSummary& summary);

}  // namespace dda
