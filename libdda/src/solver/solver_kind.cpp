// SPDX-License-Identifier: MIT
// Which solver a system runs with: what this build offers (CHOLMOD or not), the names of the
// solvers and fill orderings in settings and scene files, and the auto rule by size.
#include <string>

#include "block_cholesky.h"
#include "solver_internal.h"

namespace dda {

bool cholmod_available() {
#ifdef DDA_HAVE_CHOLMOD
  return true;
#else
  return false;
#endif
}

LinearSolverKind available_solver(LinearSolverKind requested) {
  if (!cholmod_available() && requested == LinearSolverKind::CholmodSupernodal) return LinearSolverKind::EigenLdlt;
#ifdef DDA_DEFAULT_SOLVER_LDLT
  if (requested == LinearSolverKind::Auto) return LinearSolverKind::EigenLdlt;
#endif
  return requested;
}

const char* to_string(LinearSolverKind k) {
  switch (k) {
    case LinearSolverKind::Auto: return "auto";
    case LinearSolverKind::EigenLdlt: return "ldlt";
    case LinearSolverKind::CholmodSupernodal: return "cholmod";
    case LinearSolverKind::BlockCholesky: return "blocks";
  }
  return "?";
}

bool parse_linear_solver(const std::string& name, LinearSolverKind& out) {
  for (LinearSolverKind k : {LinearSolverKind::Auto, LinearSolverKind::EigenLdlt, LinearSolverKind::CholmodSupernodal,
                            LinearSolverKind::BlockCholesky})
    if (name == to_string(k)) {
      out = k;
      return true;
    }
  return false;
}

const char* to_string(FillOrdering o) {
  switch (o) {
    case FillOrdering::BlockMetis: return "metis";
    case FillOrdering::BlockAmd: return "amd";
    case FillOrdering::BlockNesdis: return "nesdis";
    case FillOrdering::Scalar: return "scalar";
  }
  return "?";
}

bool parse_fill_ordering(const std::string& name, FillOrdering& out) {
  for (FillOrdering o : {FillOrdering::BlockMetis, FillOrdering::BlockAmd, FillOrdering::BlockNesdis, FillOrdering::Scalar})
    if (name == to_string(o)) {
      out = o;
      return true;
    }
  return false;
}

SolverState::SolverState(LinearSolverKind k, const SolverDiagnostics& d) : kind(available_solver(k)), diagnostics(d) {
  active = kind == LinearSolverKind::Auto ? LinearSolverKind::BlockCholesky : kind;
  if (d.supernodal_switch > 0) supernodal_switch = d.supernodal_switch;
  release_idle_blas_threads();
}
SolverState::~SolverState() = default;

}  // namespace dda

namespace dda::solver_detail {

// The solver a system of `unknowns` unknowns runs with (sys.kind is already what this build
// offers: see available_solver).
LinearSolverKind resolved_solver(const SolverState& sys, int unknowns) {
  if (sys.kind != LinearSolverKind::Auto) return sys.kind;
  if (unknowns < kAutoCholmodUnknowns) return LinearSolverKind::BlockCholesky;
  return cholmod_available() ? LinearSolverKind::CholmodSupernodal : LinearSolverKind::EigenLdlt;
}

}  // namespace dda::solver_detail
