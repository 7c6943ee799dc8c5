// SPDX-License-Identifier: MIT
// The solve's entry points (linear_solve.h): factorise K on the path the system runs with
// (refactorising when an updated factor solves worse than a fresh one), solve, check the
// residual and the result, and write the unknowns into the displacement.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "dda/errors.h"
#include "block_cholesky.h"
#include "solver_internal.h"

namespace dda {
using namespace solver_detail;

namespace {
// An updated factor is kept when its solve's relative residual is below this or within 100x
// of the last fresh factor's.
constexpr double kUpdateResidualFloor = 1e-12;
}  // namespace

namespace solver_detail {
// The free unknowns x (one per unknown) into ctx.d; prescribed entries are left as they are.
void write_unknowns(const SolverState& sys, const Eigen::VectorXd& x, StepContext& ctx) {
  for (size_t i = 0; i < sys.dof_index.size(); ++i)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[i][a] >= 0) ctx.d[i][a] = x[sys.dof_index[i][a]];
}
}  // namespace solver_detail

double solve_residual(SolverState& sys) {
  if (sys.unknowns == 0) return 0;
  Eigen::VectorXd& r = sys.residual_vector;
  r.noalias() = sys.K.selfadjointView<Eigen::Lower>() * sys.solution;
  r -= sys.F;
  const double fn = sys.F.norm();
  return fn > 0 ? r.norm() / fn : r.norm();
}

namespace {
// sys.solution = K^-1 F with the factor in sys, and (when `wanted`) its relative residual.
const Eigen::VectorXd& solve_with_current_factor(const World& world, SolverState& sys, bool use_cholmod, bool wanted,
                                                 double& residual) {
  Eigen::VectorXd& x = sys.solution;
#ifdef DDA_HAVE_CHOLMOD
  if (use_cholmod) x = solve_cholmod(world, sys);
#else
  (void)world;
#endif
  if (sys.active == LinearSolverKind::BlockCholesky) solve_blocks(sys, x);
  else if (!use_cholmod) x = sys.ldlt.solve(sys.F);
  residual = wanted ? solve_residual(sys) : std::numeric_limits<double>::quiet_NaN();
  return x;
}

void finish_solve(const World& world, const SolverState& sys, const Eigen::VectorXd& x, StepContext& ctx) {
  write_unknowns(sys, x, ctx);
  if (!x.allFinite()) {
    throw SolverError("non-finite displacement in the solve at step " + std::to_string(world.step_count()),
                      world.step_count());
  }
}

bool uses_cholmod(const SolverState& sys) {
#ifdef DDA_HAVE_CHOLMOD
  return sys.active == LinearSolverKind::CholmodSupernodal;
#else
  (void)sys;
  return false;
#endif
}
}  // namespace

double linear_solve(const World& world, StepContext& ctx, SolverState& sys, Residual wanted) {
  ctx.d = ctx.prescribed_d;
  if (sys.unknowns == 0) return 0;
  double residual = 0;
  for (bool allow_update = true;; allow_update = false) {
    auto t0 = Clock::now();
    if (!sys.analysed) {
      sys.active = resolved_solver(sys, sys.unknowns);
      if (sys.active != LinearSolverKind::CholmodSupernodal) sys.cholmod.reset();
      if (sys.active != LinearSolverKind::BlockCholesky) sys.blocks.reset();
    }
    const bool use_cholmod = uses_cholmod(sys);
#ifdef DDA_HAVE_CHOLMOD
    if (use_cholmod) factor_cholmod(world, ctx, sys, allow_update);
#else
    (void)allow_update;
#endif
    if (sys.active == LinearSolverKind::BlockCholesky) factor_blocks(world, sys);
    else if (!use_cholmod) factor_ldlt(world, sys);
    const double factor_s = seconds_since(t0);
    ctx.report.times.factorize += factor_s;
    t0 = Clock::now();
    solve_with_current_factor(world, sys, use_cholmod, use_cholmod || wanted == Residual::Computed, residual);
    ctx.report.times.solve += seconds_since(t0);
#ifdef DDA_HAVE_CHOLMOD
    if (use_cholmod) {
      CholmodFactor& f = *sys.cholmod;
      if (sys.diagnostics.trace_solver) {
        std::fprintf(stderr, "libdda solver: step %ld %s (%s) rank %d residual %.3e, %.4f s + solve %.4f s", world.step_count(),
                     f.used_update ? "update" : "factorize", f.why_full, f.last_rank, residual, factor_s, seconds_since(t0));
        if (f.last_path_work >= 0)  // counted past the rank limit (try_update)
          std::fprintf(stderr, " (path work %.3g of %.3g flops, %d new-pair springs)", f.last_path_work, sys.factor_flops,
                       f.last_new_pairs);
        if (f.last_conversion_seconds >= 0) std::fprintf(stderr, " (copy into Lu %.4f s)", f.last_conversion_seconds);
        std::fprintf(stderr, "\n");
      }
      // An updated factor must solve about as well as a fresh one; else factorise afresh.
      if (f.used_update && !(residual <= std::max(kUpdateResidualFloor, 1e2 * f.full_residual))) continue;
      if (!f.used_update) f.full_residual = residual;
    }
#endif
    break;
  }
  finish_solve(world, sys, sys.solution, ctx);
  return residual;
}

double linear_resolve(const World& world, StepContext& ctx, SolverState& sys, Residual wanted) {
  // K must be the factor's: an assembly that rewrote any of it (a state changed) needs linear_solve.
  if (sys.rewrote_all || !sys.rewritten.empty() || !sys.analysed) return linear_solve(world, ctx, sys, wanted);
  ctx.d = ctx.prescribed_d;
  if (sys.unknowns == 0) return 0;
  const auto t0 = Clock::now();
  double residual = 0;
  const Eigen::VectorXd& x =
      solve_with_current_factor(world, sys, uses_cholmod(sys), wanted == Residual::Computed, residual);
  ctx.report.times.solve += seconds_since(t0);
  finish_solve(world, sys, x, ctx);
  return residual;
}

}  // namespace dda
