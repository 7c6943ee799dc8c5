// SPDX-License-Identifier: MIT
// `dda run SCENE.json --out RUN`: any scene file through the engine into a run folder
// (docs/user_guide/run_folder.md): RUN/scene.json (the scene run), history.csv streamed row by
// row, frames/, summary.json at the end, checkpoint.bin every K steps and --resume from it.
#include "commands.h"

#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <unistd.h>

#include "dda/checkpoint.h"
#include "dda/errors.h"
#include "dda/run_folder.h"
#include "dda/run_output.h"
#include "dda/scene_io.h"
#include "generic_output.h"
#include "options.h"
#include "vtk_output.h"

namespace dda::cli {

namespace {

namespace fs = std::filesystem;
namespace po = boost::program_options;
using Clock = std::chrono::steady_clock;

struct RunOptions {
  std::string scene_file, out;
  long steps = 0;
  double time = 0;
  long frame_every = 0, checkpoint_every = 0;
  bool resume = false, overwrite = false, quiet = false, vtk = false;
};

std::string frame_path(const std::string& out, long step) {
  char name[40];
  std::snprintf(name, sizeof name, "frame_%06ld.json", step);
  return (fs::path(out) / "frames" / name).string();
}

void write_checkpoint(const World& world, const std::string& path) {
  std::ostringstream blob;
  save_checkpoint(world, blob);
  write_file_atomic(path, blob.str());
}

// The rows of an earlier history.csv up to step `upto` (the checkpoint's steps completed), with
// the counts the summary needs; the header must be `header`.
std::string kept_history(const std::string& path, const std::string& header, long upto, RunTally& tally) {
  std::ifstream in(path);
  std::string line, kept = header;
  if (!std::getline(in, line) || line + "\n" != header)
    throw InputError("--resume: " + path + " is missing or is not this scene's history (its header differs)");
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell;
    std::vector<std::string> c;
    while (std::getline(cells, cell, ',')) c.push_back(cell);
    if (c.size() < 8) continue;  // a row cut by a kill
    if (std::stol(c[0]) > upto) break;
    kept += line + "\n";
    ++tally.steps;
    tally.steps_with_cuts += std::stoi(c[3]) > 1;
    tally.unconverged_steps += c[5] == "0";
    tally.friction_unsettled_steps += c[7] == "0";
  }
  return kept;
}

// Appends rows to history.csv as they come, so that a killed run keeps what it did.
class HistoryStream {
 public:
  HistoryStream(const std::string& path, const std::string& start) : path_(path) {
    write_file_atomic(path, start);
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) throw InputError("cannot append to " + path);
  }
  ~HistoryStream() {
    if (fd_ >= 0) ::close(fd_);
  }
  HistoryStream(const HistoryStream&) = delete;
  HistoryStream& operator=(const HistoryStream&) = delete;
  void append(const std::string& row) { write_all(fd_, path_, row); }

 private:
  std::string path_;
  int fd_ = -1;
};

std::string duration_text(double s) {
  char buf[32];
  if (!std::isfinite(s)) return "?";
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  return buf;
}

// `scene`: the scene file as run_command read it (a resume: the folder's scene.json); none when
// the file does not exist, which this then reports.
int run_scene(const RunOptions& o, const std::optional<Scene>& read) {
  const auto t0 = Clock::now();
  RunFolderLock lock(o.out);  // held until the run ends: a second run into OUT is refused
  const std::string checkpoint = (fs::path(o.out) / "checkpoint.bin").string();
  const std::string history = (fs::path(o.out) / "history.csv").string();
  RunTally tally;
  tally.scene_file = o.resume ? (fs::path(o.out) / "scene.json").string() : o.scene_file;
  tally.stop = o.steps > 0 ? "steps " + std::to_string(o.steps) : "time " + std::to_string(o.time) + " s";
  std::optional<World> world;
  std::string start;
  if (o.resume) {
    // The folder's own run only: its scene.json must be the checkpoint's scene.
    std::ifstream in(checkpoint, std::ios::binary);
    if (!in) throw InputError("--resume: " + checkpoint + " does not exist (was the run given --checkpoint-every?)");
    world.emplace(load_checkpoint(in));
    const Scene own = read ? *read : load_scene((fs::path(o.out) / "scene.json").string());  // says it is missing
    if (scene_to_json(own) != scene_to_json(world->scene()))
      throw InputError("--resume: " + checkpoint + " is not the checkpoint of the scene in " + o.out +
                       "/scene.json (another run's?)");
    start = kept_history(history, history_header(reaction_blocks(*world)), world->step_count(), tally);
    // The run goes on: a summary of its earlier end would read as this run's until it ends.
    std::error_code gone;
    if (fs::remove(fs::path(o.out) / "summary.json", gone))
      std::fprintf(stderr, "dda run: removed %s/summary.json of the run's earlier end\n", o.out.c_str());
    if (!o.quiet) std::fprintf(stderr, "dda run: resuming %s at step %ld\n", o.out.c_str(), world->step_count());
  } else {
    const Scene scene = read ? *read : load_scene(o.scene_file);  // the latter says it cannot open it
    world.emplace(scene);  // validates: an InputError names the block or the setting
    for (const std::string& n : prepare_fresh_run_folder(o.out, o.overwrite))
      std::fprintf(stderr, "dda run: --overwrite: removed %s/%s\n", o.out.c_str(), n.c_str());
    write_file_atomic((fs::path(o.out) / "scene.json").string(), scene_to_json(scene));
    start = history_header(reaction_blocks(*world));
  }
  fs::create_directories(fs::path(o.out) / "frames");
  const std::vector<int> reactions = reaction_blocks(*world);
  HistoryStream rows(history, start);
  std::optional<VtkSeries> vtk;
  if (o.vtk) vtk.emplace((fs::path(o.out) / "vtk").string(), o.resume ? world->step_count() : -1);
  auto write_frame = [&] {
    const std::string text = frame_json(*world);
    write_file_atomic(frame_path(o.out, world->step_count()), text);
    if (vtk) vtk->add(frame_vtu(text));
  };
  if (!o.resume) write_frame();

  auto done = [&] { return o.steps > 0 ? world->step_count() >= o.steps : world->time() >= o.time - 1e-12 * o.time; };
  auto last_print = Clock::now();
  const long first_step = world->step_count();
  const double first_time = world->time();
  while (!done()) {
    StepReport r;
    try {
      r = world->step();
    } catch (const SolverError& e) {
      write_checkpoint(*world, (fs::path(o.out) / "checkpoint_failed.bin").string());
      std::fprintf(stderr, "\ndda run: numerical failure at step %ld: %s\n  the last good state is in %s/checkpoint_failed.bin, "
                   "the history up to it in %s; no summary.json is written\n", e.step(), e.what(), o.out.c_str(),
                   history.c_str());
      return 3;
    }
    rows.append(history_row(*world, r, reactions));
    ++tally.steps;
    tally.steps_with_cuts += r.attempts > 1;
    tally.unconverged_steps += !r.converged;
    tally.friction_unsettled_steps += !r.friction_settled;
    const long k = world->step_count();
    if (o.frame_every > 0 && k % o.frame_every == 0) write_frame();
    if (o.checkpoint_every > 0 && k % o.checkpoint_every == 0) write_checkpoint(*world, checkpoint);
    if (!o.quiet && (Clock::now() - last_print > std::chrono::seconds(1) || done())) {
      last_print = Clock::now();
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      const double share = o.steps > 0 ? double(k - first_step) / double(o.steps - first_step)
                                       : (world->time() - first_time) / (o.time - first_time);
      std::fprintf(stderr, "\rdda run: step %ld, t %.6g s, dt %.3g s, %d contacts (%d open), %d iterations, %s left   ",
                   k, world->time(), r.dt, r.contacts, r.open, r.open_close_iterations,
                   duration_text(share > 0 ? elapsed * (1 - share) / share : NAN).c_str());
    }
  }
  if (!o.quiet) std::fprintf(stderr, "\n");
  write_frame();
  if (o.checkpoint_every > 0) write_checkpoint(*world, checkpoint);
  tally.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  write_file_atomic((fs::path(o.out) / "summary.json").string(), summary_json(*world, tally));
  std::printf("dda run: %ld steps, %.6g s simulated, state hash %016llx; wrote %s\n", tally.steps, world->time(),
              static_cast<unsigned long long>(world->state_hash()), o.out.c_str());
  return 0;
}

}  // namespace

int run_command(const std::vector<std::string>& args, const Program&) {
  RunOptions o;
  po::options_description opt(
      "dda run SCENE.json --out RUN (--steps N | --time T) [options]: runs a scene file into a run folder");
  opt.add_options()("help,h", "show this help")("scene", po::value(&o.scene_file), "the scene file (positional)")
      ("out,o", po::value(&o.out), "run folder to write (required)")
      ("steps", po::value(&o.steps), "stop after this many steps in all (N >= 1); default: the scene file's run.steps")
      ("time", po::value(&o.time), "stop once the simulated time reaches T (s, > 0; static mode's time is a pseudo-time); "
       "default: the scene file's run.time")
      ("frame-every", po::value(&o.frame_every),
       "write a frame every K steps (K >= 0; 0: the first and the last only); default: the scene file's "
       "run.frame_every, else 0")
      ("checkpoint-every", po::value(&o.checkpoint_every),
       "write RUN/checkpoint.bin every K steps and at the end (K >= 0; 0: never); default: the scene file's "
       "run.checkpoint_every, else 0")
      ("vtk", po::bool_switch(&o.vtk), "also write each frame as ParaView files: RUN/vtk/blocks_NNNNNN.vtu (the free "
       "blocks), fixed_NNNNNN.vtu (fixed and prescribed blocks), contacts_NNNNNN.vtu, and their .pvd series "
       "(docs/user_guide/run_folder.md); with --resume, the series goes on")
      ("resume", po::bool_switch(&o.resume), "continue the run in RUN from RUN/checkpoint.bin (SCENE is not read)")
      ("overwrite", po::bool_switch(&o.overwrite), "a fresh run into a folder holding a previous run's files removes them first")
      ("quiet,q", po::bool_switch(&o.quiet), "no progress line");
  po::positional_options_description positional;
  positional.add("scene", 1);
  std::optional<Scene> scene;  // read once, here
  try {
    po::variables_map vm;
    if (!parse_options(args, opt, positional, vm)) return 0;  // --help
    if (o.out.empty()) throw InputError("--out RUN is required");
    if (!o.resume && o.scene_file.empty()) throw InputError("no SCENE.json given");
    // What the command line leaves out, the scene file's "run" gives (a resume: the run's own scene).
    const std::string scene_path = o.resume ? (fs::path(o.out) / "scene.json").string() : o.scene_file;
    if (fs::exists(scene_path)) {
      scene = load_scene(scene_path);
      const RunRequest& r = scene->run;
      if (!vm.count("steps") && !vm.count("time")) o.steps = r.steps, o.time = r.time;
      if (!vm.count("frame-every")) o.frame_every = r.frame_every;
      if (!vm.count("checkpoint-every")) o.checkpoint_every = r.checkpoint_every;
      o.vtk = o.vtk || r.vtk;
    }
    if ((o.steps > 0) == (o.time > 0) || o.steps < 0 || !(o.time >= 0) || !std::isfinite(o.time) || o.steps > 1000000000L)
      throw InputError("give exactly one of --steps N (1 to 1e9) and --time T (s, finite, > 0), or put one in the "
                       "scene file's \"run\": {\"steps\": N} or {\"time\": T}");
    if (o.frame_every < 0 || o.checkpoint_every < 0)
      throw InputError("--frame-every and --checkpoint-every must be >= 0");
  } catch (const po::error& e) {
    std::cerr << "dda run: " << e.what() << " (see dda run --help)\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "dda run: " << e.what() << " (see dda run --help)\n";
    return 2;
  }
  try {
    return run_scene(o, scene);
  } catch (const InputError& e) {
    std::cerr << "dda run: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace dda::cli
