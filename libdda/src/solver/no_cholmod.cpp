// SPDX-License-Identifier: MIT
// The solver's CHOLMOD-only steps in a build without CHOLMOD: every system goes to Eigen's LDL^T,
// so there is no analysis ahead, no solver memory to keep or restore and no prediction.
#ifndef DDA_HAVE_CHOLMOD

#include "solver_internal.h"

namespace dda {

namespace solver_detail {
void drop_analysis_ahead(SolverState&) {}
void start_analysis_ahead(const World&, SolverState&) {}
}  // namespace solver_detail

void finish_solver_tasks(SolverState&) {}

SolverMemory solver_memory(const SolverState&) { return {}; }

void restore_solver_memory(const World&, const SolverMemory&, SolverState&) {}

bool predict_displacement(const World&, StepContext&, SolverState&) { return false; }

}  // namespace dda

#endif  // !DDA_HAVE_CHOLMOD
