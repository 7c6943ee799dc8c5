// SPDX-License-Identifier: MIT
// What a checkpoint keeps of the solver between steps on the CHOLMOD path (the pattern, its
// analysis and the last full factorisation), and restoring it so that a resumed run makes the
// same choices, and the same bits, as an uninterrupted one.
#ifdef DDA_HAVE_CHOLMOD

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "dda/errors.h"
#include "solver_internal.h"

namespace dda {
using namespace solver_detail;

SolverMemory solver_memory(const SolverState& sys) {
  SolverMemory m;
  if (sys.active != LinearSolverKind::CholmodSupernodal || !sys.analysed || !sys.cholmod) return m;
  const CholmodFactor& f = *sys.cholmod;
  m.analysed = true;
  m.analysis_covers = f.symbolic_covers_k && f.L;
  m.pairs.reserve(sys.pair_slot.size());
  for (const auto& entry : sys.pair_slot) m.pairs.push_back(entry.first);
  std::sort(m.pairs.begin(), m.pairs.end());
  if (f.L && f.L->x && !f.full_values.empty()) {
    m.factor_pairs = f.analysed_pairs;
    m.factor_values = f.full_values;
  }
  return m;
}

void restore_solver_memory(const World& world, const SolverMemory& memory, SolverState& sys) {
  if (!memory.analysed) return;
  const int n = world.blocks().count();
  auto build_pattern = [&](const std::vector<long long>& pairs) {
    StepContext ctx;  // one "contact" per pair, all in the pattern
    ctx.kin.resize(pairs.size());
    ctx.in_pattern.assign(pairs.size(), 1);
    for (size_t q = 0; q < pairs.size(); ++q) {
      const long long lo = pairs[q] >> 32, hi = pairs[q] & 0xffffffffLL;
      if (lo < 0 || hi <= lo || hi >= n)
        throw InputError("checkpoint: the solver's pattern pairs blocks " + std::to_string(lo) + " and " +
                         std::to_string(hi) + ", which the scene (" + std::to_string(n) + " blocks) does not have");
      ctx.kin[q].a = static_cast<int>(lo);
      ctx.kin[q].b = static_cast<int>(hi);
    }
    build_system_pattern(world, ctx, sys);
  };
  const bool with_factor = !memory.factor_values.empty();
  build_pattern(with_factor ? memory.factor_pairs : memory.pairs);
  // The memory is only written on the CHOLMOD path; a build without CHOLMOD, or a scene the
  // auto rule puts on LDL^T, starts afresh (no pattern to keep).
  if (resolved_solver(sys, sys.unknowns) != LinearSolverKind::CholmodSupernodal) return;
  sys.active = LinearSolverKind::CholmodSupernodal;
  sys.cholmod = std::make_unique<CholmodFactor>(sys.supernodal_switch);
  CholmodFactor& f = *sys.cholmod;
  f.fresh_memory = sys.diagnostics.fresh_factor_memory;
  if (!with_factor) {
    if (memory.analysis_covers) analyse_cholmod(world, sys, f);
    sys.analysed = true;  // (not covering: the first factorisation analyses, as it would have)
    return;
  }
  // The last full factorisation, made again from its matrix in its own pattern and analysis:
  // the same bits, for the next step's prediction (predict_displacement).
  if (memory.factor_values.size() != static_cast<size_t>(sys.K.nonZeros()))
    throw InputError("checkpoint: the solver's factor has " + std::to_string(memory.factor_values.size()) +
                     " matrix values, its pattern " + std::to_string(sys.K.nonZeros()));
  analyse_cholmod(world, sys, f);
  std::copy(memory.factor_values.begin(), memory.factor_values.end(), sys.K.valuePtr());
  numeric_factor(sys, f, world.tasks());
  if (f.common.status != CHOLMOD_OK) throw InputError("checkpoint: the solver's factor matrix is not positive definite");
  f.full_values = memory.factor_values;
  sys.assembled_states.clear();  // K holds the factor's values, not an assembly
  if (memory.pairs != memory.factor_pairs) {
    // The pattern grew after the factorisation (within its step): as then, the factor stays
    // and its analysis no longer covers the pattern.
    build_pattern(memory.pairs);
    if (!sys.analysed) throw InputError("checkpoint: the solver's pattern does not hold its factor's pattern");
    sys.grown_positions.clear();
    f.symbolic_covers_k = false;
  }
}

}  // namespace dda

#endif  // DDA_HAVE_CHOLMOD
