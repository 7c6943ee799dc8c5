// SPDX-License-Identifier: MIT
// The analysis of a new pattern on a second thread, from the moment the pattern is built to the
// first factorisation that needs it, and discarding it before the pattern changes.
#ifdef DDA_HAVE_CHOLMOD

#include "solver_internal.h"

namespace dda::solver_detail {

// Waits for and discards an analysis started ahead, before K's pattern changes under it.
void drop_analysis_ahead(SolverState& sys) {
  if (!sys.cholmod || !sys.cholmod->ahead.valid()) return;
  sys.cholmod->ahead.wait();
  sys.cholmod->ahead = {};
}

// Starts the analysis of a new pattern on another thread as soon as the pattern is built: it
// reads only K's pattern, the blocks' unknowns and the pair slots, which nothing changes until
// the next build_system_pattern (drop_analysis_ahead), while the main thread assembles K's
// values, predicts and solves with the last factor (predict_displacement), and then takes it
// at the attempt's first factorisation (analyse_cholmod). A pattern that only grew keeps its
// factor for updates, but its next full factorisation needs the grown pattern's analysis: that
// one starts too. The same pattern gives the same analysis, so the bits are the same. Only on
// the CHOLMOD path, once it has a factor workspace. SolverDiagnostics::analysis_ahead = false (read at each
// pattern) analyses at the factorisation: a diagnosis knob.
void start_analysis_ahead(const World& world, SolverState& sys) {
  if (!sys.diagnostics.analysis_ahead) return;
  const bool grown = sys.analysed && !sys.grown_positions.empty();
  if ((sys.analysed && !grown) || !sys.cholmod || sys.unknowns == 0 || sys.cholmod->ahead.valid() ||
      resolved_solver(sys, sys.unknowns) != LinearSolverKind::CholmodSupernodal)
    return;
  CholmodFactor& f = *sys.cholmod;
  // By value what the World gives (a World may move while the analysis runs); the SolverState
  // and its factor live apart from it, and their destructor waits for the analysis.
  f.ahead = Task<PatternAnalysis>::start(world.tasks(), [owner = PatternOwner::of(world), &sys, &f] {
    return analyse_pattern(owner, sys, f.ahead_common);
  });
}

}  // namespace dda::solver_detail

namespace dda {

void finish_solver_tasks(SolverState& sys) {
  if (!sys.cholmod) return;
  sys.cholmod->ahead.wait();
  sys.cholmod->copy_ahead.wait();
}

}  // namespace dda

#endif  // DDA_HAVE_CHOLMOD
