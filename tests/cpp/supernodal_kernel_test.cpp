// SPDX-License-Identifier: MIT
// The supernodal kernel (libdda/src/solver/supernodal_factor.h) on a factor of its own type whose
// layout the test writes by hand, without CHOLMOD's analysis or factorisation: 16 unknowns in 4
// supernodes whose tree has two independent subtrees below the root,
//   S0 (columns 0-3) -> S1 (4-7) -> S3 (12-15) <- S2 (8-11),
// S0 also updating S3 (a descendant that is not a child), K given in another numbering than
// the factor's (a permutation). The kernel's private header is on this test's path when the
// engine links CHOLMOD (tests/cpp/CMakeLists.txt); skipped otherwise.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <cmath>
#include <cstdio>
#include <vector>

#include "dda/solver.h"
#include "dda/tasks.h"
#ifdef DDA_HAVE_CHOLMOD
#include "solver/supernodal_factor.h"
#endif

using namespace dda;

#ifdef DDA_HAVE_CHOLMOD
namespace {

constexpr int kN = 16;

// The hand-written layout and a K whose Cholesky factor has exactly its pattern: L0 with that
// pattern (a filled pattern: every two rows of a column meet in a later column) and K = P^T
// (L0 L0^T) P, so the factor of P K P^T is L0.
struct HandLayout {
  std::vector<int> super{0, 4, 8, 12, 16};
  std::vector<std::vector<int>> rows{{0, 1, 2, 3, 4, 6, 14},  // S0: below it, rows of S1 and S3
                                     {4, 5, 6, 7, 12, 14, 15},
                                     {8, 9, 10, 11, 12, 13},
                                     {12, 13, 14, 15}};
  std::vector<int> pi, px, s, perm;
  std::vector<double> x;
  Eigen::MatrixXd L0, Kf;  // in factor order: L0 and P K P^T = L0 L0^T
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> K;  // lower triangle, original numbering

  HandLayout() {
    pi.push_back(0);
    px.push_back(0);
    for (size_t k = 0; k + 1 < super.size(); ++k) {
      s.insert(s.end(), rows[k].begin(), rows[k].end());
      pi.push_back(static_cast<int>(s.size()));
      px.push_back(px.back() + static_cast<int>(rows[k].size()) * (super[k + 1] - super[k]));
    }
    x.assign(static_cast<size_t>(px.back()), 0.0);
    for (int k = 0; k < kN; ++k) perm.push_back((5 * k + 3) % kN);  // 5 is coprime with 16
    L0 = Eigen::MatrixXd::Zero(kN, kN);
    for (size_t k = 0; k + 1 < super.size(); ++k)
      for (int j = super[k]; j < super[k + 1]; ++j)
        for (int i : rows[k])
          if (i == j)
            L0(i, j) = 2.0 + 0.1 * j;
          else if (i > j)
            L0(i, j) = 0.4 * std::sin(1.0 + 7.0 * i + 3.0 * j);
    Kf = L0 * L0.transpose();
    std::vector<Eigen::Triplet<double, int>> t;
    for (int b = 0; b < kN; ++b)
      for (int a = b; a < kN; ++a)
        if (L0(a, b) != 0) {  // K's entries are the pattern of L's lower triangle
          const int r = perm[a], c = perm[b];
          t.emplace_back(std::max(r, c), std::min(r, c), Kf(a, b));
        }
    K.resize(kN, kN);
    K.setFromTriplets(t.begin(), t.end());
    K.makeCompressed();
  }
  SupernodalFactor factor() {
    SupernodalFactor f;
    f.n = kN;
    f.nsuper = static_cast<int>(super.size()) - 1;
    f.super = super.data();
    f.pi = pi.data();
    f.px = px.data();
    f.s = s.data();
    f.perm = perm.data();
    f.x = x.data();
    f.xsize = x.size();
    return f;
  }
  SupernodalPlan plan() { return plan_supernodal(factor(), K.outerIndexPtr(), K.innerIndexPtr()); }
  // K's value array with factor entry (a, a) of P K P^T shifted by `by`.
  std::vector<double> values_with_diagonal(int a, double by) const {
    std::vector<double> v(K.valuePtr(), K.valuePtr() + K.nonZeros());
    const int c = perm[a];
    for (int p = K.outerIndexPtr()[c]; p < K.outerIndexPtr()[c + 1]; ++p)
      if (K.innerIndexPtr()[p] == c) v[p] += by;
    return v;
  }
};

// L as a dense matrix (factor order), read from the factor's supernodal blocks.
Eigen::MatrixXd dense(const SupernodalFactor& f) {
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(f.n, f.n);
  for (int k = 0; k < f.nsuper; ++k)
    for (int jj = 0; jj < f.columns(k); ++jj)
      for (int q = jj; q < f.rows(k); ++q)
        L(f.s[f.pi[k] + q], f.super[k] + jj) = f.x[f.px[k] + static_cast<size_t>(jj) * f.rows(k) + q];
  return L;
}

class SupernodalKernel : public ::testing::Test {
 protected:
  void SetUp() override { use_blas_threads(1); }  // (the kernel's contract)
  HandLayout h;
};

}  // namespace

// The tree and the update lists follow from the layout alone: S1 is S0's parent (S0's first row
// below its columns, 4, is S1's), S3 the parent of S1 and S2; S3 takes the updates of S0 (row
// 14), S1 (rows 12, 14, 15) and S2 (rows 12, 13), ascending.
TEST_F(SupernodalKernel, PlansTheTreeAndUpdatesOfAHandWrittenLayout) {
  const SupernodalPlan plan = h.plan();
  EXPECT_EQ(plan.n, kN);
  EXPECT_EQ(plan.nsuper, 4);
  EXPECT_EQ(plan.parent, (std::vector<int>{1, 3, 3, -1}));
  EXPECT_EQ(plan.update_begin, (std::vector<int>{0, 0, 1, 1, 4}));
  EXPECT_EQ(plan.update_from, (std::vector<int>{0, 0, 1, 2}));
  EXPECT_EQ(plan.update_row, (std::vector<int>{4, 6, 4, 4}));     // the place of the first row inside
  EXPECT_EQ(plan.update_inside, (std::vector<int>{2, 1, 3, 2}));  // how many rows inside
  EXPECT_EQ(plan.entry_begin.back(), h.K.nonZeros()) << "every entry of K placed";
  EXPECT_EQ(plan.update_buffer, 9u);  // S1 into S3: 3 x 3
}

// L L^T = P K P^T to round-off, and L is L0 (the Cholesky factor with a positive diagonal is
// unique), on one thread and on three.
TEST_F(SupernodalKernel, FactorTimesItsTransposeIsK) {
  const SupernodalPlan plan = h.plan();
  for (int threads : {1, 3}) {
    SCOPED_TRACE(threads);
    ThreadPool pool(threads);
    std::fill(h.x.begin(), h.x.end(), 7.0);  // (every value of the factor is written)
    ASSERT_EQ(factorize_supernodal(plan, h.K.valuePtr(), h.factor(), pool), -1);
    const Eigen::MatrixXd L = dense(h.factor());
    const double residual = (L * L.transpose() - h.Kf).cwiseAbs().maxCoeff() / h.Kf.cwiseAbs().maxCoeff();
    const double from_l0 = (L - h.L0).cwiseAbs().maxCoeff() / h.L0.cwiseAbs().maxCoeff();
    std::printf("[measured] %d threads: max |L L^T - K| / max |K| = %.2e, max |L - L0| / max |L0| = %.2e\n", threads,
                residual, from_l0);
    EXPECT_LT(residual, 1e-12);
    EXPECT_LT(from_l0, 1e-12);
    // the upper triangles of the diagonal blocks are not L's: zero
    for (int k = 0; k < 4; ++k)
      for (int jj = 0; jj < 4; ++jj)
        for (int q = 0; q < jj; ++q) EXPECT_EQ(h.x[h.px[k] + jj * h.rows[k].size() + q], 0.0);
  }
}

// A diagonal entry of P K P^T made negative enough: the leading block before its column is
// L0's (positive definite), so the kernel returns that column, in S1 (below S0, which updated
// it) and in the root S3 (after three descendants' updates); the SPD K again gives -1.
TEST_F(SupernodalKernel, ReturnsTheColumnWhereASupernodeIsNotPositiveDefinite) {
  const SupernodalPlan plan = h.plan();
  for (int threads : {1, 3}) {
    ThreadPool pool(threads);
    for (int column : {5, 13, 0}) {
      SCOPED_TRACE(testing::Message() << threads << " threads, column " << column);
      const std::vector<double> values = h.values_with_diagonal(column, -100.0);
      EXPECT_EQ(factorize_supernodal(plan, values.data(), h.factor(), pool), column);
      EXPECT_EQ(factorize_supernodal(plan, h.K.valuePtr(), h.factor(), pool), -1) << "the SPD K again";
    }
  }
}

// S0 -> S1 and S2 are independent: on three threads they may run at once and S3 gathers their
// updates whichever finishes first, always in the same order, so the bits are one thread's.
TEST_F(SupernodalKernel, ThreeThreadsGiveTheBitsOfOne) {
  const SupernodalPlan plan = h.plan();
  ThreadPool one(1);
  ASSERT_EQ(factorize_supernodal(plan, h.K.valuePtr(), h.factor(), one), -1);
  const std::vector<double> bits = h.x;
  ThreadPool three(3);
  int same = 0;
  for (int k = 0; k < 20; ++k) {
    std::fill(h.x.begin(), h.x.end(), 0.0);
    ASSERT_EQ(factorize_supernodal(plan, h.K.valuePtr(), h.factor(), three), -1);
    same += h.x == bits;
  }
  EXPECT_EQ(same, 20);
}

// The simplicial LDL^T that the low-rank updates work on: D(j) = L(j,j)^2 and L(i,j) / L(j,j),
// bit for bit, each column at its diagonal's place in x, and L D L^T = P K P^T.
TEST_F(SupernodalKernel, SimplicialLdlIsTheSameFactor) {
  const SupernodalPlan plan = h.plan();
  ThreadPool one(1);
  ASSERT_EQ(factorize_supernodal(plan, h.K.valuePtr(), h.factor(), one), -1);
  const Eigen::MatrixXd L = dense(h.factor());
  std::vector<int> p(kN + 1, -1), nz(kN, -1), li(h.x.size(), -1);
  std::vector<double> lx(h.x.size(), 0.0);
  write_simplicial_ldl(h.factor(), p.data(), nz.data(), li.data(), lx.data());
  EXPECT_EQ(p[kN], static_cast<int>(h.x.size()));
  Eigen::MatrixXd unit = Eigen::MatrixXd::Identity(kN, kN);
  Eigen::VectorXd d(kN);
  int entries = 0;
  for (int j = 0; j < kN; ++j) {
    ASSERT_EQ(li[p[j]], j);
    d[j] = lx[p[j]];
    EXPECT_EQ(d[j], L(j, j) * L(j, j));
    for (int t = 1; t < nz[j]; ++t) {
      const int i = li[p[j] + t];
      unit(i, j) = lx[p[j] + t];
      EXPECT_EQ(unit(i, j), L(i, j) / L(j, j));
    }
    entries += nz[j];
  }
  EXPECT_EQ(entries, 7 * 4 - 6 + 7 * 4 - 6 + 6 * 4 - 6 + 4 * 4 - 6) << "L's lower triangle";
  const double residual =
      (unit * d.asDiagonal() * unit.transpose() - h.Kf).cwiseAbs().maxCoeff() / h.Kf.cwiseAbs().maxCoeff();
  EXPECT_LT(residual, 1e-12);
}
#else
TEST(SupernodalKernel, NeedsCholmod) { GTEST_SKIP() << "built without CHOLMOD"; }
#endif  // DDA_HAVE_CHOLMOD
