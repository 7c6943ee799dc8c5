// SPDX-License-Identifier: MIT
/// @file
/// A run folder belongs to one run: the lock that keeps a second process out, the check for
/// what a previous run left there, the run's id (kept in OUT/run_id and in its checkpoints, so
/// that a checkpoint from another folder is refused), and history.csv streamed row by row, so
/// that a run killed at any moment keeps the rows of the steps it finished.
#pragma once
#include <string>
#include <vector>

#include "dda/biaxial.h"

namespace dda {

/// An exclusive advisory lock (flock) on DIR/.lock, held for the object's lifetime. Creates DIR.
/// Throws InputError naming the folder when another process holds the lock.
class RunFolderLock {
 public:
  explicit RunFolderLock(const std::string& dir);
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// What a previous run left in `dir` (names relative to it, sorted): summary.json, history.csv,
/// run_id, checkpoint*.bin, *.tmp, a non-empty frames/ or vtk/ (ParaView files), and an
/// ensemble's ensemble.json, members.csv and members/. Empty when `dir` does not exist.
std::vector<std::string> previous_run_files(const std::string& dir);

/// Prepares `dir` (created if missing) for a fresh run: with `overwrite` false, throws InputError
/// naming the folder and the files previous_run_files finds (suggesting `overwrite_option`); with
/// `overwrite` true removes exactly those files and returns their names (empty: nothing was there).
std::vector<std::string> prepare_fresh_run_folder(const std::string& dir, bool overwrite,
                                                  const std::string& overwrite_option = "--overwrite");

/// A new run id: 64 random bits (std::random_device) as 16 hex digits. Random, not seeded: it
/// only names the run; nothing the run computes depends on it.
std::string new_run_id();
/// DIR/run_id: the folder's run id ("" when the file is missing); written atomically.
std::string read_run_id(const std::string& dir);
void write_run_id(const std::string& dir, const std::string& id);

/// history.csv written as the run goes: the header and `rows` (a resumed run's: its checkpoint's
/// history, the authority) replace the file atomically, then each append() writes one row
/// straight to the file (write(2), no user-space buffer), so a run killed by SIGKILL keeps every
/// row appended before. Errors are InputErrors naming the file and the system's reason.
class HistoryWriter {
 public:
  HistoryWriter(const std::string& path, const std::vector<BiaxialSample>& rows);
  ~HistoryWriter();
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;
  void append(const BiaxialSample& sample);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace dda
