// SPDX-License-Identifier: MIT
// `dda biaxial` (and examples/biaxial_sand, the same code): the paper's plane-strain biaxial
// test of a DDA sand model (defaults = the paper): consolidation to 200 kPa, then
// loading-unloading-reloading into the residual state. Writes a run folder (see
// dda/run_output.h): history.csv, frames/, summary.json; or an ensemble of them.
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <vector>

#include "dda/biaxial.h"
#include "dda/checkpoint.h"
#include "dda/ensemble_summary.h"
#include "dda/errors.h"
#include "dda/solver.h"
#include "dda/run_folder.h"
#include "dda/run_output.h"
#include "dda/biaxial_settings.h"
#include "dda/settings_table.h"
#include "commands.h"
#include "options.h"

namespace po = boost::program_options;

extern char** environ;

namespace dda::cli {

namespace {

// The program's name in every message ("dda biaxial", "biaxial_sand").
std::string me = "biaxial";

// A message on stderr, after the program's name.
[[gnu::format(printf, 1, 2)]] void say(const char* format, ...) {
  std::fprintf(stderr, "%s: ", me.c_str());
  va_list args;
  va_start(args, format);
  std::vfprintf(stderr, format, args);
  va_end(args);
}

// The options that make a run an ensemble; a member gets every other option of the command line.
bool ensemble_option(const std::string& a) {
  for (const char* o : {"--ensemble", "--jobs", "--out", "-o", "--perturbation-seed"})
    if (a == o || a.rfind(std::string(o) + "=", 0) == 0) return true;
  return false;
}

// Runs `count` members as child processes (`relaunch` and the member's options: this program
// again), `jobs` at a time: member k with --perturbation-seed first_seed + k into
// OUT/members/member_KKK (its log beside it), then writes OUT/ensemble.json and OUT/members.csv
// from their summaries. `argv`: this run's options, which every member gets but the ensemble's.
// Returns the exit code.
int run_ensemble(const std::vector<std::string>& argv, const std::vector<std::string>& relaunch, const std::string& out,
                 int count, int jobs, std::uint64_t first_seed) {
  namespace fs = std::filesystem;
  if (relaunch.empty()) throw std::logic_error("run_ensemble: no command that starts a member");
  std::vector<std::string> common;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "-q" || a == "--quiet") continue;  // every member is quiet
    if (ensemble_option(a)) {
      if (a.find('=') == std::string::npos) ++i;  // its value is the next word
      continue;
    }
    common.push_back(a);
  }
  fs::create_directories(fs::path(out) / "members");
  struct Member {
    std::string name;
    pid_t pid = 0;
    int status = -1;
  };
  std::vector<Member> members(count);
  const auto t0 = std::chrono::steady_clock::now();
  auto start = [&](int k) {
    char name[32];
    std::snprintf(name, sizeof name, "member_%03d", k);
    members[k].name = name;
    const std::string dir = (fs::path(out) / "members" / name).string();
    std::vector<std::string> args = relaunch;
    args.insert(args.end(), {"-o", dir, "--perturbation-seed", std::to_string(first_seed + k), "-q"});
    args.insert(args.end(), common.begin(), common.end());
    std::vector<char*> cargs;
    for (std::string& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    const std::string log = dir + ".log";
    posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&files, 1, 2);
    if (posix_spawn(&members[k].pid, args[0].c_str(), &files, nullptr, cargs.data(), environ) != 0)
      throw std::runtime_error("cannot start ensemble member " + members[k].name + " (" + args[0] + ")");
    posix_spawn_file_actions_destroy(&files);
  };
  int next = 0, running = 0, done = 0;
  while (done < count) {
    while (running < jobs && next < count) start(next++), ++running;
    int status = 0;
    const pid_t pid = wait(&status);
    if (pid < 0) throw std::runtime_error("ensemble: lost track of the member processes");
    for (Member& m : members)
      if (m.pid == pid) m.status = status;
    --running;
    ++done;
    std::fprintf(stderr, "\r  ensemble: %d of %d members done, %.0f s elapsed   ", done, count,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::fprintf(stderr, "\n");
  std::vector<std::string> names, texts;
  std::vector<FailedMember> failed;
  for (const Member& m : members) {
    const fs::path summary = fs::path(out) / "members" / m.name / "summary.json";
    std::ifstream in(summary);
    if (!(WIFEXITED(m.status) && WEXITSTATUS(m.status) == 0) || !in) {
      const std::string why = WIFEXITED(m.status) ? "exit code " + std::to_string(WEXITSTATUS(m.status)) : "killed";
      failed.push_back({m.name, why + ", see members/" + m.name + ".log"});
      say("ensemble member %s failed (%s)\n", m.name.c_str(), failed.back().reason.c_str());
      continue;
    }
    std::stringstream text;
    text << in.rdbuf();
    names.push_back(m.name);
    texts.push_back(text.str());
  }
  const std::string table = ensemble_json(names, texts, failed);
  write_file_atomic((fs::path(out) / "ensemble.json").string(), table);
  write_file_atomic((fs::path(out) / "members.csv").string(), ensemble_members_csv(names, texts));
  const nlohmann::json j = nlohmann::json::parse(table);
  std::printf("ensemble of %zu members (%zu failed) in %.1f s\n", names.size(), failed.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::printf("%-48s %9s %10s %9s %21s %7s\n", "quantity", "paper", "mean", "std", "95 % of members", "inside");
  auto num = [](const nlohmann::json& x) { return x.is_number() ? x.get<double>() : NAN; };
  for (const auto& row : j["vs_paper"])
    std::printf("%-48s %9.4g %10.4g %9.3g [%9.4g, %9.4g] %7s\n", row["quantity"].get<std::string>().c_str(),
                num(row["paper"]), num(row["mean"]), num(row["std"]), num(row["interval_95"][0]), num(row["interval_95"][1]),
                row["paper_inside_interval"].is_boolean() ? (row["paper_inside_interval"].get<bool>() ? "yes" : "no") : "n/a");
  return failed.empty() ? 0 : 4;
}

}  // namespace

int biaxial_command(const std::vector<std::string>& argv, const Program& program) {
  me = program.name;
  BiaxialConfig c;
  std::string out = "runs/biaxial_sand", protocol_file;
  int frame_every = 250, checkpoint_every = 0;
  bool resume = false, overwrite = false;
  bool fill_2mm = false, rigid = false, quiet = false, circles_layout = false;
  RandomSpecimenSpec random;
  random.count = 0;
  double target_porosity = 0.2;
  double perturbation_size = 0;
  int ensemble = 0, jobs = 1;
  int plateau_steps = kCompactionPlateauSteps;
  po::options_description opt(me + ": DDA biaxial test of a sand model (paper defaults)");
  opt.add_options()("help,h", "show this help")
      ("out,o", po::value(&out)->default_value(out), "run folder to write")
      ("diameter", po::value(&c.layout.diameter)->default_value(c.layout.diameter), ("particle circumscribed diameter d" + help_suffix("layout", "diameter", biaxial_settings_table())).c_str())
      ("order", po::value(&c.layout.order)->default_value(c.layout.order), ("polygon order (vertices per particle)" + help_suffix("layout", "order", biaxial_settings_table())).c_str())
      ("rows", po::value(&c.layout.rows)->default_value(c.layout.rows), ("rows of particles" + help_suffix("layout", "rows", biaxial_settings_table())).c_str())
      ("long-row", po::value(&c.layout.long_row)->default_value(c.layout.long_row), ("particles in the bottom row (next rows alternate with one fewer)" + help_suffix("layout", "long_row", biaxial_settings_table())).c_str())
      ("circles-layout", po::bool_switch(&circles_layout),
       "the layout at spacing d and pitch d sin 60 (the circumscribed circles touch, the polygons do not; 34 of 146 "
       "contacts stay open after consolidation) instead of the default closed lattice (docs/specimen.md)")
      ("fill-paper-box-2mm", po::bool_switch(&fill_2mm), "the d = 2 mm reading: fill the paper's 0.100 x 0.193 m box (about 5,500 particles)")
      ("random", po::value(&random.count)->default_value(0), ("N > 0: a random polydisperse specimen of N particles instead of the paper's layout" +
       help_suffix("random_specimen", "count", biaxial_settings_table())).c_str())
      ("random-width", po::value(&random.width)->default_value(random.width), ("random: width of the loose packing's box" + help_suffix("random_specimen", "width", biaxial_settings_table())).c_str())
      ("d-min", po::value(&random.d_min)->default_value(random.d_min), ("random: smallest circumscribed diameter" + help_suffix("random_specimen", "d_min", biaxial_settings_table())).c_str())
      ("d-max", po::value(&random.d_max)->default_value(random.d_max), ("random: largest circumscribed diameter" + help_suffix("random_specimen", "d_max", biaxial_settings_table())).c_str())
      ("seed", po::value(&random.seed)->default_value(random.seed), "random: seed of the specimen")
      ("target-porosity", po::value(&target_porosity)->default_value(target_porosity), "random: box porosity at which frictionless compaction stops (0: none; it runs to equilibrium)")
      ("compaction-plateau-steps", po::value(&plateau_steps)->default_value(plateau_steps),
       "random: the compaction also stops when the box porosity fell by less than 2e-4 over this many steps (0: no such stop)")
      ("youngs-modulus", po::value(&c.particle.youngs_modulus)->default_value(c.particle.youngs_modulus), "particle E (Pa)")
      ("poisson", po::value(&c.particle.poisson_ratio)->default_value(c.particle.poisson_ratio), "particle Poisson's ratio")
      ("particle-friction", po::value(&c.particle_friction_deg)->default_value(c.particle_friction_deg), ("inter-particle friction angle" + help_suffix("biaxial", "particle_friction_deg", biaxial_settings_table())).c_str())
      ("plate-friction", po::value(&c.plate_friction_deg)->default_value(c.plate_friction_deg), ("particle-plate friction angle" + help_suffix("biaxial", "plate_friction_deg", biaxial_settings_table())).c_str())
      ("sigma3", po::value(&c.sigma3)->default_value(c.sigma3), ("lateral stress" + help_suffix("biaxial", "sigma3", biaxial_settings_table())).c_str())
      ("consolidation", po::value(&c.consolidation_stress)->default_value(c.consolidation_stress), ("isotropic consolidation stress" + help_suffix("biaxial", "consolidation_stress", biaxial_settings_table())).c_str())
      ("consolidation-max-steps", po::value(&c.consolidation_max_steps)->default_value(c.consolidation_max_steps),
       ("consolidation gives up (exit 3) past this many steps" + help_suffix("biaxial", "consolidation_max_steps", biaxial_settings_table())).c_str())
      ("consolidation-velocity-ratio", po::value(&c.consolidation_velocity_ratio)->default_value(c.consolidation_velocity_ratio),
       "0: consolidate in static mode (the paper); in (0, 1]: a damped dynamic consolidation carrying this fraction of the velocity between steps")
      ("plate-density", po::value(&c.plate_density)->default_value(c.plate_density),
       ("plate density (0: the particles'); heavier plates let sigma3 drift in static mode" + help_suffix("biaxial", "plate_density", biaxial_settings_table())).c_str())
      ("strain-per-step", po::value(&c.strain_per_step)->default_value(c.strain_per_step), ("axial strain increment per step" + help_suffix("biaxial", "strain_per_step", biaxial_settings_table())).c_str())
      ("loading-velocity-ratio", po::value(&c.loading_velocity_ratio)->default_value(c.loading_velocity_ratio),
       "0: the protocol in static mode (the paper), whose inertia term is a drag on every grain; in (0, 1]: "
       "in dynamic mode carrying this fraction of the velocity between steps. Given with --resume, it applies from there on")
      ("penetration-target", po::value(&c.settings.penetration_target)->default_value(c.settings.penetration_target), ("g3 of the adaptive penalty" + help_suffix("settings", "penetration_target")).c_str())
      ("penalty-factor", po::value(&c.settings.penalty_factor)->default_value(c.settings.penalty_factor), ("initial penalty / E_max" + help_suffix("settings", "penalty_factor")).c_str())
      ("max-displacement-ratio", po::value(&c.settings.max_displacement_ratio)->default_value(c.settings.max_displacement_ratio), ("g2, target largest vertex move per step / w0" + help_suffix("settings", "max_displacement_ratio")).c_str())
      ("time-step", po::value(&c.settings.max_time_step)->default_value(c.settings.max_time_step),
       (std::string("the first and largest time step (s; the smallest is a hundredth of it). The default is the paper's, for its 20 mm "
       "grains; grains of 1.5-2.5 mm need 1e-4 (docs/d2mm.md). A random specimen's compaction runs at 10x" +
       help_suffix("settings", "max_time_step"))).c_str())
      ("time-step-hold", po::value(&c.settings.time_step_hold_iterations)->default_value(c.settings.time_step_hold_iterations),
       (std::string("Settings::time_step_hold_iterations: N > 0 holds dt (no growth) after a step that needed more than N "
       "open-close iterations or was cut; 0: off ([N]'s x 1.3 growth). Given with --resume, it applies from there on" +
       help_suffix("settings", "time_step_hold_iterations"))).c_str())
      ("prediction-iterations", po::value(&c.settings.prediction_iterations)->default_value(c.settings.prediction_iterations),
       (std::string("Settings::prediction_iterations: conjugate-gradient iterations of the state prediction before each step's "
       "factorisation (CHOLMOD path, 1,000 unknowns and up); 0: off. Given with --resume, it applies from there on" +
       help_suffix("settings", "prediction_iterations"))).c_str())
      ("friction-settle-limit", po::value(&c.settings.friction_settle_limit)->default_value(c.settings.friction_settle_limit),
       (std::string("Settings::friction_settle_limit: once no contact changes state, up to this many re-solves (same factor) "
       "with the last solve's friction, until it settles; 0: the friction lags one iterate. Given with --resume, it applies from there on" +
       help_suffix("settings", "friction_settle_limit"))).c_str())
      ("friction-settle-tolerance", po::value(&c.settings.friction_settle_tolerance)->default_value(c.settings.friction_settle_tolerance),
       (std::string("Settings::friction_settle_tolerance: settled when no sliding contact's normal force changed by more "
       "than this times the largest normal force" + help_suffix("settings", "friction_settle_tolerance"))).c_str())
      ("threads", po::value(&c.settings.threads)->default_value(c.settings.threads),
       (std::string("Settings::threads: threads a step keeps busy, the calling one included (the supernodal factorisation of dense packings of thousands of grains; "
       "1 to 64); the results do not depend on it. Given with --resume, it applies from there on" +
       help_suffix("settings", "threads"))).c_str())
      ("rigid", po::bool_switch(&rigid),
       "rigid particles (3 unknowns) instead of deformable (6). Given with --resume, the checkpoint's particles are "
       "made rigid from there on (their stress kept, no longer updated)")
      ("protocol", po::value(&protocol_file), "protocol JSON file: {\"segments\": [{\"load_to_strain\": 0.006}, {\"unload_to_deviator\": 20000}, ...]}")
      ("frame-every", po::value(&frame_every)->default_value(frame_every), "write a frame every N steps (0: only the key frames; N >= 0)")
      ("checkpoint-every", po::value(&checkpoint_every)->default_value(0), "write OUT/checkpoint.bin every N steps (N >= 0); 0: never (history.csv is written row by row anyway)")
      ("resume", po::bool_switch(&resume), "continue the run in OUT from OUT/checkpoint.bin (the other options are taken from it; "
       "refused when the checkpoint is another folder's run)")
      ("overwrite", po::bool_switch(&overwrite), "a fresh run into a folder holding a previous run's files (summary.json, "
       "history.csv, frames/, vtk/, checkpoint*.bin, run_id; an ensemble's members/) removes them first; without it the run is refused")
      ("quiet,q", po::bool_switch(&quiet), "no progress line")
      ("perturbation", po::value(&perturbation_size)->default_value(0),
       "move every grain by up to this much (m, in [0, 1e-3]; uniform in x and y) and turn it by up to this / (d / 2) "
       "(rad, d: --diameter), seeded by --perturbation-seed: one member of an ensemble")
      ("perturbation-seed", po::value(&c.perturbation.seed)->default_value(1), "seed of --perturbation (an ensemble: of its first member)")
      ("ensemble", po::value(&ensemble)->default_value(0),
       "N > 0: run N copies of this test, member k with --perturbation-seed SEED + k, into OUT/members/, and write "
       "OUT/ensemble.json (every summary figure's mean, std, min, max, 95 % interval) and OUT/members.csv")
      ("jobs", po::value(&jobs)->default_value(static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
       "ensemble: members run at once (processes)");
  po::variables_map vm;
  try {
    if (!parse_options(argv, opt, po::positional_options_description(), vm)) return 0;
  } catch (const std::exception& e) {
    std::cerr << me << ": " << e.what() << "\n" << opt << "\n";
    return 2;
  }
  c.settings.time_step = c.settings.max_time_step;
  // Every engine setting and random-specimen input against the settings table, before any
  // work: a bad value is a usage error (exit code 2) naming the option's setting and range.
  try {
    validate_settings(c.settings);
    validate_biaxial_config(c);
    if (fill_2mm && (!vm["diameter"].defaulted() || !vm["rows"].defaulted() || !vm["long-row"].defaulted() ||
                     random.count > 0))
      throw InputError("--fill-paper-box-2mm sets the diameter (2 mm), the rows and their length: --diameter, --rows, "
                       "--long-row and --random do not go with it");
    if (fill_2mm) validate_layout_sizes(layout_filling(0.100, 0.193, 0.002, c.layout.order));
    else if (random.count == 0) validate_layout_sizes(c.layout);
    if (random.count > 0) {
      random.order = c.layout.order;
      validate_random_specimen(random);
    }
    if (frame_every < 0 || checkpoint_every < 0)
      throw InputError("--frame-every and --checkpoint-every must be >= 0 (0: only the key frames / no checkpoints), got " +
                       std::to_string(frame_every) + " and " + std::to_string(checkpoint_every));
  } catch (const InputError& e) {
    std::cerr << me << ": " << e.what() << "\n";
    return 2;
  }
  if (ensemble < 0 || jobs < 1) {
    std::cerr << me << ": --ensemble must be >= 0 and --jobs >= 1\n";
    return 2;
  }
  if (ensemble > 0 && resume) {
    std::cerr << me << ": --ensemble runs new members; resume a member with -o OUT/members/member_KKK --resume\n";
    return 2;
  }
  if (ensemble > 0) {
    if (!(perturbation_size > 0)) {
      std::cerr << me << ": --ensemble needs --perturbation SIZE > 0 (m): unperturbed members would all be the same run\n";
      return 2;
    }
    try {
      // The ensemble's folder is one run's too: locked, and a previous ensemble's files refused or removed.
      RunFolderLock lock(out);
      for (const std::string& n : prepare_fresh_run_folder(out, overwrite))
        say("--overwrite: removed %s/%s\n", out.c_str(), n.c_str());
      return run_ensemble(argv, program.relaunch, out, ensemble, jobs, c.perturbation.seed);
    } catch (const std::exception& e) {
      say("%s\n", e.what());
      return 1;
    }
  }
  try {
    namespace fs = std::filesystem;
    RunFolderLock lock(out);  // held until the process ends: a second run into OUT is refused
    if (!resume)
      for (const std::string& n : prepare_fresh_run_folder(out, overwrite))
        say("--overwrite: removed %s/%s\n", out.c_str(), n.c_str());
    std::string run_id;
    const std::string checkpoint_path = (fs::path(out) / "checkpoint.bin").string();
    std::unique_ptr<BiaxialTest> owned;
    // What the example tracks besides the test (kept in the checkpoint's extra text).
    double peak_q = -1e300, elastic_at_peak = 0, elastic_at_start = 0;
    int consolidation_steps = 0;
    if (resume) {
      std::ifstream in(checkpoint_path, std::ios::binary);
      if (!in) throw InputError("--resume: no checkpoint at " + checkpoint_path);
      std::string extra;
      owned = std::make_unique<BiaxialTest>(BiaxialTest::load_checkpoint(in, &extra));
      std::istringstream ex(extra);
      ex >> peak_q >> elastic_at_peak >> elastic_at_start >> consolidation_steps >> run_id;
      // The checkpoint must be this folder's run: one copied from another folder would mix two
      // runs' histories and frames.
      const std::string folder_id = read_run_id(out);
      if (run_id.empty() && folder_id.empty()) {
        // A folder of a run from before run ids: neither side names a run, so nothing to compare.
        say("note: %s and its checkpoint carry no run id (written before run ids); "
                             "resuming it as this folder's run\n", out.c_str());
        run_id = new_run_id();
        write_run_id(out, run_id);
      } else if (run_id.empty() || folder_id != run_id)
        throw InputError("--resume: " + checkpoint_path + " is " +
                         (run_id.empty() ? std::string("a checkpoint without a run id (not written by this program's run into a folder)")
                                         : "run " + run_id + "'s checkpoint") +
                         ", but " + out + "/run_id " + (folder_id.empty() ? std::string("is missing") : "names run " + folder_id) +
                         ": it is not this folder's run; resume it in its own folder, start a fresh run here, or (to branch "
                         "a run from it on purpose) copy its folder's run_id file along with it");
      say("resuming %s at step %ld\n", out.c_str(), owned->world().step_count());
      // The run goes on: a summary of an earlier end would read as this run's until it ends.
      std::error_code gone;
      if (fs::remove(fs::path(out) / "summary.json", gone))
        say("removed %s/summary.json of the run's earlier end\n", out.c_str());
      if (!vm["time-step-hold"].defaulted()) owned->set_time_step_hold(c.settings.time_step_hold_iterations);
      if (!vm["prediction-iterations"].defaulted()) owned->set_prediction_iterations(c.settings.prediction_iterations);
      if (!vm["friction-settle-limit"].defaulted() || !vm["friction-settle-tolerance"].defaulted())
        owned->set_friction_settling(c.settings.friction_settle_limit, c.settings.friction_settle_tolerance);
      if (!vm["threads"].defaulted()) owned->set_threads(c.settings.threads);
      if (!vm["loading-velocity-ratio"].defaulted()) owned->set_loading_velocity_ratio(c.loading_velocity_ratio);
      if (rigid) owned->set_particle_model(BlockModel::Rigid);
      if (checkpoint_every == 0)
        say("note: no --checkpoint-every given, so this resumed run writes no checkpoint "
                             "until it ends (the option is not kept in the checkpoint)\n");
    } else {
      if (fill_2mm) c.layout = layout_filling(0.100, 0.193, 0.002, c.layout.order);
      c.layout.closed_lattice = !circles_layout;
      if (rigid) c.particle_model = BlockModel::Rigid;
      if (!protocol_file.empty()) c.protocol = load_protocol(protocol_file);
      c.perturbation.position = perturbation_size;
      c.perturbation.rotation_rad = perturbation_size / (c.layout.diameter / 2);
      if (random.count > 0) {
        random.order = c.layout.order;
        const Specimen loose = random_specimen(random);
        char goal[64];
        if (target_porosity > 0) std::snprintf(goal, sizeof goal, "porosity %.3f", target_porosity);
        else std::snprintf(goal, sizeof goal, "equilibrium");
        say("random specimen, %d particles, loose box %.4f x %.4f m; compacting without friction to %s\n",
                     loose.count(), loose.width, loose.height, goal);
        CompactionResult compacted;
        try {
          const auto t_compact = std::chrono::steady_clock::now();
          double shown = 0;
          compacted = compact_specimen(loose, c, target_porosity, 0, [&](const BiaxialSample& s) {
            const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_compact).count();
            if (quiet || t - shown < 2) return;
            shown = t;
            std::fprintf(stderr, "\r  compaction step %6ld  porosity %.4f (to %s)  sigma1 %7.1f  sigma3 %7.1f kPa  %6.1f s   ",
                         s.step, s.porosity, goal, s.sigma1 / 1e3, s.sigma3 / 1e3, t);
          }, plateau_steps);
          if (!quiet && shown > 0) std::fprintf(stderr, "\n");
        } catch (const SolverError& e) {
          // No test exists yet, so there is no state to save: say so, not "the last good state".
          std::fputc('\n', stderr), say("numerical failure while preparing the random specimen: %s\n  nothing was written to %s\n",
                       e.what(), out.c_str());
          return 3;
        }
        say("compacted in %d steps to porosity %.4f (stopped by: %s%s), box %.4f x %.4f m\n",
                     compacted.steps, compacted.porosity, compacted.stop_reason.c_str(),
                     compacted.reached_target || target_porosity == 0 ? "" : "; target NOT reached", compacted.specimen.width, compacted.specimen.height);
        const CellPorosity& cells = compacted.cells;
        say("porosity %.3f-%.3f in %d x %d cells of %.1f x %.1f mm\n", cells.min(), cells.max(),
                     cells.nx, cells.ny, 1e3 * compacted.specimen.width / cells.nx, 1e3 * compacted.specimen.height / cells.ny);
        if (cells.max() - cells.min() > kUnevenCompaction)
          say("warning: the compacted specimen is uneven (cells differ by more than %.2f in porosity); "
                               "the test will start from dense and loose parts\n", kUnevenCompaction);
        c.specimen = compacted.specimen;
      }
      owned = std::make_unique<BiaxialTest>(c);
      run_id = new_run_id();
      write_run_id(out, run_id);
    }
    fs::create_directories(fs::path(out) / "frames");
    BiaxialTest& test = *owned;
    c = test.config();
    say("%d particles, writing %s\n", test.particles(), out.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    // Row by row, so a killed run keeps what it did; on --resume from the checkpoint's history.
    HistoryWriter history((fs::path(out) / "history.csv").string(), test.history());
    double last_print = -1, shear_start = -1;  // (s of elapsed())
    double travel = 0, last_eps1 = 0;           // axial strain travelled by this process's shearing (-)
    const double final_strain = c.protocol.back().target;
    auto write_frame = [&](const BiaxialSample& s) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%06ld.json", s.step);
      write_file_atomic((fs::path(out) / "frames" / name).string(), frame_json(test, s));
    };
    // The frames at the first and the largest peak (PeakTracker), kept in memory while they may
    // still be superseded and written at each checkpoint and at the end; a superseded one that
    // is no periodic frame is removed.
    PeakTracker peaks;
    for (const BiaxialSample& s : test.history()) peaks.add(s);
    struct PeakFrame {
      long step = -1, written = -1;
      std::string text;
    } first_frame, largest_frame;
    auto frame_path = [&](long step) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%06ld.json", step);
      return fs::path(out) / "frames" / name;
    };
    auto flush_peak_frames = [&]() {
      for (PeakFrame* f : {&first_frame, &largest_frame}) {
        if (f->step < 0 || f->written == f->step) continue;
        const bool periodic = [&](long k) { return frame_every > 0 && k % frame_every == 0; }(f->written);
        const bool other = f->written == first_frame.step || f->written == largest_frame.step;
        if (f->written >= 0 && !periodic && !other) fs::remove(frame_path(f->written));
        write_file_atomic(frame_path(f->step).string(), f->text);
        f->written = f->step;
      }
    };
    auto write_checkpoint = [&](const std::string& path) {
      flush_peak_frames();
      std::ostringstream blob, extra;
      extra.precision(17);
      extra << peak_q << " " << elastic_at_peak << " " << elastic_at_start << " " << consolidation_steps << " " << run_id;
      test.save_checkpoint(blob, extra.str());
      // history.csv is already on disk up to this step; a resume rewrites it from the checkpoint.
      write_file_atomic(path, blob.str());
    };
    auto observe = [&](const BiaxialSample& s) {
      history.append(s);
      if (frame_every > 0 && s.step % frame_every == 0) write_frame(s);
      if (const int found = peaks.add(s); found & (PeakTracker::kFirstPeak | PeakTracker::kLargestPeak)) {
        const std::string text = frame_json(test, s);
        if (found & PeakTracker::kFirstPeak) first_frame.step = s.step, first_frame.text = text;
        if (found & PeakTracker::kLargestPeak) largest_frame.step = s.step, largest_frame.text = text;
      }
      if (s.segment >= 0 && s.q > peak_q) {
        peak_q = s.q;
        elastic_at_peak = mean_particle_axial_strain(test);
      }
      if (checkpoint_every > 0 && (s.step + 1) % checkpoint_every == 0) write_checkpoint(checkpoint_path);
      if (s.segment >= 0) {
        if (shear_start < 0) shear_start = elapsed();
        else travel += std::abs(s.eps1 - last_eps1);
        last_eps1 = s.eps1;
      }
      if (!quiet && elapsed() - last_print > 2) {
        last_print = elapsed();
        if (s.segment < 0) {
          // No time to go: consolidation ends on a criterion, not at a known step.
          std::fprintf(stderr, "\r  step %7ld  consolidating  sigma1 %7.1f  sigma3 %7.1f kPa  porosity %.4f  %6.1f s elapsed   ",
                       s.step, s.sigma1 / 1e3, s.sigma3 / 1e3, s.porosity, elapsed());
        } else {
          // Time left: the strain from here to the protocol's last target (the unloading loops
          // still to come not counted) at this process's pace of shearing, so a resumed run
          // is timed by its own steps.
          char left[48] = "";
          if (travel > 0) {
            const double pace = (elapsed() - shear_start) / travel;  // s per unit strain
            std::snprintf(left, sizeof left, ", about %5.0f s left", pace * std::max(0.0, final_strain - s.eps1));
          }
          std::fprintf(stderr, "\r  step %7ld  shearing       eps1 %6.3f %%  q %9.1f kPa  %6.1f s elapsed%s   ", s.step,
                       100 * s.eps1, s.q / 1e3, elapsed(), left);
        }
      }
    };
    // A first checkpoint before any step, so that a run killed at any moment after it
    // started has a folder that resumes.
    if (checkpoint_every > 0 && !resume) write_checkpoint(checkpoint_path);
    try {
      if (!test.consolidated()) {
        consolidation_steps = test.consolidate(observe);
        write_frame(test.history().back());
        elastic_at_start = mean_particle_axial_strain(test);
      }
      test.run_protocol(observe);
    } catch (const SolverError&) {
      // The world is at the last good state: save it and what came before, then report.
      write_checkpoint((fs::path(out) / "checkpoint_failed.bin").string());
      throw;
    }
    write_frame(test.history().back());
    flush_peak_frames();
    const double wall = elapsed();
    if (!quiet) std::fprintf(stderr, "\n");

    const BiaxialConfig& run = test.config();  // the checkpoint's on --resume, not the defaults in c
    // Rigid grains (built so, or made so on a resume) have no elastic strain to read: their stress
    // is zero or frozen at the switch. null in summary.json, n/a in the table.
    const bool rigid = test.config().particle_model == BlockModel::Rigid;
    BiaxialSummary s = summarize(test.history(), run.sigma3, rigid ? NAN : elastic_at_peak - elastic_at_start);
    const std::string text = summary_json(test, s, RunRecord{consolidation_steps, wall});
    write_file_atomic((fs::path(out) / "summary.json").string(), text);
    // Every warning the summary holds (the test's, the figures', the grains' strain).
    const nlohmann::json written = nlohmann::json::parse(text);  // kept: a range-for over a temporary's member dangles
    for (const auto& w : written["warnings"]) say("warning: %s\n", w.get<std::string>().c_str());
    std::printf("%-48s %12s %12s\n", "quantity", "paper", "this model");
    for (const PaperRow& row : paper_comparison(s)) {
      // NaN: not defined for this run (the elastic strain of rigid grains)
      char model[32] = "n/a";
      if (!std::isnan(row.model)) std::snprintf(model, sizeof model, "%12.4g", row.model);
      std::printf("%-48s %12.4g %12s\n", row.quantity.c_str(), row.paper, model);
    }
    if (const auto& p = test.consolidated_packing())
      std::printf("consolidated: %d contacts (%d open, %d sliding, %d locked), coordination %.3f (interior %.3f), "
                  "lattice bonds closed %d of %d, box porosity %.4f (the lattice's own %.4f)\n",
                  p->contacts, p->open, p->sliding, p->locked, p->coordination_all, p->coordination_interior,
                  p->lattice_bonds_closed, p->lattice_bonds, p->box_porosity, p->lattice_porosity);
    if (s.first_collapse_step >= 0)
      std::printf("first peak q %.1f kPa at eps1 %.3f %%, first collapse at eps1 %.3f %% (%d collapses)\n", s.first_peak.q / 1e3,
                  100 * s.first_peak.eps1, 100 * s.first_collapse_eps1, s.collapses);
    std::printf("sigma3 servo: largest deviation %.2f %%, rms %.3f %% over the shear steps\n", 100 * s.sigma3_largest_deviation,
                100 * s.sigma3_rms_deviation);
    std::printf("peak q %.1f kPa at eps1 %.3f %%; residual q %.1f kPa; %ld steps (%ld with step cuts, %ld unconverged) "
                "covering %.6g s in %.1f s\n",
                s.peak_q / 1e3, 100 * s.peak_eps1, s.residual_q / 1e3, s.steps, s.cut_steps, s.unconverged_steps,
                test.world().time(), wall);
    if (c.settings.friction_settle_limit > 0)
      std::printf("friction settling: %ld re-solves, %ld steps not settled within %d\n", s.friction_solves,
                  s.friction_unsettled_steps, c.settings.friction_settle_limit);
    for (size_t k = 0; k < s.loops.size(); ++k)
      std::printf("loop %zu: unload from eps1 %.3f %%, recovered %.4f %%, area %.1f Pa\n", k + 1,
                  100 * s.loops[k].unload_start_strain, 100 * s.loops[k].recovered_strain, s.loops[k].area);
  } catch (const SolverError& e) {
    std::fputc('\n', stderr), say("numerical failure at step %ld: %s\n  the last good state is in %s/checkpoint_failed.bin, the history up to it in %s/history.csv\n",
                 e.step(), e.what(), out.c_str(), out.c_str());
    return 3;
  } catch (const InputError& e) {
    say("%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fputc('\n', stderr), say("%s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace dda::cli
