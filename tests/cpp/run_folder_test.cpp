// SPDX-License-Identifier: MIT
// The run folder's files: writes that fail say so, the folder's lock, a previous run's files,
// the streamed history.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/mount.h>
#include <unistd.h>

#include "dda/errors.h"
#include "dda/run_folder.h"
#include "dda/run_output.h"

using namespace dda;
namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

// On a full filesystem (a 64 KiB tmpfs, filled) a write throws naming the file and the reason,
// and leaves the good file it was to replace as it was, with no temporary beside it.
TEST(RunFolder, AFailedWriteSaysSoAndKeepsTheGoodFile) {
  const fs::path dir = fresh_dir("dda_full_fs");
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=64k") != 0) {
    const int e = errno;
    fs::remove_all(dir);
    GTEST_SKIP() << "cannot mount a small tmpfs at " << dir << " (" << std::strerror(e)
                 << "): the full-disk test needs root (or CAP_SYS_ADMIN)";
  }
  struct Unmount {
    fs::path d;
    ~Unmount() {
      ::umount(d.c_str());
      fs::remove_all(d);
    }
  } unmount{dir};
  const fs::path good = dir / "summary.json";
  write_file_atomic(good.string(), "{\"good\": true}\n");
  {  // fill the filesystem
    std::ofstream filler(dir / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (int k = 0; k < 64 && filler; ++k) filler.write(block.data(), block.size()), filler.flush();
  }
  for (const std::string& text : {std::string(100, 'y'), std::string(20000, 'z')}) {
    try {
      write_file_atomic(good.string(), text);
      ADD_FAILURE() << "a write of " << text.size() << " bytes to a full filesystem succeeded";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(good.string()), std::string::npos) << what;
      EXPECT_NE(what.find(std::strerror(ENOSPC)), std::string::npos) << what;
    }
    EXPECT_EQ(read(good), "{\"good\": true}\n");
    EXPECT_FALSE(fs::exists(dir / "summary.json.tmp"));
  }
  // A new file fails the same way and leaves nothing.
  EXPECT_THROW(write_file_atomic((dir / "history.csv").string(), std::string(5000, 'h')), InputError);
  EXPECT_FALSE(fs::exists(dir / "history.csv"));
  EXPECT_FALSE(fs::exists(dir / "history.csv.tmp"));
}

TEST(RunFolder, AFailedWriteToAMissingFolderNamesIt) {
  try {
    write_file_atomic("/nonexistent_dda_dir/summary.json", "x");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dda_dir/summary.json"), std::string::npos) << e.what();
  }
}

TEST(RunFolder, ASecondLockOnTheFolderIsRefused) {
  const fs::path dir = fresh_dir("dda_lock");
  {
    RunFolderLock first(dir.string());
    try {
      RunFolderLock second(dir.string());
      ADD_FAILURE() << "two locks on one folder";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("in use by another run"), std::string::npos) << e.what();
    }
  }
  RunFolderLock again(dir.string());  // released with the first
  fs::remove_all(dir);
}

TEST(RunFolder, APreviousRunsFilesAreRefusedOrRemoved) {
  const fs::path dir = fresh_dir("dda_leftovers");
  EXPECT_TRUE(prepare_fresh_run_folder(dir.string(), false).empty());
  fs::create_directories(dir / "frames");  // empty: not a previous run's
  EXPECT_TRUE(previous_run_files(dir.string()).empty());
  for (const char* name : {"summary.json", "history.csv", "checkpoint.bin", "checkpoint_failed.bin", "run_id", "notes.txt"})
    std::ofstream(dir / name) << "x";
  std::ofstream(dir / "frames" / "frame_000000.json") << "{}";
  const std::vector<std::string> expected = {"checkpoint.bin", "checkpoint_failed.bin", "frames/", "history.csv",
                                             "run_id", "summary.json"};
  EXPECT_EQ(previous_run_files(dir.string()), expected);
  try {
    prepare_fresh_run_folder(dir.string(), false);
    ADD_FAILURE() << "a used folder was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("summary.json"), std::string::npos) << what;
    EXPECT_NE(what.find("--overwrite"), std::string::npos) << what;
  }
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(prepare_fresh_run_folder(dir.string(), true), expected);
  EXPECT_TRUE(previous_run_files(dir.string()).empty());
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));  // not a run's file: kept
  fs::remove_all(dir);
}

TEST(RunFolder, TheHistoryIsOnDiskRowByRow) {
  const fs::path dir = fresh_dir("dda_history");
  const std::string path = (dir / "history.csv").string();
  BiaxialSample a, b;
  a.step = 0;
  b.step = 1;
  {
    HistoryWriter h(path, {a});
    EXPECT_EQ(read(path), history_csv_header() + history_csv_row(a));
    h.append(b);
    EXPECT_EQ(read(path), history_csv_header() + history_csv_row(a) + history_csv_row(b));  // before any close
  }
  HistoryWriter again(path, {a});  // a resume rewrites it from the checkpoint's rows
  EXPECT_EQ(read(path), history_csv_header() + history_csv_row(a));
  EXPECT_EQ(new_run_id().size(), 16u);
  EXPECT_NE(new_run_id(), new_run_id());
  write_run_id(dir.string(), "00000000000000ab");
  EXPECT_EQ(read_run_id(dir.string()), "00000000000000ab");
  fs::remove_all(dir);
}
