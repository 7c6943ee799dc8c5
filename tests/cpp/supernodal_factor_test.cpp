// SPDX-License-Identifier: MIT
// The engine's own numeric supernodal factorisation (libdda/src/solver/supernodal_factor.h),
// through the solver it serves: CHOLMOD's analysis made supernodal at any size (a supernodal
// switch of 0), the factor made by factorize_supernodal (SolverDiagnostics::
// own_supernodal_factorization = true, the default) or by cholmod_factorize (false).
// The kernel is also called directly (its private header, which tests/cpp/CMakeLists.txt puts
// on this test's path when the engine links CHOLMOD) on CHOLMOD's analysis of a matrix of known
// structure (supernodal_kernel_test.cpp tests it on factors it lays out itself). Skipped when
// the engine is built without CHOLMOD.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "assemble_block.h"
#include "assemble_contact.h"
#include "dda/biaxial.h"
#include "dda/dda.h"
#include "stage_fixtures.h"
#include "solver/linear_solve.h"
#ifdef DDA_HAVE_CHOLMOD
#include "solver/solver_internal.h"
#include "solver/supernodal_cholmod.h"
#include "solver/supernodal_factor.h"
#endif

using namespace dda;

namespace {

// 300-odd grains of 8 mm in the paper's box after 5 consolidation steps (closed contacts, so a
// coupled system), and the next step's contacts detected into ctx as World::step has them
// before the open-close loop.
BiaxialTest consolidated_specimen(StepContext& ctx) {
  BiaxialConfig config;
  config.layout = layout_filling(0.100, 0.193, 0.008);
  config.layout.closed_lattice = false;
  BiaxialTest test{config};
  press_plates(test);
  World& world = test.world();
  detect_next_step(world, ctx);
  return test;
}

struct Solution {
  Eigen::VectorXd x;  // every unknown, in the solver's numbering
  long supernodes = 0;
  bool supernodal = false;
};

// One fresh solve of ctx's contacts over every candidate pair, with a supernodal factor made by
// the engine's kernel (own) or by cholmod_factorize, on world's Settings::threads.
Solution solve(World& world, const StepContext& ctx, bool own) {
  SolverState sys(LinearSolverKind::CholmodSupernodal);
  sys.diagnostics.own_supernodal_factorization = own;
  sys.supernodal_switch = 0;  // supernodal at any size
  StepContext c = ctx;
  build_system_pattern(world, c, sys);
  assemble_block(world, c);
  load_block_terms(world, c, sys);
  assemble_contact(world, c, sys);
  EXPECT_LT(linear_solve(world, c, sys), 1e-12);
  Solution s;
  s.x.resize(sys.unknowns);
  for (size_t i = 0; i < sys.dof_index.size(); ++i)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[i][a] >= 0) s.x[sys.dof_index[i][a]] = c.d[i][a];
  s.supernodes = sys.supernodes;
  s.supernodal = sys.supernodal;
  return s;
}

// FNV-1a over the solution's bytes: printed, so that a change of the kernel's BLAS and LAPACK
// bindings can be checked to keep the bits.
uint64_t bits_of(const Eigen::VectorXd& x) {
  uint64_t h = 14695981039346656037ull;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    unsigned char b[sizeof(double)];
    const double v = x[i];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char byte : b) h = (h ^ byte) * 1099511628211ull;
  }
  return h;
}

class SupernodalFactorization : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  }
};

}  // namespace

// The kernel's answer is cholmod_factorize's to round-off. Both are the same left-looking
// supernodal Cholesky of the same analysis (the same ordering, the same supernodes) and differ
// only in the order in which descendants' updates are summed, so each factor is backward
// stable and the two solutions differ by a few units of round-off amplified by K's condition
// (a few 1e-15 of the largest |d| here). 1e-12 of the largest |d| leaves room for a
// different BLAS, and a wrong factor entry (a lost or doubled update, a misplaced scatter)
// is orders of magnitude above it.
TEST_F(SupernodalFactorization, SolutionIsCholmodFactorizesToRoundOff) {
  StepContext ctx;
  BiaxialTest test = consolidated_specimen(ctx);
  World& world = test.world();
  const Solution own = solve(world, ctx, true);
  const Solution cholmod = solve(world, ctx, false);
  ASSERT_TRUE(own.supernodal);
  ASSERT_TRUE(cholmod.supernodal);
  ASSERT_EQ(own.x.size(), cholmod.x.size());
  ASSERT_GT(own.supernodes, 100) << "too few supernodes to exercise the descendants' updates";
  const double scale = cholmod.x.cwiseAbs().maxCoeff();
  const double differ = (own.x - cholmod.x).cwiseAbs().maxCoeff() / scale;
  std::printf("[measured] %d unknowns, %ld supernodes; largest |own - cholmod_factorize| / largest |d| = %.2e; "
              "own solution bits %016llx\n",
              static_cast<int>(own.x.size()), own.supernodes, differ, static_cast<unsigned long long>(bits_of(own.x)));
  EXPECT_GT(scale, 0);
  EXPECT_LT(differ, 1e-12);
}

// Settings::threads shares the independent subtrees between threads; each supernode
// takes its descendants' updates in a fixed order, so 2 threads give the bits of 1, whichever
// thread finishes first (repeated to vary the schedule).
TEST_F(SupernodalFactorization, BitsDoNotDependOnThreads) {
  StepContext ctx;
  BiaxialTest test = consolidated_specimen(ctx);
  World& world = test.world();
  world.set_threads(1);
  const Solution one = solve(world, ctx, true);
  ASSERT_GT(one.supernodes, 100) << "too few supernodes for the threads to share";
  world.set_threads(2);
  int same = 0;
  for (int k = 0; k < 8; ++k) same += solve(world, ctx, true).x == one.x;
  world.set_threads(1);
  std::printf("[measured] %ld supernodes: 2 threads give the bits of 1 in %d of 8 solves\n", one.supernodes, same);
  EXPECT_EQ(same, 8);
}

// A system that is not positive definite through the kernel and through cholmod_factorize:
// LinearSolve.SingularSystemDiagnosisThroughEachFactorisation (linear_solve_test.cpp).

#ifdef DDA_HAVE_CHOLMOD
namespace {

// The lower triangle of the 5-point Laplacian of a g x g grid (SPD), CSC with int indices, and
// CHOLMOD's supernodal analysis of it (forced supernodal; CHOLMOD's default ordering).
struct GridSystem {
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> K;
  cholmod_common c{};
  cholmod_factor* L = nullptr;
  explicit GridSystem(int g) {
    const int n = g * g;
    std::vector<Eigen::Triplet<double, int>> t;
    for (int y = 0; y < g; ++y)
      for (int x = 0; x < g; ++x) {
        const int i = y * g + x;
        t.emplace_back(i, i, 4.0);
        if (x + 1 < g) t.emplace_back(i + 1, i, -1.0);
        if (y + 1 < g) t.emplace_back(i + g, i, -1.0);
      }
    K.resize(n, n);
    K.setFromTriplets(t.begin(), t.end());
    K.makeCompressed();
    cholmod_start(&c);
    c.print = 0;
    c.supernodal = CHOLMOD_SUPERNODAL;
    cholmod_sparse A = view(K.valuePtr());
    L = cholmod_analyze(&A, &c);
  }
  ~GridSystem() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
  // K's pattern with `values` (K's value array or one of its size), lower triangle stored.
  cholmod_sparse view(double* values) {
    return solver_detail::lower_triangle_view(static_cast<size_t>(K.rows()), static_cast<size_t>(K.nonZeros()),
                                              K.outerIndexPtr(), K.innerIndexPtr(), values);
  }
  std::vector<double> factor_values() const {
    const double* x = static_cast<const double*>(L->x);
    return std::vector<double>(x, x + L->xsize);
  }
};

}  // namespace

// factorize_supernodal against cholmod_factorize on the same analysis, entry by entry of L:
// the same method summing descendants' updates in another order, so the factors agree to a
// few units of round-off of this well-conditioned matrix (measured below 1e-15 of the largest
// |L|; 1e-13 allows a different BLAS). On 2 and 3 threads the kernel gives the bits of 1.
TEST_F(SupernodalFactorization, KernelFactorIsCholmodFactorizesAndThreadIndependent) {
  GridSystem sys(40);
  ASSERT_NE(sys.L, nullptr);
  ASSERT_TRUE(sys.L->is_super);
  use_blas_threads(1);
  cholmod_sparse A = sys.view(sys.K.valuePtr());
  ASSERT_TRUE(cholmod_factorize(&A, sys.L, &sys.c));
  ASSERT_EQ(sys.c.status, CHOLMOD_OK);
  const std::vector<double> reference = sys.factor_values();
  const SupernodalFactor L = supernodal_view(sys.L);
  const SupernodalPlan plan = plan_supernodal(L, sys.K.outerIndexPtr(), sys.K.innerIndexPtr());
  ASSERT_GT(plan.nsuper, 100) << "too few supernodes for the threads to share";
  std::fill(L.x, L.x + L.xsize, 0.0);
  ThreadPool one_thread(1);
  EXPECT_EQ(factorize_supernodal(plan, sys.K.valuePtr(), L, one_thread), -1);
  const std::vector<double> one = sys.factor_values();
  double differ = 0, scale = 0;
  for (size_t k = 0; k < one.size(); ++k) {
    differ = std::max(differ, std::abs(one[k] - reference[k]));
    scale = std::max(scale, std::abs(reference[k]));
  }
  int same = 0;
  for (int threads : {2, 2, 2, 2, 3}) {
    ThreadPool pool(threads);
    EXPECT_EQ(factorize_supernodal(plan, sys.K.valuePtr(), L, pool), -1);
    same += sys.factor_values() == one;
  }
  std::printf("[measured] grid Laplacian: %d unknowns, %d supernodes, %zu factor values; largest |own - "
              "cholmod_factorize| / largest |L| = %.2e; 2 and 3 threads give the bits of 1 in %d of 5\n",
              plan.n, plan.nsuper, one.size(), differ / scale, same);
  EXPECT_GT(scale, 0);
  EXPECT_LT(differ / scale, 1e-13);
  EXPECT_EQ(same, 5);
}

// One diagonal entry made negative: the leading block of the permuted matrix before that
// column is a principal submatrix of the SPD Laplacian, so the first pivot that fails is that
// column's (factor order). The kernel returns it, as cholmod_factorize reports it in L->minor,
// on one thread and on two.
TEST_F(SupernodalFactorization, KernelReportsTheFirstColumnThatIsNotPositiveDefinite) {
  GridSystem sys(40);
  ASSERT_NE(sys.L, nullptr);
  ASSERT_TRUE(sys.L->is_super);
  use_blas_threads(1);
  const int n = static_cast<int>(sys.L->n), culprit = n / 2 + 7;
  std::vector<double> values(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros());
  values[sys.K.outerIndexPtr()[culprit]] = -4.0;  // (the diagonal is first in its sorted column)
  ASSERT_EQ(sys.K.innerIndexPtr()[sys.K.outerIndexPtr()[culprit]], culprit);
  const int* perm = static_cast<const int*>(sys.L->Perm);
  const int expected = static_cast<int>(std::find(perm, perm + n, culprit) - perm);
  cholmod_sparse A = sys.view(values.data());
  cholmod_factorize(&A, sys.L, &sys.c);
  EXPECT_EQ(sys.c.status, CHOLMOD_NOT_POSDEF);
  EXPECT_EQ(static_cast<int>(sys.L->minor), expected);
  const SupernodalFactor L = supernodal_view(sys.L);
  const SupernodalPlan plan = plan_supernodal(L, sys.K.outerIndexPtr(), sys.K.innerIndexPtr());
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    ThreadPool pool(threads);
    EXPECT_EQ(factorize_supernodal(plan, values.data(), L, pool), expected);
    EXPECT_EQ(factorize_supernodal(plan, sys.K.valuePtr(), L, pool), -1) << "the SPD matrix again";
  }
  std::printf("[measured] diagonal %d of %d made negative: factor column %d reported by both\n", culprit, n, expected);
}
#endif  // DDA_HAVE_CHOLMOD
