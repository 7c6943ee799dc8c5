// SPDX-License-Identifier: MIT
// Supernodal factorisation benchmark (not a test): the engine's own numeric supernodal
// factorisation (supernodal_factor.h) against CHOLMOD's cholmod_factorize on the same loading
// steps of the consolidated biaxial specimen (about --size grains; 5,500 -> the 5,495-grain
// d = 2 mm specimen consolidated under 200 kPa, the state bench_scaling --sizes 5500 --load
// --consolidate times, sharing its --cache file). Issue 26's rule: the own kernel stays only if
// it is at least 2x faster than cholmod_factorize with the best BLAS settings the machine
// allows, measured side by side in one run.
//
// Contenders, for each n of --threads (SolverDiagnostics set on the restored World by
// World::set_diagnostics):
//   own T=n      own_supernodal_factorization, Settings::threads = n (independent
//                subtrees on n threads, the BLAS on one thread under each);
//   cholmod B=n  cholmod_factorize, the BLAS on n threads under it (factor_blas_threads = n; the
//                BLAS is its only parallelism).
// Each round restores the prepared state once per contender and runs --steps loading steps,
// the contenders in turn (own T=1, cholmod B=1, own T=2, cholmod B=2, ...), for --rounds rounds.
// Printed per contender, medians over every timed step: the numeric factorisations' wall time
// per step and per factorisation (SolverState::factorization_seconds, counts; and the smallest
// time per factorisation, the least disturbed by other jobs on the machine), the factorize
// stage (StepReport::times.factorize: that plus the analyses and the low-rank updates), the
// whole step and its process CPU time (CPU / wall above 1: more than one thread at work); then
// the ratios own / CHOLMOD's fastest, the verdict by the rule (on the time per numeric
// factorisation), and, after the same steps, each contender's largest difference of a vertex
// coordinate from the first contender's and the state hashes.
//
//   build/examples/bench_supernodal --cache runs/bench_cache   (the first run consolidates: minutes)
//   build/examples/bench_supernodal --cache runs/bench_cache --rounds 5 --steps 4 --threads 1,2
#include <time.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_prepare.h"
#include "bench_table.h"
#include "dda/biaxial.h"
#include "dda/errors.h"
#include "dda/solver.h"

namespace po = boost::program_options;
using namespace dda;
using bench::cpu_seconds;
using bench::parse_counts;
using bench::median;

namespace {

using Clock = std::chrono::steady_clock;


struct Contender {
  std::string name;
  bool own = true;
  int threads = 1;  // own: Settings::threads; cholmod: SolverDiagnostics::factor_blas_threads
  std::vector<double> numeric, per_factor, factorize, step, cpu, factors, updates;
  std::vector<double> final_vertices;  // after the last round's steps
  std::uint64_t hash = 0;
  double max_diff = 0;  // largest |vertex coordinate - first contender's| over the rounds
  std::string note;
};

std::vector<double> vertex_coordinates(const World& w) {
  std::vector<double> out;
  const Blocks& b = w.blocks();
  for (int i = 0; i < b.count(); ++i)
    for (int k = 0; k < b.vertex_count(i); ++k) {
      out.push_back(b.vertex(i, k).x());
      out.push_back(b.vertex(i, k).y());
    }
  return out;
}


}  // namespace

int run(int argc, char** argv) {
  int size = 5500, rounds = 5, steps = 4, warmup = 2;
  double strain_per_step = 2e-5;
  std::string cache_dir, threads_text = "1,2";
  po::options_description opt(
      "bench_supernodal: the engine's supernodal factorisation against cholmod_factorize on the same\n"
      "loading steps of the consolidated biaxial specimen (a benchmark, not a test)");
  opt.add_options()("help,h", "show this help")
      ("size", po::value(&size)->default_value(size), "particles, about (5,500: the 5,495-grain d = 2 mm specimen)")
      ("rounds", po::value(&rounds)->default_value(rounds), "rounds; each runs every contender once from the prepared state")
      ("steps", po::value(&steps)->default_value(steps), "timed loading steps per contender and round")
      ("warmup", po::value(&warmup)->default_value(warmup), "untimed consolidation steps after the consolidation (as bench_scaling)")
      ("strain-per-step", po::value(&strain_per_step)->default_value(strain_per_step), "axial strain per loading step")
      ("threads", po::value(&threads_text)->default_value(threads_text),
       "thread counts, comma-separated: own T=n (threads) and cholmod B=n (BLAS threads) for each")
      ("cache", po::value(&cache_dir), "keep / reuse the consolidated state as a checkpoint in this folder");
  po::variables_map vm;
  std::vector<int> counts;
  try {
    po::store(po::parse_command_line(argc, argv, opt), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "bench_supernodal: " << e.what() << "\n" << opt << "\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opt << "\n";
    return 0;
  }
  try {
    counts = parse_counts(threads_text, 1, kMaxThreads);
  } catch (const std::exception&) {
    std::cerr << "bench_supernodal: --threads expects thread counts from 1 to " << kMaxThreads
              << " separated by commas, got '" << threads_text << "'\n";
    return 2;
  }
  if (size < 1000 || rounds < 1 || steps < 1 || warmup < 0 || !(strain_per_step > 0)) {
    std::cerr << "bench_supernodal: --size >= 1000 (a supernodal factor), --rounds and --steps >= 1, --warmup >= 0, "
                 "--strain-per-step > 0\n";
    return 2;
  }
  if (!cholmod_available()) {
    std::cerr << "bench_supernodal: this libdda was built without CHOLMOD\n";
    return 2;
  }
  std::vector<Contender> cs;
  for (int n : counts)
    for (bool own : {true, false}) {
      Contender c;
      c.name = (own ? "own T=" : "cholmod B=") + std::to_string(n);
      c.own = own;
      c.threads = n;
      cs.push_back(c);
    }
  for (Contender& c : cs) {
    if (c.own || c.threads == 1) continue;
    try {  // the BLAS must run that many (thread control, its compiled maximum)
      use_blas_threads(c.threads);
      use_blas_threads(1);
    } catch (const InputError& e) {
      c.note = e.what();
    }
  }

  BiaxialConfig config = bench::bench_config(size, 0);
  config.strain_per_step = strain_per_step;
  config.settings.fail_on_unconverged = false;  // as bench_scaling (its default, not --strict)
  std::string prepared;
  double height = 0;
  {
    BiaxialTest test = bench::make_test(config, true, warmup, cache_dir);
    std::ostringstream out;
    test.save_checkpoint(out);
    prepared = out.str();
    height = test.height();
    std::printf("bench_supernodal: %d grains consolidated (step %ld), %d rounds x %d loading steps of strain %g per "
                "contender\n", test.particles(), test.world().step_count(), rounds, steps, strain_per_step);
  }
  std::printf("  BLAS: %s\n", blas_description().c_str());
  const double dz = strain_per_step * height;

  int unknowns = 0;
  double flops = 0, nnz = 0;
  long supernodes = 0;
  for (int round = 0; round < rounds; ++round) {
    for (Contender& c : cs) {
      if (!c.note.empty()) continue;
      std::istringstream in(prepared);
      BiaxialTest test = BiaxialTest::load_checkpoint(in);
      SolverDiagnostics d = test.world().settings().diagnostics;
      d.own_supernodal_factorization = c.own;
      d.factor_blas_threads = c.own ? 0 : c.threads;
      test.set_threads(c.own ? c.threads : 1);
      test.world().set_diagnostics(d);
      const SolverState& sys = test.world().solver_state();
      try {
        for (int k = 0; k < steps; ++k) {
          const double numeric0 = sys.factorization_seconds;
          const long factors0 = sys.factorizations, updates0 = sys.updates;
          const auto t0 = Clock::now();
          const double cpu0 = cpu_seconds();
          const StepReport r = bench::loading_step(test, dz);
          c.step.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
          c.cpu.push_back(cpu_seconds() - cpu0);
          c.factorize.push_back(r.times.factorize);
          const double numeric = sys.factorization_seconds - numeric0;
          const long factors = sys.factorizations - factors0;
          c.numeric.push_back(numeric);
          if (factors > 0) c.per_factor.push_back(numeric / factors);
          c.factors.push_back(factors);
          c.updates.push_back(sys.updates - updates0);
          unknowns = r.unknowns;
        }
      } catch (const SolverError& e) {
        c.note = std::string("stopped: ") + e.what();
      }
      flops = sys.factor_flops;
      nnz = sys.factor_nonzeros;
      supernodes = sys.supernodes;
      const std::vector<double> v = vertex_coordinates(test.world());
      const std::vector<double>& ref = cs.front().final_vertices;
      if (&c != &cs.front() && ref.size() == v.size())
        for (size_t q = 0; q < v.size(); ++q) c.max_diff = std::max(c.max_diff, std::abs(v[q] - ref[q]));
      c.final_vertices = v;
      c.hash = test.world().state_hash();
    }
    std::fprintf(stderr, "  round %d of %d done\n", round + 1, rounds);
  }

  std::printf("  last factor: %d unknowns, %.3g flops, nnz(L) %.3g, %ld supernodes%s\n", unknowns, flops, nnz, supernodes,
              supernodes > 0 ? "" : " (simplicial: this compares nothing)");
  auto smallest = [](const std::vector<double>& v) { return v.empty() ? 0 : *std::min_element(v.begin(), v.end()); };
  std::printf("\n%-13s %6s %9s %9s %9s %9s %9s %9s %7s %6s %7s | %10s %s\n", "contender", "steps", "numeric", "per fac",
              "(min)", "factorize", "step", "cpu", "cpu/wl", "facs", "updates", "max |dx| m", "state hash");
  for (const Contender& c : cs) {
    const double step = median(c.step);
    std::printf("%-13s %6zu %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %7.2f %6.1f %7.1f | %10.2e %016llx%s%s\n", c.name.c_str(),
                c.step.size(), median(c.numeric), median(c.per_factor), smallest(c.per_factor), median(c.factorize), step,
                median(c.cpu), step > 0 ? median(c.cpu) / step : 0, median(c.factors), median(c.updates), c.max_diff,
                static_cast<unsigned long long>(c.hash), c.note.empty() ? "" : "  ", c.note.c_str());
  }
  std::printf("(seconds, medians over the timed steps: numeric = numeric factorisations in the step, per fac = per\n"
              " factorisation, (min) = its smallest, factorize = StepReport::times.factorize, step = wall, cpu = process\n"
              " CPU; facs, updates = numeric factorisations and low-rank updates per step; max |dx| = largest difference\n"
              " of a vertex coordinate (m) from %s's after the same steps, over the rounds)\n", cs.front().name.c_str());

  // The own contenders' medians against CHOLMOD's fastest, figure by figure.
  auto best = [&](bool own, auto figure) {
    double b = 0;
    for (const Contender& c : cs)
      if (c.own == own && !c.step.empty() && (b == 0 || figure(c) < b)) b = figure(c);
    return b;
  };
  const auto per_fac = [](const Contender& c) { return median(c.per_factor); };
  const auto numeric = [](const Contender& c) { return median(c.numeric); };
  const auto factorize = [](const Contender& c) { return median(c.factorize); };
  const auto step = [](const Contender& c) { return median(c.step); };
  std::printf("\nratio own / CHOLMOD's fastest (below 0.5: the own kernel at least 2x faster)\n");
  std::printf("%-13s %9s %9s %9s %9s\n", "contender", "per fac", "numeric", "factorize", "step");
  for (const Contender& c : cs)
    if (c.own && !c.step.empty())
      std::printf("%-13s %9.3f %9.3f %9.3f %9.3f\n", c.name.c_str(), per_fac(c) / best(false, per_fac),
                  numeric(c) / best(false, numeric), factorize(c) / best(false, factorize), step(c) / best(false, step));
  const double speedup = best(false, per_fac) / best(true, per_fac);
  const auto least = [&](const Contender& c) { return smallest(c.per_factor); };
  std::printf("\nissue 26: CHOLMOD's fastest / the own kernel's fastest, per numeric factorisation: %.2fx (on the\n"
              "smallest times %.2fx) -> %s\n", speedup, best(false, least) / best(true, least),
              best(false, per_fac) > 0 && best(true, per_fac) > 0 ? (speedup >= 2 ? "keep the own kernel (>= 2x)"
                                                                                  : "delete the own kernel (< 2x)")
                                                                  : "no verdict (a contender has no factorisation)");
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench_supernodal: " << e.what() << "\n";
    return 1;
  }
}
