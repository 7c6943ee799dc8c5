// The paper's plane-strain biaxial test of a DDA sand model (defaults = the paper):
// consolidation to 200 kPa, then loading-unloading-reloading into the residual state.
// Writes a run folder (see dda/run_output.h): history.csv, frames/, summary.json.
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <nlohmann/json.hpp>

#include "dda/biaxial.h"
#include "dda/checkpoint.h"
#include "dda/errors.h"
#include "dda/linear_solve.h"
#include "dda/run_output.h"

namespace po = boost::program_options;
using namespace dda;

int main(int argc, char** argv) {
  BiaxialConfig c;
  std::string out = "runs/biaxial_sand", protocol_file;
  int frame_every = 250, checkpoint_every = 0;
  bool resume = false;
  bool fill_2mm = false, rigid = false, quiet = false;
  RandomSpecimenSpec random;
  random.count = 0;
  double target_porosity = 0.2;
  int plateau_steps = kCompactionPlateauSteps;
  po::options_description opt("biaxial_sand: DDA biaxial test of a sand model (paper defaults)");
  opt.add_options()("help,h", "show this help")
      ("out,o", po::value(&out)->default_value(out), "run folder to write")
      ("diameter", po::value(&c.layout.diameter)->default_value(c.layout.diameter), "particle circumscribed diameter d (m)")
      ("order", po::value(&c.layout.order)->default_value(c.layout.order), "polygon order (vertices per particle)")
      ("rows", po::value(&c.layout.rows)->default_value(c.layout.rows), "rows of particles")
      ("long-row", po::value(&c.layout.long_row)->default_value(c.layout.long_row), "particles in the bottom row (next rows alternate with one fewer)")
      ("fill-paper-box-2mm", po::bool_switch(&fill_2mm), "the d = 2 mm reading: fill the paper's 0.100 x 0.193 m box (about 5,500 particles)")
      ("random", po::value(&random.count)->default_value(0), "N > 0: a random polydisperse specimen of N particles instead of the paper's layout")
      ("random-width", po::value(&random.width)->default_value(random.width), "random: width of the loose packing's box (m)")
      ("d-min", po::value(&random.d_min)->default_value(random.d_min), "random: smallest circumscribed diameter (m)")
      ("d-max", po::value(&random.d_max)->default_value(random.d_max), "random: largest circumscribed diameter (m)")
      ("seed", po::value(&random.seed)->default_value(random.seed), "random: seed of the specimen")
      ("target-porosity", po::value(&target_porosity)->default_value(target_porosity), "random: box porosity at which frictionless compaction stops (0: none; it runs to equilibrium)")
      ("compaction-plateau-steps", po::value(&plateau_steps)->default_value(plateau_steps),
       "random: the compaction also stops when the box porosity fell by less than 2e-4 over this many steps (0: no such stop)")
      ("youngs-modulus", po::value(&c.particle.youngs_modulus)->default_value(c.particle.youngs_modulus), "particle E (Pa)")
      ("poisson", po::value(&c.particle.poisson_ratio)->default_value(c.particle.poisson_ratio), "particle Poisson's ratio")
      ("particle-friction", po::value(&c.particle_friction_deg)->default_value(c.particle_friction_deg), "inter-particle friction angle (deg)")
      ("plate-friction", po::value(&c.plate_friction_deg)->default_value(c.plate_friction_deg), "particle-plate friction angle (deg)")
      ("sigma3", po::value(&c.sigma3)->default_value(c.sigma3), "lateral stress (Pa)")
      ("consolidation", po::value(&c.consolidation_stress)->default_value(c.consolidation_stress), "isotropic consolidation stress (Pa)")
      ("consolidation-velocity-ratio", po::value(&c.consolidation_velocity_ratio)->default_value(c.consolidation_velocity_ratio),
       "0: consolidate in static mode (the paper); in (0, 1]: a damped dynamic consolidation carrying this fraction of the velocity between steps")
      ("plate-density", po::value(&c.plate_density)->default_value(c.plate_density),
       "plate density (kg/m^3; 0: the particles'); heavier plates let sigma3 drift in static mode")
      ("strain-per-step", po::value(&c.strain_per_step)->default_value(c.strain_per_step), "axial strain increment per step")
      ("loading-velocity-ratio", po::value(&c.loading_velocity_ratio)->default_value(c.loading_velocity_ratio),
       "0: the protocol in static mode (the paper), whose inertia term is a drag on every grain; in (0, 1]: "
       "in dynamic mode carrying this fraction of the velocity between steps. Given with --resume, it applies from there on")
      ("penetration-target", po::value(&c.settings.penetration_target)->default_value(c.settings.penetration_target), "g3 of the adaptive penalty (times w0)")
      ("penalty-factor", po::value(&c.settings.penalty_factor)->default_value(c.settings.penalty_factor), "initial penalty / E_max")
      ("max-displacement-ratio", po::value(&c.settings.max_displacement_ratio)->default_value(c.settings.max_displacement_ratio), "g2")
      ("time-step", po::value(&c.settings.max_time_step)->default_value(c.settings.max_time_step),
       "the first and largest time step (s; the smallest is a hundredth of it). The default is the paper's, for its 20 mm "
       "grains; grains of 1.5-2.5 mm need 1e-4 (README). A random specimen's compaction runs at 10x")
      ("time-step-hold", po::value(&c.settings.time_step_hold_iterations)->default_value(c.settings.time_step_hold_iterations),
       "Settings::time_step_hold_iterations: N > 0 holds dt (no growth) after a step that needed more than N "
       "open-close iterations or was cut; 0: off ([N]'s x 1.3 growth). Given with --resume, it applies from there on")
      ("prediction-iterations", po::value(&c.settings.prediction_iterations)->default_value(c.settings.prediction_iterations),
       "Settings::prediction_iterations: conjugate-gradient iterations of the state prediction before each step's "
       "factorisation (CHOLMOD path, 1,000 unknowns and up); 0: off. Given with --resume, it applies from there on")
      ("solver-threads", po::value(&c.settings.solver_threads)->default_value(c.settings.solver_threads),
       "Settings::solver_threads: threads of the supernodal factorisation (dense packings of thousands of grains; "
       "1 to 64); the results do not depend on it. Given with --resume, it applies from there on")
      ("rigid", po::bool_switch(&rigid),
       "rigid particles (3 unknowns) instead of deformable (6). Given with --resume, the checkpoint's particles are "
       "made rigid from there on (their stress kept, no longer updated)")
      ("protocol", po::value(&protocol_file), "protocol JSON file: {\"segments\": [{\"load_to_strain\": 0.006}, {\"unload_to_deviator\": 20000}, ...]}")
      ("frame-every", po::value(&frame_every)->default_value(frame_every), "write a frame every N steps (0: only the key frames)")
      ("checkpoint-every", po::value(&checkpoint_every)->default_value(0), "write OUT/checkpoint.bin (and history.csv) every N steps; 0: never")
      ("resume", po::bool_switch(&resume), "continue the run in OUT from OUT/checkpoint.bin (the other options are taken from it)")
      ("quiet,q", po::bool_switch(&quiet), "no progress line");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opt), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "biaxial_sand: " << e.what() << "\n" << opt << "\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opt << "\n";
    return 0;
  }
  if (!(c.settings.max_time_step > 0)) {
    std::cerr << "biaxial_sand: --time-step must be positive (s), got " << c.settings.max_time_step << "\n";
    return 2;
  }
  c.settings.time_step = c.settings.max_time_step;
  try {
    namespace fs = std::filesystem;
    fs::create_directories(fs::path(out) / "frames");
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
      ex >> peak_q >> elastic_at_peak >> elastic_at_start >> consolidation_steps;
      std::fprintf(stderr, "biaxial_sand: resuming %s at step %ld\n", out.c_str(), owned->world().step_count());
      if (!vm["time-step-hold"].defaulted()) owned->set_time_step_hold(c.settings.time_step_hold_iterations);
      if (!vm["prediction-iterations"].defaulted()) owned->set_prediction_iterations(c.settings.prediction_iterations);
      if (!vm["solver-threads"].defaulted()) owned->set_solver_threads(c.settings.solver_threads);
      if (!vm["loading-velocity-ratio"].defaulted()) owned->set_loading_velocity_ratio(c.loading_velocity_ratio);
      if (rigid) owned->set_particle_model(BlockModel::Rigid);
      if (checkpoint_every == 0)
        std::fprintf(stderr, "biaxial_sand: note: no --checkpoint-every given, so this resumed run writes no checkpoint "
                             "and no history.csv until it ends (the option is not kept in the checkpoint)\n");
    } else {
      if (fill_2mm) c.layout = layout_filling(0.100, 0.193, 0.002, c.layout.order);
      if (rigid) c.particle_model = BlockModel::Rigid;
      if (!protocol_file.empty()) c.protocol = load_protocol(protocol_file);
      if (random.count > 0) {
        random.order = c.layout.order;
        const Specimen loose = random_specimen(random);
        char goal[64];
        if (target_porosity > 0) std::snprintf(goal, sizeof goal, "porosity %.3f", target_porosity);
        else std::snprintf(goal, sizeof goal, "equilibrium");
        std::fprintf(stderr, "biaxial_sand: random specimen, %d particles, loose box %.4f x %.4f m; compacting without friction to %s\n",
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
          std::fprintf(stderr, "\nbiaxial_sand: numerical failure while preparing the random specimen: %s\n  nothing was written to %s\n",
                       e.what(), out.c_str());
          return 3;
        }
        std::fprintf(stderr, "biaxial_sand: compacted in %d steps to porosity %.4f (stopped by: %s%s), box %.4f x %.4f m\n",
                     compacted.steps, compacted.porosity, compacted.stop_reason.c_str(),
                     compacted.reached_target || target_porosity == 0 ? "" : "; target NOT reached", compacted.specimen.width, compacted.specimen.height);
        const CellPorosity& cells = compacted.cells;
        std::fprintf(stderr, "biaxial_sand: porosity %.3f-%.3f in %d x %d cells of %.1f x %.1f mm\n", cells.min(), cells.max(),
                     cells.nx, cells.ny, 1e3 * compacted.specimen.width / cells.nx, 1e3 * compacted.specimen.height / cells.ny);
        if (cells.max() - cells.min() > kUnevenCompaction)
          std::fprintf(stderr, "biaxial_sand: warning: the compacted specimen is uneven (cells differ by more than %.2f in porosity); "
                               "the test will start from dense and loose parts\n", kUnevenCompaction);
        c.specimen = compacted.specimen;
      }
      owned = std::make_unique<BiaxialTest>(c);
    }
    BiaxialTest& test = *owned;
    c = test.config();
    std::fprintf(stderr, "biaxial_sand: %d particles, writing %s\n", test.particles(), out.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    std::string csv = history_csv_header();
    for (const BiaxialSample& s : test.history()) csv += history_csv_row(s);
    double last_print = -1, shear_start = -1;  // (s of elapsed())
    double travel = 0, last_eps1 = 0;           // axial strain travelled by this process's shearing (-)
    const double final_strain = c.protocol.back().target;
    auto write_frame = [&](const BiaxialSample& s) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%06ld.json", s.step);
      write_file_atomic((fs::path(out) / "frames" / name).string(), frame_json(test, s));
    };
    auto write_checkpoint = [&](const std::string& path) {
      std::ostringstream blob, extra;
      extra.precision(17);
      extra << peak_q << " " << elastic_at_peak << " " << elastic_at_start << " " << consolidation_steps;
      test.save_checkpoint(blob, extra.str());
      // history first: a folder killed between the two writes still resumes (the checkpoint
      // is the authority and rewrites the history).
      write_file_atomic((fs::path(out) / "history.csv").string(), csv);
      write_file_atomic(path, blob.str());
    };
    auto observe = [&](const BiaxialSample& s) {
      csv += history_csv_row(s);
      if (frame_every > 0 && s.step % frame_every == 0) write_frame(s);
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
    BiaxialSample consolidated;
    for (const BiaxialSample& s : test.history())
      if (s.segment < 0) consolidated = s;
    write_frame(test.history().back());
    write_file_atomic((fs::path(out) / "history.csv").string(), csv);
    const double wall = elapsed();
    if (!quiet) std::fprintf(stderr, "\n");

    const BiaxialConfig& run = test.config();  // the checkpoint's on --resume, not the defaults in c
    // Rigid grains (built so, or made so on a resume) have no elastic strain to read: their stress
    // is zero or frozen at the switch. null in summary.json, n/a in the table.
    const bool rigid = test.config().particle_model == BlockModel::Rigid;
    BiaxialSummary s = summarize(test.history(), run.sigma3, rigid ? NAN : elastic_at_peak - elastic_at_start);
    nlohmann::json j;
    j["particles"] = test.particles();
    // What sets the run's path beyond the specimen (python -m dda.biaxial writes the same).
    j["run_settings"] = {{"sigma3_Pa", run.sigma3},
                         {"consolidation_stress_Pa", run.consolidation_stress},
                         {"strain_per_step", run.strain_per_step},
                         {"particle_friction_deg", run.particle_friction_deg},
                         {"plate_friction_deg", run.plate_friction_deg},
                         {"plate_density_kg_m3", run.plate_density > 0 ? run.plate_density : run.particle.density},
                         {"consolidation_velocity_ratio", run.consolidation_velocity_ratio},
                         {"loading_velocity_ratio", run.loading_velocity_ratio},
                         {"time_step_hold_iterations", test.world().settings().time_step_hold_iterations},
                         {"prediction_iterations", test.world().settings().prediction_iterations},
                         {"solver_threads", test.world().settings().solver_threads},
                         {"blas", blas_description()}};
    j["steps"] = s.steps;
    // The time the steps covered (s) and the dt set (s): with adapt_time_step off, steps cut when
    // the open-close loop did not settle run at a smaller dt until it has grown back.
    j["simulated_time_s"] = test.world().time();
    j["set_time_step_s"] = test.world().set_time_step_value();
    j["consolidation_steps"] = consolidation_steps;
    j["wall_seconds"] = wall;
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(test.world().state_hash()));
    j["state_hash"] = hash;
    j["steps_with_cuts"] = s.cut_steps;
    j["unconverged_steps"] = s.unconverged_steps;
    j["consolidated"] = {{"sigma1_Pa", consolidated.sigma1}, {"sigma3_Pa", consolidated.sigma3}, {"porosity", s.porosity_consolidated},
                         {"void_ratio", s.void_ratio_consolidated}, {"width_m", consolidated.width}, {"height_m", consolidated.height}};
    j["peak"] = {{"q_Pa", s.peak_q}, {"eps1", s.peak_eps1}, {"phi_deg", s.phi_peak_deg}, {"eps_v", s.eps_v_at_peak},
                 {"bottom_over_top", s.bottom_over_top_at_peak}};  // NaN (an old checkpoint's history): null
    j["residual"] = {{"q_Pa", s.residual_q}, {"over_peak", s.residual_over_peak}, {"phi_deg", s.phi_residual_deg},
                     {"porosity", s.porosity_final}, {"void_ratio", s.void_ratio_final}};
    j["largest_dilation"] = s.largest_dilation;
    j["dilatancy_onset_fraction_of_peak"] = s.dilatancy_onset_fraction;
    j["elastic_axial_strain_to_peak"] = s.elastic_axial_strain_to_peak;
    nlohmann::json loops = nlohmann::json::array();
    for (const BiaxialLoop& l : s.loops)
      loops.push_back({{"unload_start_eps1", l.unload_start_strain}, {"unload_end_eps1", l.unload_end_strain},
                       {"recovered_strain", l.recovered_strain}, {"area_Pa", l.area}});
    j["loops"] = loops;
    std::vector<std::string> warnings = test.warnings();
    warnings.insert(warnings.end(), s.warnings.begin(), s.warnings.end());
    j["warnings"] = warnings;
    for (const std::string& w : warnings) std::fprintf(stderr, "biaxial_sand: warning: %s\n", w.c_str());
    j["vs_paper"] = nlohmann::json::array({
        {{"quantity", "peak friction angle (deg)"}, {"paper", 46}, {"model", s.phi_peak_deg}},
        {{"quantity", "residual / peak strength"}, {"paper", 0.466}, {"model", s.residual_over_peak}},
        {{"quantity", "porosity after consolidation"}, {"paper", 0.19}, {"model", s.porosity_consolidated}},
        {{"quantity", "porosity at residual"}, {"paper", 0.38}, {"model", s.porosity_final}},
        {{"quantity", "dilatancy onset (fraction of peak q)"}, {"paper", 0.5}, {"model", s.dilatancy_onset_fraction}},
        {{"quantity", "volume strain at peak"}, {"paper", -0.02}, {"model", s.eps_v_at_peak}},
        {{"quantity", "largest dilation"}, {"paper", -0.12}, {"model", s.largest_dilation}},
        {{"quantity", "elastic strain, consolidation to peak"}, {"paper", 0.001}, {"model", s.elastic_axial_strain_to_peak}},
    });
    write_file_atomic((fs::path(out) / "summary.json").string(), j.dump(2) + "\n");
    std::printf("%-40s %12s %12s\n", "quantity", "paper", "this model");
    for (const auto& row : j["vs_paper"]) {
      // NaN (written as null): not defined for this run (the elastic strain of rigid grains)
      char model[32] = "n/a";
      const double v = row["model"].is_null() ? NAN : row["model"].get<double>();
      if (!std::isnan(v)) std::snprintf(model, sizeof model, "%12.4g", v);
      std::printf("%-40s %12.4g %12s\n", row["quantity"].get<std::string>().c_str(), row["paper"].get<double>(), model);
    }
    std::printf("peak q %.1f kPa at eps1 %.3f %%; residual q %.1f kPa; %ld steps (%ld with step cuts, %ld unconverged) "
                "covering %.6g s in %.1f s\n",
                s.peak_q / 1e3, 100 * s.peak_eps1, s.residual_q / 1e3, s.steps, s.cut_steps, s.unconverged_steps,
                test.world().time(), wall);
    for (size_t k = 0; k < s.loops.size(); ++k)
      std::printf("loop %zu: unload from eps1 %.3f %%, recovered %.4f %%, area %.1f Pa\n", k + 1,
                  100 * s.loops[k].unload_start_strain, 100 * s.loops[k].recovered_strain, s.loops[k].area);
  } catch (const SolverError& e) {
    std::fprintf(stderr, "\nbiaxial_sand: numerical failure at step %ld: %s\n  the last good state is in %s/checkpoint_failed.bin, the history up to it in %s/history.csv\n",
                 e.step(), e.what(), out.c_str(), out.c_str());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nbiaxial_sand: %s\n", e.what());
    return 1;
  }
  return 0;
}
