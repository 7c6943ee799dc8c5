// SPDX-License-Identifier: MIT
// The numeric factorisation of the CHOLMOD path (an update when that pays, else a full
// factorisation checked pivot by pivot) and the solves with a factor.
#ifdef DDA_HAVE_CHOLMOD

#include <algorithm>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "solver_internal.h"

namespace dda::solver_detail {

// Pivots of the equivalent LDL^T (L(k, k)^2 of an LL^T factor) of columns 0 .. count-1.
std::vector<double> factor_pivots(const cholmod_factor* L, int count) {
  std::vector<double> pivot(std::max(0, count));
  const double* x = static_cast<const double*>(L->x);
  if (L->is_super) {
    const int* super = static_cast<const int*>(L->super);
    const int* pi = static_cast<const int*>(L->pi);
    const int* px = static_cast<const int*>(L->px);
    for (size_t s = 0; s < L->nsuper; ++s) {
      const int k1 = super[s], k2 = super[s + 1], nsrow = pi[s + 1] - pi[s];
      for (int k = k1; k < k2 && k < count; ++k) {
        const double l = x[px[s] + static_cast<size_t>(k - k1) * nsrow + (k - k1)];
        pivot[k] = l * l;
      }
    }
  } else {  // simplicial: the diagonal comes first in each column
    const int* lp = static_cast<const int*>(L->p);
    for (int k = 0; k < count; ++k) pivot[k] = L->is_ll ? x[lp[k]] * x[lp[k]] : x[lp[k]];
  }
  return pivot;
}

// The numeric factorisation of K into f.L (analysed for K's pattern): a supernodal factor by
// factorize_supernodal on `threads` threads, a simplicial one by CHOLMOD. When K is not
// positive definite the supernodal factor is made again by cholmod_factorize, whose status and
// L->minor the caller diagnoses. SolverDiagnostics::own_supernodal_factorization = false makes every factor
// with cholmod_factorize: a diagnosis knob (other bits, the same answer to round-off).
// The BLAS runs on one thread (the factor's bits would depend on its thread count), or on
// SolverDiagnostics::factor_blas_threads, a measurement knob: cholmod_factorize's only
// parallelism is the BLAS's.
void numeric_factor(SolverState& sys, CholmodFactor& f, TaskSystem& tasks) {
  cholmod_common& c = f.common;
  cholmod_sparse A = view(sys.K);
  cholmod_factor* L = f.L;
  use_blas_threads(std::max(1, sys.diagnostics.factor_blas_threads));
  f.drop_copy_ahead();  // (it reads L->x, which this rewrites)
  if (L->is_super && !L->x && !f.give_values(sys.kept_value_arrays)) return;  // status says why
  if (L->is_super && sys.diagnostics.own_supernodal_factorization) {
    const SupernodalFactor own = supernodal_view(L);
    // (no plan: the analysis was made with own_supernodal_factorization off)
    if (f.plan.nsuper == 0) f.plan = plan_supernodal(own, sys.K.outerIndexPtr(), sys.K.innerIndexPtr());
    // The kernel's verdict in CHOLMOD's terms, L->minor (n: positive definite), as
    // cholmod_factorize leaves it; the simplicial copy carries it over.
    const int bad = factorize_supernodal(f.plan, sys.K.valuePtr(), own, tasks);
    L->minor = bad < 0 ? L->n : static_cast<size_t>(bad);
    if (bad < 0) {
      c.status = CHOLMOD_OK;
      return;
    }
  }
  cholmod_factorize(&A, L, &c);
}

void factor_cholmod(const World& world, const StepContext& ctx, SolverState& sys, bool allow_update) {
  if (!sys.cholmod) sys.cholmod = std::make_unique<CholmodFactor>(sys.supernodal_switch);
  CholmodFactor& f = *sys.cholmod;
  f.fresh_memory = sys.diagnostics.fresh_factor_memory;
  cholmod_common& c = f.common;
  if (!sys.grown_positions.empty()) {
    // K's pattern grew: the factor stays the factor of the recorded K, now placed in the new
    // pattern (zero on the new entries), so the new pairs' springs come in as updates. L's
    // symbolic analysis no longer covers K: the next full factorisation analyses first.
    if (f.valid) {
      std::vector<double> moved(static_cast<size_t>(sys.K.nonZeros()), 0.0);
      for (size_t q = 0; q < sys.grown_positions.size(); ++q) moved[sys.grown_positions[q]] = f.factored[q];
      f.factored = std::move(moved);  // (try_update sizes its zeroed scratch to K)
    }
    f.symbolic_covers_k = false;
    sys.grown_positions.clear();
  }
  f.last_rank = -1;
  f.last_path_work = -1;
  f.last_new_pairs = -1;
  f.last_conversion_seconds = -1;
  f.why_full = !allow_update ? "residual" : !sys.analysed || !f.valid ? "no factor" : "";
  if (allow_update && sys.analysed && f.valid && sys.diagnostics.low_rank_updates && try_update(world, ctx, sys)) {
    f.used_update = true;
    return;
  }
  if (!sys.analysed || !f.symbolic_covers_k) analyse_cholmod(world, sys, f);
  f.used_update = false;
  f.retire_copy();
  f.valid = false;
  const auto t0 = Clock::now();
  numeric_factor(sys, f, world.tasks());
  sys.factorization_seconds += seconds_since(t0);
  ++sys.factorizations;
  if (c.status < CHOLMOD_OK) throw_cholmod(world, c, "factorisation");
  const int n = static_cast<int>(f.L->n);
  // Columns 0 .. minor-1 of L are valid (minor = n when K is positive definite).
  const int minor = c.status == CHOLMOD_NOT_POSDEF ? static_cast<int>(f.L->minor) : n;
  const int bad = first_bad_pivot(factor_pivots(f.L, std::min(minor, n)), static_cast<const int*>(f.L->Perm),
                                  diagonal_of(sys.K), minor < n ? minor : -1);
  if (bad >= 0) throw_singular(world, sys, static_cast<const int*>(f.L->Perm)[bad]);
  f.factored.assign(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros());
  f.full_values = f.factored;
  f.springs = ctx.springs;
  f.stamp_step = world.step_count();
  f.stamp_attempt = ctx.report.attempts;
  f.stamp_pn = ctx.penalty;
  f.stamp_ks = ctx.shear_penalty;
  f.valid = true;
  f.start_copy_ahead(world.tasks(), sys.kept_copy_arrays);
}

// x = A^-1 b with A the matrix that factor L is of (b: one value per unknown; `what` names the
// solve in a SolverError).
Eigen::VectorXd solve_with_factor(const World& world, cholmod_factor* L, cholmod_common& c, const Eigen::VectorXd& b,
                                  const char* what) {
  use_blas_threads(1);  // solves with a supernodal factor use the BLAS
  cholmod_dense B;
  std::memset(&B, 0, sizeof B);
  B.nrow = B.d = B.nzmax = static_cast<size_t>(b.size());
  B.ncol = 1;
  B.x = const_cast<double*>(b.data());  // (cholmod_solve reads B only)
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_solve(CHOLMOD_A, L, &B, &c);
  if (!X) throw_cholmod(world, c, what);
  Eigen::VectorXd out = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(X->x), static_cast<int>(L->n));
  cholmod_free_dense(&X, &c);
  return out;
}

Eigen::VectorXd solve_cholmod(const World& world, SolverState& sys) {
  CholmodFactor& f = *sys.cholmod;
  return solve_with_factor(world, f.Lu ? f.Lu : f.L, f.common, sys.F, "solve");
}

}  // namespace dda::solver_detail

#endif  // DDA_HAVE_CHOLMOD
