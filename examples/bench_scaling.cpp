// SPDX-License-Identifier: MIT
// Scaling benchmark (not a test): the biaxial scene at several particle counts, a few steps
// each, timed per pipeline stage. Prints per size the median wall time per step, the median of
// every stage of StepReport::times, open-close iterations per step, unknowns, contacts, the
// peak memory so far, and at the end the fitted growth exponent of the step cost in N
// (least squares of log t against log N over the sizes from 500 up).
//
// Named scenes (--scenes): the small and mid-size scenes, static grids of 26 to 6,401 square
// blocks and the paper's 4-plate box in dynamic mode, timed the same way (kNamedScenes).
//
// Sizes: N = 50 is the paper's specimen (d = 20 mm, rows 5/4); other sizes fill the paper's
// 0.100 x 0.193 m box (layout_filling) with the diameter whose particle count is closest to
// the request (5,500 -> d = 2 mm, 5,495 particles).
//
// Search distance: by default the biaxial scene's, d0 = min(0.5 d, Shi's 2.5 g2 w0). Shi's
// default alone scales with the box (w0), not with the grains: 2.4 mm in the paper's box, more
// than the 2 mm grains, so the candidate contacts (and the matrix pattern) reach second
// neighbours (5,500 particles: 32,765 candidates instead of 16,536, factorisation 4.1e9 flops
// instead of 1.3e9; 20,000: 7.5e10 instead of 9.7e9, 150 s a step). --shi-search measures that.
//
// Steps: the scene is consolidated for --warmup steps (plate loads set the way
// BiaxialTest::consolidate sets them), then --steps steps are timed, either more consolidation
// steps (default) or, with --load, displacement-controlled loading steps of the top plate at
// --strain-per-step (the way BiaxialTest::run_protocol drives them) from the state reached.
// With --consolidate the specimen is first consolidated to equilibrium under 200 kPa
// (BiaxialTest::consolidate, progress on stderr), so that loading steps are timed on the state
// a real test shears; --cache DIR keeps that state as a checkpoint (named by N and a hash of
// the scene) and reuses it on the next run.
//
//   build/examples/bench_scaling                      # default: 50, 500, 5500, 20000
//   build/examples/bench_scaling --scenes small --json small.json   # the grids and the paper's box
//   build/examples/bench_scaling --sizes 500,5500 --steps 10 --load --json out.json
//   build/examples/bench_scaling --sizes 5500 --load --consolidate --cache runs/bench_cache
//   build/examples/bench_scaling --sizes 5500 --load --consolidate --consolidation-velocity-ratio 0.9
//       --cache runs/bench_cache      (the d = 2 mm specimen consolidated, damped dynamic)
//   build/examples/bench_scaling --load --from-checkpoint runs/d2mm/checkpoint.bin --steps 9
//                                     (loading steps from a biaxial_sand run's checkpoint)
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dda/biaxial.h"
#include "dda/errors.h"
#include "dda/solver.h"
#include "dda/run_output.h"
#include "dda/scene_io.h"
#include "bench_prepare.h"
#include "bench_table.h"
#include "dda/verification_scenes.h"

namespace po = boost::program_options;
using namespace dda;
using dda::bench::median;
using namespace dda::bench;

namespace {

using Clock = std::chrono::steady_clock;

// Largest circumscribed diameter of the test's particles (m): twice the farthest vertex from
// the centroid.
double largest_circumscribed_diameter(const BiaxialTest& test) {
  const Blocks& b = test.world().blocks();
  double d = 0;
  for (int i = 0; i < test.particles(); ++i)
    for (int k = 0; k < b.vertex_count(i); ++k) d = std::max(d, 2 * (b.vertex(i, k) - b.centroid[i]).norm());
  return d;
}

// log-log least squares slope of y over x.
double fit_exponent(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  if (n < 2) return NAN;
  double mx = 0, my = 0;
  for (size_t k = 0; k < n; ++k) {
    mx += std::log(x[k]);
    my += std::log(y[k]);
  }
  mx /= n;
  my /= n;
  double sxy = 0, sxx = 0;
  for (size_t k = 0; k < n; ++k) {
    sxy += (std::log(x[k]) - mx) * (std::log(y[k]) - my);
    sxx += (std::log(x[k]) - mx) * (std::log(x[k]) - mx);
  }
  return sxx > 0 ? sxy / sxx : NAN;
}

constexpr int kLargestSize = 1000000;  // particles; beyond it one size would not fit in memory



// The named scenes of --scenes: the static grids of deformable square blocks on a fixed base
// (scenes::square_grid, side x side + 1 blocks) and the paper's 4-plate box (its 50 eleven-gons,
// dynamic, dt 1e-4 s, stepped under the consolidation's plate loads), with the timed steps
// each takes unless --steps says.
struct NamedScene {
  const char* name;
  int side;  // grid side (0: the paper's box)
  int steps;
};
constexpr NamedScene kNamedScenes[] = {{"paper_box", 0, 2000}, {"grid26", 5, 400}, {"grid101", 10, 100},
                                       {"grid145", 12, 60},    {"grid226", 15, 40}, {"grid401", 20, 30},
                                       {"grid1601", 40, 10},   {"grid6401", 80, 5}};

// "grid26,paper_box" -> those scenes; "small" -> all of them; throws std::invalid_argument on
// an unknown name.
std::vector<NamedScene> parse_scenes(const std::string& s) {
  std::vector<NamedScene> out;
  for (const std::string& item : split_list(s)) {
    if (item == "small") {
      out.insert(out.end(), std::begin(kNamedScenes), std::end(kNamedScenes));
      continue;
    }
    const auto* it = std::find_if(std::begin(kNamedScenes), std::end(kNamedScenes),
                                  [&](const NamedScene& n) { return item == n.name; });
    if (it == std::end(kNamedScenes)) throw std::invalid_argument(item);
    out.push_back(*it);
  }
  return out;
}

// Times `steps` steps of a named scene after `warmup` untimed ones (threads > 0: Settings::
// threads); a grid's result carries each row's settlement over all its steps.
SizeResult time_named_scene(const NamedScene& named, int steps, int warmup, int threads, LinearSolverKind solver) {
  SizeResult res;
  res.name = named.name;
  const auto tb = Clock::now();
  std::optional<BiaxialTest> box;
  std::optional<World> grid;
  if (named.side == 0) {
    BiaxialConfig c = bench::bench_config(50, 1e-4);
    c.settings.mode = AnalysisMode::Dynamic;
    c.settings.linear_solver = solver;
    if (threads > 0) c.settings.threads = threads;
    box.emplace(c);
  } else {
    Scene scene = scenes::square_grid(named.side, named.side);
    scene.settings.linear_solver = solver;
    if (threads > 0) scene.settings.threads = threads;
    grid.emplace(scene);
  }
  World& w = box ? box->world() : *grid;
  res.build_seconds = std::chrono::duration<double>(Clock::now() - tb).count();
  res.particles = w.blocks().count();
  res.target = res.particles;
  std::vector<double> y0(static_cast<size_t>(w.blocks().count()));
  for (int b = 0; b < w.blocks().count(); ++b) y0[b] = w.blocks().centroid[b].y();
  auto one_step = [&] {
    if (box) box->set_servo_loads(box->config().consolidation_stress);
    return w.step();
  };
  const int n_steps = steps > 0 ? steps : named.steps;
  std::fprintf(stderr, "  %s (%d blocks): %d warm-up + %d timed steps ...\n", named.name, res.particles, warmup, n_steps);
  StageSamples s;
  try {
    for (int k = 0; k < warmup; ++k) one_step();
    for (int k = 0; k < n_steps; ++k) timed_step(one_step, s, res);
  } catch (const SolverError& e) {
    res.note = std::string("stopped: ") + e.what();
  }
  summarise(s, w, res);
  for (int row = 0; grid && row < named.side; ++row) {
    double sum = 0;
    for (int c = 0; c < named.side; ++c) {
      const int b = 1 + row * named.side + c;
      sum += y0[b] - w.blocks().centroid[b].y();
    }
    res.row_settlement.push_back(sum / named.side);
  }
  return res;
}
}  // namespace

int run(int argc, char** argv) {
  std::string sizes_text = "50,500,5500,20000", json_path;
  int steps = 0, warmup = 2, open_close_limit = 0, hold_iterations = -1, prediction_iterations = -1,
      threads = 0, friction_settle_limit = -1;
  bool load = false, rigid = false, strict = false, shi_search = false;
  double strain_per_step = 2e-5, budget = 60, search_factor = 0, velocity_ratio = 0, loading_velocity_ratio = 0;
  double time_step = 0;
  std::string solver_name = "auto", cache_dir, checkpoint_path, history_path, scenes_text;
  bool consolidate = false;
  po::options_description opt(
      "bench_scaling: step cost of the biaxial scene against the particle count N\n"
      "(a benchmark, not a test; on a shared machine repeat it: figures are noisy)");
  opt.add_options()("help,h", "show this help")
      ("sizes", po::value(&sizes_text)->default_value(sizes_text), "particle counts, comma-separated (50 = the paper's specimen)")
      ("scenes", po::value(&scenes_text),
       "named scenes instead of the biaxial sizes, comma-separated: paper_box (the paper's 50 eleven-gons in the 4-plate "
       "box, dynamic, dt 1e-4 s, under the consolidation's plate loads), grid26, grid101, grid145, grid226, grid401, grid1601, grid6401 "
       "(static grids of deformable squares on a fixed base, 5x5 to 80x80, + 1 blocks), or small (all eight); --steps, "
       "--warmup, --solver and --threads apply, the preparation options do not")
      ("steps", po::value(&steps)->default_value(steps),
       "timed steps per size (0: 9 below 1,000 particles, 5 up to 10,000, 3 above)")
      ("warmup", po::value(&warmup)->default_value(warmup), "untimed consolidation steps before the timed ones (after --consolidate)")
      ("load", po::bool_switch(&load), "time displacement-controlled loading steps instead of consolidation steps")
      ("strain-per-step", po::value(&strain_per_step)->default_value(strain_per_step), "axial strain per loading step (--load)")
      ("time-step", po::value(&time_step)->default_value(time_step),
       "the first and largest time step (s, 0 or 1e-9 to 1000; 0: the paper's 1e-3 s for its 20 mm grains scaled by d / 20 mm, "
       "so 1e-4 s at d = 2 mm as docs/d2mm.md finds they need; the unscaled step turns 1 mm grains inside out at their first "
       "step)")
      ("search-factor", po::value(&search_factor)->default_value(search_factor),
       "contact search distance d0 = this x particle diameter (0: the biaxial scene's default, "
       "min(0.5 d, 2.5 g2 w0))")
      ("shi-search", po::bool_switch(&shi_search),
       "Shi's default d0 = 2.5 g2 w0 uncapped (it grows with the box, not with the grains)")
      ("solver", po::value(&solver_name)->default_value(solver_name),
       "factorisation (Settings::linear_solver): auto (block Cholesky below 1,000 unknowns, else CHOLMOD), blocks, ldlt or cholmod")
      ("open-close-limit", po::value(&open_close_limit)->default_value(open_close_limit),
       "open-close iterations per attempt before a time-step cut (0: the biaxial default, 8)")
      ("loading-velocity-ratio", po::value(&loading_velocity_ratio)->default_value(loading_velocity_ratio),
       "--load steps in dynamic mode carrying this fraction of the velocity (0: static mode, whose inertia term "
       "is a drag 2 m d / dt^2 on every grain)")
      ("time-step-hold", po::value(&hold_iterations)->default_value(hold_iterations),
       "Settings::time_step_hold_iterations: dt does not grow after a step that needed more open-close "
       "iterations than this, or a cut (0: off, [N]'s rule; -1: as the prepared state or checkpoint has it)")
      ("prediction-iterations", po::value(&prediction_iterations)->default_value(prediction_iterations),
       "Settings::prediction_iterations: conjugate-gradient iterations of the state prediction before a step's "
       "factorisation (CHOLMOD path; 0: off; -1: as the prepared state or checkpoint has it)")
      ("friction-settle-limit", po::value(&friction_settle_limit)->default_value(friction_settle_limit),
       "Settings::friction_settle_limit: re-solves settling the sliding friction once the states hold (0: the "
       "friction lags one iterate; -1: as the prepared state or checkpoint has it)")
      ("threads", po::value(&threads)->default_value(threads),
       "Settings::threads: threads a step keeps busy (0: as the prepared state or "
       "checkpoint has it, 1 unless set); the state hash does not depend on it")
      ("strict", po::bool_switch(&strict),
       "keep the biaxial default fail_on_unconverged (a step whose open-close loop does not settle at the "
       "smallest dt stops the size); by default such a step is accepted, flagged and counted")
      ("rigid", po::bool_switch(&rigid), "rigid particles (3 unknowns each) instead of deformable (6); with --from-checkpoint the state's particles are made rigid")
      ("consolidate", po::bool_switch(&consolidate),
       "consolidate to equilibrium (BiaxialTest::consolidate) before the warm-up and timed steps")
      ("consolidation-velocity-ratio", po::value(&velocity_ratio)->default_value(velocity_ratio),
       "--consolidate as a damped dynamic consolidation carrying this fraction of the velocity "
       "(BiaxialConfig::consolidation_velocity_ratio; 0: static, the paper's)")
      ("cache", po::value(&cache_dir), "keep / reuse the prepared state (--consolidate, or more than 10 warm-up steps) as a checkpoint in this folder")
      ("from-checkpoint", po::value(&checkpoint_path),
       "time the steps from this biaxial checkpoint (biaxial_sand's OUT/checkpoint.bin, or a --cache file) instead of a "
       "prepared size; --sizes and the preparation options are then unused")
      ("budget", po::value(&budget)->default_value(budget), "stop timing a size after this many seconds (at least one step is timed)")
      ("json", po::value(&json_path), "also write the results as JSON to this file")
      ("history", po::value(&history_path),
       "also write one CSV row per timed step to this file (particles, step, wall and CPU seconds, open-close "
       "iterations, attempts, dt, and with --load the specimen's q, sigma3, eps1 and the bottom plate's sigma1)");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opt), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "bench_scaling: " << e.what() << "\n" << opt << "\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opt << "\n";
    return 0;
  }
  std::vector<int> sizes;
  try {
    sizes = checkpoint_path.empty() ? parse_counts(sizes_text, 1, kLargestSize) : std::vector<int>{0};
  } catch (const std::exception&) {
    std::cerr << "bench_scaling: --sizes expects particle counts from 1 to " << kLargestSize
              << " separated by commas, got '" << sizes_text << "'\n";
    return 2;
  }
  if (!scenes_text.empty() && !checkpoint_path.empty()) {
    std::cerr << "bench_scaling: --scenes and --from-checkpoint exclude each other\n";
    return 2;
  }
  if (!checkpoint_path.empty()) warmup = 0;  // the checkpoint is the prepared state
  if (!(time_step == 0 || (time_step >= 1e-9 && time_step <= 1e3))) {
    std::cerr << "bench_scaling: --time-step must be 0 or in [1e-9, 1000] s, got " << time_step << "\n";
    return 2;
  }
  if (!(loading_velocity_ratio >= 0 && loading_velocity_ratio <= 1) || (loading_velocity_ratio > 0 && !load)) {
    std::cerr << "bench_scaling: --loading-velocity-ratio must be in [0, 1] and goes with --load, got "
              << loading_velocity_ratio << (load ? "" : " without --load") << "\n";
    return 2;
  }
  if (hold_iterations < -1) {
    std::cerr << "bench_scaling: --time-step-hold must be >= 0 (or -1: as the state has it), got " << hold_iterations << "\n";
    return 2;
  }
  if (prediction_iterations < -1) {
    std::cerr << "bench_scaling: --prediction-iterations must be >= 0 (or -1: as the state has it), got "
              << prediction_iterations << "\n";
    return 2;
  }
  if (friction_settle_limit < -1) {
    std::cerr << "bench_scaling: --friction-settle-limit must be >= 0 (or -1: as the state has it), got "
              << friction_settle_limit << "\n";
    return 2;
  }
  if (threads < 0) {
    std::cerr << "bench_scaling: --threads must be >= 1 (or 0: as the state has it), got " << threads << "\n";
    return 2;
  }
  LinearSolverKind solver = LinearSolverKind::Auto;
  if (!parse_linear_solver(solver_name, solver)) {
    std::cerr << "bench_scaling: --solver must be auto, blocks, ldlt or cholmod, got '" << solver_name << "'\n";
    return 2;
  }
  if (shi_search && search_factor > 0) {
    std::cerr << "bench_scaling: --shi-search and --search-factor exclude each other\n";
    return 2;
  }
  char search[64];
  if (shi_search) std::snprintf(search, sizeof search, "Shi's 2.5 g2 w0");
  else if (search_factor > 0) std::snprintf(search, sizeof search, "%g d", search_factor);
  else std::snprintf(search, sizeof search, "the biaxial default min(0.5 d, 2.5 g2 w0)");
  if (!scenes_text.empty()) {
    std::printf("bench_scaling: named scenes %s, solver %s (%s)\n", scenes_text.c_str(), to_string(solver),
                cholmod_available() ? "CHOLMOD linked" : "no CHOLMOD");
  } else {
    std::printf("bench_scaling: biaxial scene, %s steps, solver %s (%s), %s particles, search distance %s\n",
              load ? "loading" : "consolidation", to_string(solver),
              cholmod_available() ? "CHOLMOD linked" : "no CHOLMOD", rigid ? "rigid" : "deformable", search);
  }
  std::printf("  BLAS: %s, on one thread; steps on %s thread(s) (--threads)\n",
              blas_description().c_str(),
              threads > 0 ? std::to_string(threads).c_str() : "the state's");

  std::ofstream history;
  if (!history_path.empty()) {
    history.open(history_path);
    if (!history) {
      std::cerr << "bench_scaling: --history: cannot write " << history_path << "\n";
      return 2;
    }
    history << "particles,step,wall_s,cpu_s,open_close_iterations,total_iterations,attempts,converged,dt_s,q_Pa,sigma3_Pa,eps1,sigma1_bottom_Pa,friction_solves,friction_settled\n";
    history.precision(9);
  }
  std::vector<SizeResult> results;
  if (!scenes_text.empty()) {
    std::vector<NamedScene> named;
    try {
      named = parse_scenes(scenes_text);
    } catch (const std::exception&) {
      std::cerr << "bench_scaling: --scenes expects names from grid26, grid101, grid145, grid226, grid401, grid1601, grid6401, "
                   "paper_box, "
                   "small, separated by commas, got '" << scenes_text << "'\n";
      return 2;
    }
    for (const NamedScene& n : named) {
      results.push_back(time_named_scene(n, steps, warmup, threads, solver));
      const SizeResult& r = results.back();
      std::fprintf(stderr, "  %s: median step %.3f ms (%d steps)%s%s\n", n.name, 1e3 * r.step, r.steps,
                   r.note.empty() ? "" : "; ", r.note.c_str());
    }
    sizes.clear();
  }
  for (int target : sizes) {
    SizeResult res;
    res.target = target;
    // The prepared size's config (a checkpoint brings its own)
    BiaxialConfig c = checkpoint_path.empty() ? bench::bench_config(target, time_step) : BiaxialConfig{};
    c.strain_per_step = strain_per_step;
    if (rigid) c.particle_model = BlockModel::Rigid;
    c.consolidation_velocity_ratio = velocity_ratio;
    if (open_close_limit > 0) c.settings.open_close_limit = open_close_limit;
    if (!strict) c.settings.fail_on_unconverged = false;
    res.diameter = c.layout.diameter;
    const auto tb = Clock::now();
    c.settings.linear_solver = solver;
    if (prediction_iterations >= 0) c.settings.prediction_iterations = prediction_iterations;  // the preparation's steps too
    if (threads > 0) c.settings.threads = threads;
    if (friction_settle_limit >= 0) c.settings.friction_settle_limit = friction_settle_limit;
    if (search_factor > 0) c.settings.search_distance = search_factor * c.layout.diameter;
    if (shi_search && checkpoint_path.empty()) c.settings.search_distance = shi_search_distance(biaxial_scene(c));
    StageSamples s;
    std::optional<BiaxialTest> prepared;
    try {
      if (checkpoint_path.empty()) {
        prepared.emplace(bench::make_test(c, consolidate, warmup, cache_dir));
      } else {
        std::ifstream in(checkpoint_path, std::ios::binary);
        if (!in) {
          std::cerr << "bench_scaling: --from-checkpoint: cannot read " << checkpoint_path << "\n";
          return 2;
        }
        prepared.emplace(BiaxialTest::load_checkpoint(in));
        res.target = prepared->particles();
        res.diameter = largest_circumscribed_diameter(*prepared);  // (a checkpoint keeps no layout)
        std::fprintf(stderr, "  N = %d: state from %s (step %ld)\n", prepared->particles(), checkpoint_path.c_str(),
                     prepared->world().step_count());
      }
    } catch (const SolverError& e) {
      res.note = std::string("stopped in the preparation: ") + e.what();
      results.push_back(res);
      continue;
    }
    BiaxialTest& test = *prepared;
    if (hold_iterations >= 0) test.set_time_step_hold(hold_iterations);
    if (prediction_iterations >= 0) test.set_prediction_iterations(prediction_iterations);  // a checkpoint's too
    if (threads > 0) test.set_threads(threads);
    if (friction_settle_limit >= 0)
      test.set_friction_settling(friction_settle_limit, test.world().settings().friction_settle_tolerance);
    if (rigid && !checkpoint_path.empty()) test.set_particle_model(BlockModel::Rigid);  // the state's grains, made rigid
    if (loading_velocity_ratio > 0) {
      if (!test.consolidated()) {
        std::cerr << "bench_scaling: --loading-velocity-ratio needs a consolidated state (--consolidate or "
                     "--from-checkpoint of a consolidated run)\n";
        return 2;
      }
      test.set_loading_velocity_ratio(loading_velocity_ratio);
    }
    res.build_seconds = std::chrono::duration<double>(Clock::now() - tb).count();
    res.particles = test.particles();
    World& w = test.world();
    const int n_steps = steps > 0 ? steps : target < 1000 ? 9 : target <= 10000 ? 5 : 3;
    std::fprintf(stderr, "  N = %d (d = %.4g mm, search distance %.3g mm): %d warm-up + %d timed steps ...\n",
                 res.particles, 1e3 * res.diameter, 1e3 * w.search_distance(), warmup, n_steps);
    try {
      const double dz = strain_per_step * test.height();
      const auto t_size = Clock::now();
      for (int k = 0; k < n_steps; ++k) {
        if (!load) test.set_servo_loads(test.config().consolidation_stress);
        const StepReport r = timed_step([&] { return load ? bench::loading_step(test, dz) : w.step(); }, s, res);
        if (history) {
          const double wall = s.total.back(), cpu = s.cpu.back();
          const BiaxialSample b = test.sample(r);
          history << res.particles << ',' << r.step << ',' << wall << ',' << cpu << ',' << r.open_close_iterations << ','
                  << r.total_iterations << ',' << r.attempts << ',' << r.converged << ',' << r.dt << ',' << b.q << ','
                  << b.sigma3 << ',' << b.eps1 << ',' << b.sigma1_bottom << ',' << r.friction_solves << ','
                  << r.friction_settled << '\n';
        }
        if (std::chrono::duration<double>(Clock::now() - t_size).count() > budget && k + 1 < n_steps) {
          res.note = "budget reached after " + std::to_string(k + 1) + " steps";
          break;
        }
      }
    } catch (const SolverError& e) {
      res.note = std::string("stopped: ") + e.what();
    }
    summarise(s, w, res);
    results.push_back(res);
    std::fprintf(stderr, "  N = %d: median step %.4f s (%d steps)%s%s\n", res.particles, res.step, res.steps,
                 res.note.empty() ? "" : "; ", res.note.c_str());
  }

  print_table(results, strain_per_step);
  for (const SizeResult& r : results) {
    std::printf("  %s N = %d: %d timed steps unconverged (accepted at the smallest dt); pattern grown %d times in the "
                "timed steps; state hash after %d + %d steps %016llx%s%s\n", r.name.empty() ? "biaxial" : r.name.c_str(),
                r.particles, r.unconverged, r.pattern_growths, warmup, r.steps, static_cast<unsigned long long>(r.hash),
                r.note.empty() ? "" : "; ", r.note.c_str());
    if (!r.row_settlement.empty())
      std::printf("    settlement of the bottom row %.12e m, of the top row %.12e m (every row: --json)\n",
                  r.row_settlement.front(), r.row_settlement.back());
  }

  std::vector<double> xn, yt, yf, yd, yi;
  for (const SizeResult& r : results)
    if (r.target >= 500 && r.step > 0) {
      xn.push_back(r.particles);
      yt.push_back(r.step);
      yf.push_back(std::max(r.factorize, 1e-9));
      yd.push_back(std::max(r.detect + r.broad, 1e-9));
      yi.push_back(std::max(r.factor_per_iteration, 1e-9));
    }
  std::vector<double> yc;
  for (const SizeResult& r : results)
    if (r.target >= 500 && r.step > 0) yc.push_back(std::max(r.cpu, 1e-9));
  const double e_step = fit_exponent(xn, yt);
  if (xn.size() >= 2) {
    std::printf("\ngrowth exponent of step cost in N (log-log least squares, %zu sizes from N = 500 up): %.3f\n",
                xn.size(), e_step);
    std::printf("  same fit on CPU time per step: %.3f\n", fit_exponent(xn, yc));
    std::printf("  factorisation per step: %.3f, per solve: %.3f; broad phase + detection: %.3f\n",
                fit_exponent(xn, yf), fit_exponent(xn, yi), fit_exponent(xn, yd));
    std::printf("  target (issue 8): <= 1.3 from 500 to 20,000; one step at 5,500 < 0.3 s\n");
  } else {
    std::printf("\ngrowth exponent: needs at least two sizes of 500 particles or more\n");
  }

  if (!json_path.empty()) {
    nlohmann::json j;
    j["solver"] = to_string(solver);
    j["search"] = search;
    j["phase"] = load ? "load" : "consolidation";
    j["blas"] = blas_description();
    j["threads"] = threads;  // 0: as each state had it
    j["growth_exponent"] = xn.size() >= 2 ? e_step : 0.0;
    for (const SizeResult& r : results) j["sizes"].push_back(size_json(r));
    write_file_atomic(json_path, j.dump(2) + "\n");  // a failed write is an error naming the file
  }
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // a setting the scene refuses, a failed write: said, not aborted
    std::cerr << "bench_scaling: " << e.what() << "\n";
    return 1;
  }
}
