// SPDX-License-Identifier: MIT
// A warm step allocates nothing (issue 29): contacts, kinematics, the system and its factor
// reuse the memory of the steps before. This executable replaces the C allocator (glibc lets a
// program define malloc and its kin and reach the real ones as __libc_*), so that every heap
// allocation counts, Eigen's and the standard library's alike; counting is on only around the
// steps measured.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>

#include "dda/biaxial.h"
#include "dda/dda.h"
#include "dda/solver.h"
#include "dda/verification_scenes.h"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  count();
  void* p = __libc_memalign(alignment, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}

using namespace dda;

namespace {
// Heap allocations made by `steps` calls of `step` after `warmup` uncounted ones.
template <class Step>
long allocations_of(Step step, int warmup, int steps) {
  for (int k = 0; k < warmup; ++k) step();
  allocations = 0;
  counting = true;
  for (int k = 0; k < steps; ++k) step();
  counting = false;
  return allocations.load();
}
}  // namespace

TEST(StepAllocation, TheCounterSeesEveryKindOfAllocation) {
  allocations = 0;
  counting = true;
  auto* a = new std::vector<double>(100);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(40, 40);
  counting = false;
  EXPECT_EQ(allocations.load(), 3);  // the vector, its storage, Eigen's aligned storage
  delete a;
}

// Static grids of square blocks (bench_scaling's grid26 and grid101) on the default path of a
// small system, the block LDL^T. (Eigen's LDL^T, forced, and CHOLMOD, the default above
// kAutoCholmodUnknowns, allocate inside the library at every factorisation: Eigen permutes K
// into a fresh matrix, CHOLMOD solves into fresh dense arrays; their counts are printed.)
TEST(StepAllocation, AWarmStaticGridStepAllocatesNothing) {
  for (int side : {5, 10}) {
    World w(scenes::square_grid(side, side));
    ASSERT_LT(w.step().unknowns, kAutoCholmodUnknowns);
    const long n = allocations_of([&] { w.step(); }, 20, 50);
    std::printf("[measured] grid %dx%d (block LDL^T): %ld allocations in 50 warm steps\n", side, side, n);
    EXPECT_EQ(n, 0) << side;
  }
  for (LinearSolverKind solver : {LinearSolverKind::EigenLdlt, LinearSolverKind::CholmodSupernodal}) {
    Scene scene = scenes::square_grid(10, 10);
    scene.settings.linear_solver = solver;
    World w(scene);
    const long n = allocations_of([&] { w.step(); }, 20, 50);
    std::printf("[measured] grid 10x10 (%s): %.1f allocations a warm step\n", to_string(solver), n / 50.0);
  }
}

TEST(StepAllocation, AWarmPaperBoxStepAllocatesNothing) {
  // The paper's 50 grains in the 4-plate box, dynamic, under the consolidation's plate loads
  // (bench_scaling's paper_box): contacts open and close, the contact count changes.
  BiaxialConfig c;
  c.settings.mode = AnalysisMode::Dynamic;
  c.settings.time_step = c.settings.max_time_step = 1e-4;
  BiaxialTest test(c);
  auto step = [&] {
    test.set_servo_loads(c.consolidation_stress);
    test.world().step();
  };
  const long n = allocations_of(step, 300, 200);
  std::printf("[measured] paper_box: %ld allocations in 200 warm steps\n", n);
  EXPECT_EQ(n, 0);
}
