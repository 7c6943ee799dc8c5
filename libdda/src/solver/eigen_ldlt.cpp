// SPDX-License-Identifier: MIT
// The Eigen path: SimplicialLDLT with AMD ordering, analysed once per pattern and factorised at
// every solve, its pivots checked.
#include <cstdio>
#include <vector>

#include "solver_internal.h"

namespace dda::solver_detail {

void factor_ldlt(const World& world, SolverState& sys) {
  if (!sys.analysed) {
    const auto t0 = Clock::now();
    sys.ldlt.analyzePattern(sys.K);
    sys.analysed = true;
    sys.factorizations_since_analysis = 0;
    ++sys.analyses;
    sys.analyse_seconds = seconds_since(t0);
  }
  const bool fresh_analysis = sys.factorizations_since_analysis == 0;
  sys.ldlt.factorize(sys.K);
  ++sys.factorizations;
  ++sys.factorizations_since_analysis;
  if (fresh_analysis) {
    // matrixL() is only valid once a factorisation exists (Eigen asserts so in debug builds;
    // found by the fuzz build, which keeps assertions on).
    sys.factor_nonzeros = static_cast<double>(sys.ldlt.matrixL().nestedExpression().nonZeros());
    if (sys.diagnostics.trace_solver)
      std::fprintf(stderr, "libdda solver: step %ld analysis (ldlt, AMD): n %d, nnz(K) %ld, nnz(L) %.0f, %.4f s\n",
                   world.step_count(), sys.unknowns, static_cast<long>(sys.K.nonZeros()), sys.factor_nonzeros,
                   sys.analyse_seconds);
  }
  // Locate a (near-)zero or negative pivot: K must be positive definite. Eigen stops at an
  // exactly zero pivot (info() != Success); the pivots before it are valid.
  const Eigen::VectorXd& piv = sys.ldlt.vectorD();
  const auto& p = sys.ldlt.permutationP().indices();  // original j is at position p[j]
  std::vector<int> orig(static_cast<size_t>(p.size()));
  for (Eigen::Index j = 0; j < p.size(); ++j) orig[p[j]] = static_cast<int>(j);
  const int bad = first_bad_pivot(std::vector<double>(piv.data(), piv.data() + piv.size()), orig.data(),
                                  diagonal_of(sys.K), -1);
  if (sys.ldlt.info() != Eigen::Success || bad >= 0) throw_singular(world, sys, bad >= 0 ? orig[bad] : -1);
}

}  // namespace dda::solver_detail
