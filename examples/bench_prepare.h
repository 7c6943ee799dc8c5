// SPDX-License-Identifier: MIT
// The benchmarks' shared preparation (bench_scaling, bench_supernodal): the biaxial scene at
// about N particles, its preparation (consolidated to equilibrium, warm-up steps) cached as a
// checkpoint, and one displacement-controlled loading step.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dda/biaxial.h"
#include "dda/scene_io.h"

namespace dda::bench {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The layout for about `target` particles: the paper's specimen at 50, else the paper's box
// filled with the diameter whose count is closest to the target.
inline SpecimenLayout layout_for(int target) {
  if (target == 50) return SpecimenLayout{};
  const double W = 0.100, H = 0.193;
  auto count = [](const SpecimenLayout& l) { return l.rows * l.long_row - l.rows / 2; };
  // Area per particle in the triangular stack: d^2 sin 60. Diameters on a 0.01 mm grid around
  // that guess; the closest count wins, ties go to the larger d (5,500 -> d = 2 mm exactly).
  const double d_guess = std::sqrt(W * H / (target * std::sqrt(3.0) / 2));
  SpecimenLayout best = layout_filling(W, H, d_guess);
  int best_count = -1;
  for (long k = std::lround(0.5e5 * d_guess); k <= std::lround(1.5e5 * d_guess); ++k) {
    const double d = k * 1e-5;
    const SpecimenLayout l = layout_filling(W, H, d);
    if (l.long_row < 2 || l.rows < 1) continue;
    if (best_count < 0 || std::abs(count(l) - target) <= std::abs(best_count - target)) {
      best = l;
      best_count = count(l);
    }
  }
  return best;
}

// The benchmarks' config at about `target` particles: layout_for(target), and the first and
// largest time step `time_step` (s; 0: the paper's 1e-3 s for its 20 mm grains scaled by d / 20 mm).
inline BiaxialConfig bench_config(int target, double time_step) {
  BiaxialConfig c;
  c.layout = layout_for(target);
  const double dt = time_step > 0 ? time_step : c.settings.max_time_step * c.layout.diameter / SpecimenLayout{}.diameter;
  c.settings.time_step = c.settings.max_time_step = dt;
  return c;
}

// The test of config `c` after its preparation: consolidated to equilibrium first when asked
// (BiaxialTest::consolidate), then `warmup` consolidation steps. With a `cache_dir` that state is
// read from (or written to) a checkpoint named by the particle count, the preparation and a
// hash of the scene file. Progress on stderr.
inline BiaxialTest make_test(const BiaxialConfig& c, bool consolidate, int warmup, const std::string& cache_dir) {
  using Clock = std::chrono::steady_clock;
  int particles = 0;
  const std::string scene_text = scene_to_json(biaxial_scene(c, &particles));
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a: the same on every platform
  for (unsigned char ch : scene_text) h = (h ^ ch) * 1099511628211ull;
  // (The consolidation's velocity ratio is not in the scene file: it goes into the name.)
  char how[48] = "";
  if (consolidate && c.consolidation_velocity_ratio > 0) std::snprintf(how, sizeof how, "dynamic%g_", c.consolidation_velocity_ratio);
  char name[192];
  std::snprintf(name, sizeof name, "/prepared_%d_%s%s%d_%016llx.bin", particles, consolidate ? "consolidated_" : "", how,
                warmup, static_cast<unsigned long long>(h));
  const std::string path = cache_dir.empty() ? "" : cache_dir + name;
  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary);
    if (in) {
      std::fprintf(stderr, "  N = %d: prepared state from %s\n", particles, path.c_str());
      return BiaxialTest::load_checkpoint(in);
    }
  }
  BiaxialTest test(c);
  const auto t0 = Clock::now();
  auto progress = [&](long step, double sigma1, double sigma3) {
    if (step % 50 == 0)
      std::fprintf(stderr, "  N = %d: consolidation step %ld, sigma1 %.1f kPa, sigma3 %.1f kPa, %.0f s\n", particles, step,
                   1e-3 * sigma1, 1e-3 * sigma3, std::chrono::duration<double>(Clock::now() - t0).count());
  };
  if (consolidate) {
    const int steps = test.consolidate([&](const BiaxialSample& s) { progress(s.step, s.sigma1, s.sigma3); });
    std::fprintf(stderr, "  N = %d: consolidated in %d steps, %.1f s\n", particles, steps,
                 std::chrono::duration<double>(Clock::now() - t0).count());
  } else {
    test.world().set_prescribed(test.top_plate(), 1 << kU0 | 1 << kR0, Vec6::Zero());
  }
  for (int k = 0; k < warmup; ++k) {
    test.set_servo_loads(c.consolidation_stress);
    test.world().step();
    progress(test.world().step_count(), test.sigma1(), test.sigma3());
  }
  if (!path.empty() && (consolidate || warmup > 10)) {
    std::filesystem::create_directories(cache_dir);
    std::ofstream out(path + ".part", std::ios::binary);
    test.save_checkpoint(out);
    out.close();
    if (!out) throw std::runtime_error("cannot write " + path);
    std::filesystem::rename(path + ".part", path);
  }
  return test;
}

// One displacement-controlled loading step (the way BiaxialTest::run_protocol drives them): the
// top plate moved down by `dz` (m) in the step, the side plates' servos at sigma3.
inline StepReport loading_step(BiaxialTest& test, double dz) {
  World& w = test.world();
  Vec6 r = Vec6::Zero();
  r[kV0] = -dz / w.time_step();
  w.set_prescribed(test.top_plate(), 1 << kU0 | 1 << kV0 | 1 << kR0, r);
  test.set_servo_loads(0);
  return w.step();
}

}  // namespace dda::bench
