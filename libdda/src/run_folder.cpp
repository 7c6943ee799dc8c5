// SPDX-License-Identifier: MIT
#include "dda/run_folder.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/file.h>
#include <unistd.h>

#include "dda/errors.h"
#include "dda/run_output.h"

namespace dda {

namespace fs = std::filesystem;

RunFolderLock::RunFolderLock(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("run folder " + dir + ": cannot create it: " + ec.message());
  const std::string path = (fs::path(dir) / ".lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError("run folder " + dir + ": cannot open its lock " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK)
      throw InputError("run folder " + dir + " is in use by another run (it holds " + path +
                       "); wait for it to end or write to another folder");
    throw InputError("run folder " + dir + ": cannot lock " + path + ": " + std::strerror(e));
  }
}

RunFolderLock::~RunFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

std::vector<std::string> previous_run_files(const std::string& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return found;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool dir_entry = e.is_directory(ec);
    const bool listed = name == "summary.json" || name == "history.csv" || name == "run_id" || name == "ensemble.json" ||
                        name == "scene.json" ||
                        name == "members.csv" ||
                        (name.rfind("checkpoint", 0) == 0 && name.size() > 4 && name.substr(name.size() - 4) == ".bin") ||
                        (name.size() > 4 && name.substr(name.size() - 4) == ".tmp");
    const bool listed_dir = (name == "frames" || name == "members" || name == "vtk") && dir_entry && !fs::is_empty(e.path(), ec);
    if ((listed && !dir_entry) || listed_dir) found.push_back(dir_entry ? name + "/" : name);
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<std::string> prepare_fresh_run_folder(const std::string& dir, bool overwrite, const std::string& overwrite_option) {
  const std::vector<std::string> left = previous_run_files(dir);
  if (!left.empty() && !overwrite) {
    std::string names;
    for (const std::string& n : left) names += (names.empty() ? "" : ", ") + n;
    throw InputError("run folder " + dir + " holds a previous run's files (" + names + "); give " + overwrite_option +
                     " to remove them and start afresh, --resume to continue that run, or another folder");
  }
  for (const std::string& n : left) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / n, ec);
    if (ec) throw InputError("run folder " + dir + ": cannot remove " + n + ": " + ec.message());
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("run folder " + dir + ": cannot create it: " + ec.message());
  return left;
}

std::string new_run_id() {
  std::random_device rd;
  const std::uint64_t id = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(id));
  return text;
}

std::string read_run_id(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "run_id");
  std::string id;
  if (in) in >> id;
  return id;
}

void write_run_id(const std::string& dir, const std::string& id) {
  write_file_atomic((fs::path(dir) / "run_id").string(), id + "\n");
}

HistoryWriter::HistoryWriter(const std::string& path, const std::vector<BiaxialSample>& rows) : path_(path) {
  std::string text = history_csv_header();
  for (const BiaxialSample& s : rows) text += history_csv_row(s);
  write_file_atomic(path, text);
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw InputError("cannot append to " + path + ": " + std::strerror(errno));
}

HistoryWriter::~HistoryWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void HistoryWriter::append(const BiaxialSample& sample) { write_all(fd_, path_, history_csv_row(sample)); }

}  // namespace dda
