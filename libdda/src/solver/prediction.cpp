// SPDX-License-Identifier: MIT
// The state prediction (Settings::prediction_iterations): conjugate gradients on K D = F
// preconditioned by the last full factorisation, giving a trial displacement from which the
// attempt's contact states are picked.
#ifdef DDA_HAVE_CHOLMOD

#include "solver_internal.h"

namespace dda {
using namespace solver_detail;

bool predict_displacement(const World& world, StepContext& ctx, SolverState& sys) {
  const int iterations = world.settings().prediction_iterations;
  if (iterations <= 0 || sys.active != LinearSolverKind::CholmodSupernodal || !sys.cholmod || sys.unknowns == 0)
    return false;
  CholmodFactor& f = *sys.cholmod;
  // The last full factorisation, if there is one of this numbering: a factor whose pattern was
  // analysed but not yet factorised has no values (L->x null; minor < n after a failure).
  cholmod_factor* L = f.L;
  if (!L || !L->x || static_cast<int>(L->n) != sys.unknowns || L->minor < L->n) return false;
  // Only in a jammed packing (mean coordination 2 closed / moving blocks >= 3), whose contact
  // network and matrix carry over from step to step.
  const Blocks& b = world.blocks();
  int moving = 0, closed = 0;
  for (int i = 0; i < b.count(); ++i) moving += b.free_dofs[i] != 0;
  for (const Contact& con : world.contacts()) closed += con.state != ContactState::Open;
  if (2.0 * closed < kPredictionMinCoordination * moving) return false;
  const auto t0 = Clock::now();
  // z = M^-1 r with M the factor's matrix (last step's K at that step's states)
  auto precondition = [&](const Eigen::VectorXd& r) { return solve_with_factor(world, L, f.common, r, "prediction solve"); };
  // Preconditioned conjugate gradients from x0 = M^-1 F (Saad, Iterative Methods, Alg. 9.1).
  const auto K = sys.K.selfadjointView<Eigen::Lower>();
  Eigen::VectorXd x = precondition(sys.F);
  Eigen::VectorXd r = sys.F - K * x;
  Eigen::VectorXd z = precondition(r);
  Eigen::VectorXd p = z;
  double rz = r.dot(z);
  for (int k = 0; k < iterations && rz > 0; ++k) {
    const Eigen::VectorXd q = K * p;
    const double pq = p.dot(q);
    if (!(pq > 0)) break;  // K not positive definite along p: the factorisation will say where
    const double alpha = rz / pq;
    x += alpha * p;
    if (k + 1 == iterations) break;
    r -= alpha * q;
    z = precondition(r);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  // A new pattern's analysis, started when the pattern was built, ran meanwhile
  // (start_analysis_ahead): L is the new symbolic factor from here. (A pattern that only grew
  // keeps its factor for the updates: its analysis waits for the next full factorisation.)
  if (f.ahead.valid() && sys.grown_positions.empty()) {
    analyse_cholmod(world, sys, f);
    ++sys.analyses_beside_prediction;
  }
  ctx.report.times.solve += seconds_since(t0);
  if (!x.allFinite()) return false;
  ++sys.predictions;
  ctx.d = ctx.prescribed_d;
  write_unknowns(sys, x, ctx);
  return true;
}

}  // namespace dda

#endif  // DDA_HAVE_CHOLMOD
