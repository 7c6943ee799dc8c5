// The run folder's files: writes that fail say so.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/mount.h>
#include <unistd.h>

#include "dda/errors.h"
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
