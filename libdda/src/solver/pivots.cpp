// SPDX-License-Identifier: MIT
// The positive-definiteness check shared by both factorisations: which pivot is too small, and
// the SolverError that names the block and unknown nothing holds.
#include <sstream>
#include <vector>

#include "dda/errors.h"
#include "solver_internal.h"

namespace dda::solver_detail {

// K must be positive definite: a zero, negative or round-off-level pivot at unknown `dof`
// (original numbering; -1 if unknown) means that nothing holds that unknown.
[[noreturn]] void throw_singular(const World& world, const SolverState& sys, int dof) {
  const Blocks& b = world.blocks();
  int block = -1, local = -1;
  for (int i = 0; i < b.count() && block < 0 && dof >= 0; ++i)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[i][a] == dof) {
        block = i;
        local = a;
      }
  static const char* names[6] = {"u0", "v0", "r0", "eps_x", "eps_y", "gamma_xy"};
  std::ostringstream msg;
  msg << "singular system at step " << world.step_count();
  if (block >= 0)
    msg << ": block " << block << " is not restrained in " << names[local]
        << " (no closed contact, anchor or prescribed motion holds it"
        << (world.settings().mode == AnalysisMode::PureStatic
                ? "; pure static mode has no inertia term to regularise it)"
                : ")");
  throw SolverError(msg.str(), world.step_count(), block);
}

// A pivot is the unknown's own stiffness K(j, j) less what the unknowns eliminated before it
// carry away; for an unknown that nothing holds only round-off of K(j, j) is left. So a pivot
// at or below kPivotTolerance * K(j, j) (or not positive, or NaN) means a singular system.
// (Measured against the largest pivot instead, as before, a small grain whose rotation only
// inertia holds looked singular at 20,000 particles: pivot 5.7e-4 = K(j, j) next to a largest
// pivot of 6.1e11; there the smallest pivot / K(j, j) of the whole system was 1.6e-7.)
constexpr double kPivotTolerance = 1e-13;

bool pivot_holds(double pivot, double kjj) { return pivot > kPivotTolerance * kjj && pivot > 0; }

// First pivot (in factorisation order) that is not clearly positive, or `fallback`. pivot[k]
// belongs to unknown orig[k] (original numbering); diag is the diagonal of K.
int first_bad_pivot(const std::vector<double>& pivot, const int* orig, const std::vector<double>& diag, int fallback) {
  for (int k = 0; k < static_cast<int>(pivot.size()); ++k)
    if (!pivot_holds(pivot[k], diag[orig[k]])) return k;
  return fallback;
}

// K(j, j) (0 when not stored): the diagonal comes first in column j of the lower triangle.
double diagonal_entry(const SolverState::SparseMatrix& K, int j) {
  const int* outer = K.outerIndexPtr();
  return outer[j] < outer[j + 1] && K.innerIndexPtr()[outer[j]] == j ? K.valuePtr()[outer[j]] : 0.0;
}

std::vector<double> diagonal_of(const SolverState::SparseMatrix& K) {
  std::vector<double> d(static_cast<size_t>(K.cols()));
  for (int j = 0; j < static_cast<int>(K.cols()); ++j) d[j] = diagonal_entry(K, j);
  return d;
}

}  // namespace dda::solver_detail
