// SPDX-License-Identifier: MIT
// What bench_scaling measures of each scene or size, and how it prints it: the samples of the
// timed steps (StepReport's stage times, iterations, contacts), their medians (SizeResult), the
// table, and the JSON record of a size.
#pragma once

#include <sys/resource.h>
#include <time.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_prepare.h"
#include "dda/world.h"

namespace dda::bench {

// CPU time of the whole process (all threads, s): less sensitive than wall time to other jobs
// sharing the machine.
inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Peak resident memory of the process so far (MB).
inline double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: kilobytes
}

// One entry per timed step: its wall and CPU time (s), every stage of StepReport::times (s),
// its open-close iterations, attempts and contacts.
struct StageSamples {
  std::vector<double> total, cpu, broad, detect, pattern, ablock, acontact, factorize, solve, open_close, update;
  std::vector<double> iterations, total_iterations, attempts, contacts, closed;
  int unconverged = 0, cut = 0;  // steps accepted unconverged; steps that needed more than one attempt
  void add(const StepReport& r, double wall, double cpu_s) {
    total.push_back(wall);
    cpu.push_back(cpu_s);
    broad.push_back(r.times.broad_phase);
    detect.push_back(r.times.contact_detect);
    pattern.push_back(r.times.pattern);
    ablock.push_back(r.times.assemble_block);
    acontact.push_back(r.times.assemble_contact);
    factorize.push_back(r.times.factorize);
    solve.push_back(r.times.solve);
    open_close.push_back(r.times.open_close);
    update.push_back(r.times.update);
    iterations.push_back(r.open_close_iterations);
    total_iterations.push_back(r.total_iterations);
    attempts.push_back(r.attempts);
    contacts.push_back(r.contacts);
    closed.push_back(r.contacts - r.open);
    unconverged += !r.converged;
    cut += r.attempts > 1;
  }
};

// One size or named scene: what it is, and the medians over its timed steps (s, counts).
struct SizeResult {
  std::string name;  // the named scene (--scenes), empty for a biaxial size
  int target = 0, particles = 0, unknowns = 0;
  double diameter = 0;
  int steps = 0;
  double step = 0, mean_step = 0, cpu = 0, factor_per_iteration = 0, mem_mb = 0, build_seconds = 0;
  double broad = 0, detect = 0, pattern = 0, ablock = 0, acontact = 0, factorize = 0, solve = 0, open_close = 0, update = 0;
  double iterations = 0, total_iterations = 0, attempts = 0, contacts = 0, closed = 0;
  int pattern_reused = 0, pattern_growths = 0, unconverged = 0, cut = 0;
  std::uint64_t hash = 0;  // World::state_hash() after the timed steps (run-to-run determinism)
  std::vector<double> row_settlement;  // a grid's: each row's mean downward move of its centroids (m), bottom first
  std::string note;
};

// Runs one step (`step()` returns its StepReport), timed by the wall and the process CPU clock,
// into s (its wall and CPU time are then s.total.back() and s.cpu.back(), s) and res (unknowns,
// pattern reuses and growths); returns its report.
template <class Step>
StepReport timed_step(Step&& step, StageSamples& s, SizeResult& res) {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  const StepReport r = step();
  s.add(r, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), cpu_seconds() - c0);
  res.unknowns = r.unknowns;
  res.pattern_reused += r.pattern_reused;
  res.pattern_growths += r.pattern_growths;
  return r;
}

// The items of a comma-separated list ("50,500" -> {"50", "500"}), empty ones left out; throws
// std::invalid_argument when none is left.
inline std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  if (out.empty()) throw std::invalid_argument(s);
  return out;
}

// A comma-separated list of integers from lo to hi ("1,2" -> {1, 2}); throws
// std::invalid_argument on anything else.
inline std::vector<int> parse_counts(const std::string& s, long lo, long hi) {
  std::vector<int> out;
  for (const std::string& item : split_list(s)) {
    size_t used = 0;
    const long n = std::stol(item, &used);
    if (used != item.size() || n < lo || n > hi) throw std::invalid_argument(item);
    out.push_back(static_cast<int>(n));
  }
  return out;
}

// Fills res's medians (and means, counts, the state hash of `world`, the peak memory) from s.
inline void summarise(const StageSamples& s, const World& world, SizeResult& res) {
  res.hash = world.state_hash();
  res.unconverged = s.unconverged;
  res.cut = s.cut;
  for (double t : s.total) res.mean_step += t / s.total.size();
  res.steps = static_cast<int>(s.total.size());
  res.step = median(s.total);
  res.cpu = median(s.cpu);
  res.broad = median(s.broad);
  res.detect = median(s.detect);
  res.pattern = median(s.pattern);
  res.ablock = median(s.ablock);
  res.acontact = median(s.acontact);
  res.factorize = median(s.factorize);
  res.solve = median(s.solve);
  res.open_close = median(s.open_close);
  res.update = median(s.update);
  res.iterations = median(s.iterations);
  res.total_iterations = median(s.total_iterations);
  res.attempts = median(s.attempts);
  res.contacts = median(s.contacts);
  res.closed = median(s.closed);
  double f = 0, it = 0;
  for (size_t k = 0; k < s.factorize.size(); ++k) {
    f += s.factorize[k];
    it += s.total_iterations[k];
  }
  res.factor_per_iteration = it > 0 ? f / it : 0;
  res.mem_mb = peak_rss_mb();
}

// The table of every result, medians over the timed steps; s/1%eps from `strain_per_step`.
inline void print_table(const std::vector<SizeResult>& results, double strain_per_step) {
  std::printf("\n%-10s %7s %7s %7s %6s %6s %4s | %8s %8s %8s | %7s %7s %7s %7s %7s %8s %7s %7s %7s | %6s %7s %8s %7s\n",
              "scene", "N", "unknwns", "contcts", "closed", "steps", "cuts", "step ms", "mean ms", "cpu ms", "broad", "detect",
              "pattern", "asm_blk", "asm_con", "factor", "solve", "op_cl", "update", "iters", "fac/it", "s/1%eps", "rss MB");
  for (const SizeResult& r : results) {
    const double ms = 1e3;
    std::printf("%-10s %7d %7d %7.0f %6.0f %6d %4d | %8.3f %8.3f %8.3f | %7.3f %7.3f %7.3f %7.3f %7.3f %8.3f %7.3f %7.3f "
                "%7.3f | %6.1f %7.3f %8.1f %7.0f\n",
                r.name.empty() ? "biaxial" : r.name.c_str(), r.particles, r.unknowns, r.contacts, r.closed, r.steps, r.cut,
                ms * r.step, ms * r.mean_step, ms * r.cpu, ms * r.broad, ms * r.detect, ms * r.pattern, ms * r.ablock,
                ms * r.acontact, ms * r.factorize, ms * r.solve, ms * r.open_close, ms * r.update, r.total_iterations,
                ms * r.factor_per_iteration, r.mean_step * 0.01 / strain_per_step, r.mem_mb);
  }
  std::printf("(milliseconds but s/1%%eps; medians over the timed steps but mean ms; N = blocks of a named scene, particles of a biaxial size;\n"
              " step = wall time, cpu = process CPU time of the step;\n"
              " cuts = timed steps redone at a smaller dt (more than one attempt), whose time the mean carries;\n"
              " stage times are wall times from StepReport::times; iters = open-close solves per step over all attempts;\n"
              " fac/it = factorisation ms per solve; s/1%%eps = mean step time x %.0f loading steps per 1 %% axial strain;\n"
              " rss = peak resident memory of the process so far)\n",
              0.01 / strain_per_step);
}

// The JSON record of one result (the keys scripts/results_performance.py reads).
inline nlohmann::json size_json(const SizeResult& r) {
  nlohmann::json j = {{"particles", r.particles}, {"diameter", r.diameter}, {"unknowns", r.unknowns},
                      {"contacts", r.contacts}, {"closed", r.closed}, {"steps", r.steps},
                      {"step_seconds", r.step}, {"mean_step_seconds", r.mean_step}, {"cut_steps", r.cut},
                      {"step_cpu_seconds", r.cpu}, {"broad_phase", r.broad}, {"contact_detect", r.detect},
                      {"pattern", r.pattern}, {"assemble_block", r.ablock}, {"assemble_contact", r.acontact},
                      {"factorize", r.factorize}, {"solve", r.solve}, {"open_close", r.open_close}, {"update", r.update},
                      {"open_close_iterations", r.iterations}, {"total_iterations", r.total_iterations},
                      {"factorize_per_solve", r.factor_per_iteration}, {"pattern_reused_steps", r.pattern_reused},
                      {"pattern_growths", r.pattern_growths}, {"peak_rss_mb", r.mem_mb}, {"state_hash", r.hash},
                      {"unconverged_steps", r.unconverged}, {"note", r.note}};
  if (!r.name.empty()) j["scene"] = r.name;
  if (!r.row_settlement.empty()) j["row_settlement_m"] = r.row_settlement;
  return j;
}

}  // namespace dda::bench
