// SPDX-License-Identifier: MIT
// Adding couplings and loads into K and F at the entries the pattern gives them, and the block
// terms that every iteration of a step starts from.
#include <algorithm>
#include <array>

#include "linear_solve.h"

namespace dda {

void add_rhs_value(SolverState& sys, int index, double value) {
  sys.F[index] += value;
  if (sys.recording_rhs) sys.rhs_terms_next.push_back({index, -1, value});
}

namespace {
// add_coupling's body for any 6 x 6 coupling given entry by entry: kij(a, c) is the entry of
// row a (unknown a of block i) and column c (unknown c of block j).
template <class Entries>
void add_coupling_entries(SolverState& sys, const StepContext& ctx, int slot, int i, int j, const Entries& kij,
                          CouplingPart part = CouplingPart::Both) {
  const bool to_k = part != CouplingPart::RhsOnly, to_f = part != CouplingPart::MatrixOnly;
  // The slot stores (lo, hi) block order; kij is given with rows of i and columns of j. An entry
  // is stored only where both unknowns are free (entry >= 0), and each (a, c) has its own
  // entry, so the K half may run apart from the F half.
  const bool swapped = i > j;
  const std::array<int, 36>& entry = sys.slot_entries[slot];
  if (to_k) {
    double* values = sys.K.valuePtr();
    for (int a = 0; a < 6; ++a)
      for (int c = 0; c < 6; ++c) {
        const int pos = swapped ? entry[c * 6 + a] : entry[a * 6 + c];
        if (pos < 0) continue;
        const double v = kij(a, c);
        if (v != 0) values[pos] += v;
      }
  }
  // The F half: stiffness x known displacement, on the entries with one prescribed unknown;
  // nothing (but F -= 0) when neither block moves by prescription this step.
  if (!to_f || (!sys.moved_blocks[i] && !sys.moved_blocks[j])) return;
  const std::array<int, 6>& di = sys.dof_index[i];
  const std::array<int, 6>& dj = sys.dof_index[j];
  for (int a = 0; a < 6; ++a) {
    for (int c = 0; c < 6; ++c) {
      const int gi = di[a], gj = dj[c];
      if (gi >= 0 && gj >= 0) continue;
      const double v = kij(a, c);
      if (v == 0) continue;
      // (F -= x is F += -x to the bit: IEEE subtraction adds the negation)
      if (gi >= 0) add_rhs_value(sys, gi, -(v * ctx.prescribed_d[j][c]));
      else if (gj >= 0 && i != j) add_rhs_value(sys, gj, -(v * ctx.prescribed_d[i][a]));
    }
  }
}
}  // namespace

void add_coupling(SolverState& sys, const StepContext& ctx, int slot, int i, int j, const Mat6& kij) {
  sys.k_matches_factor = false;  // (a write the partial refactorisation does not track)
  add_coupling_entries(sys, ctx, slot, i, j, [&](int a, int c) { return kij(a, c); });
}

void add_outer_coupling(SolverState& sys, const StepContext& ctx, int slot, int i, int j, double k, const Vec6& ri,
                        const Vec6& rj, CouplingPart part) {
  // (k ri[a]) rj[c]: the entries of the matrix k * ri * rj.transpose() to the last bit.
  add_coupling_entries(sys, ctx, slot, i, j, [&](int a, int c) { return (k * ri[a]) * rj[c]; }, part);
}

void add_load(SolverState& sys, int i, const Vec6& f) {
  for (int a = 0; a < 6; ++a)
    if (sys.dof_index[i][a] >= 0) add_rhs_value(sys, sys.dof_index[i][a], f[a]);
}

void load_block_terms(const World& world, const StepContext& ctx, SolverState& sys) {
  sys.moved_blocks.resize(ctx.prescribed_d.size());
  for (size_t i = 0; i < ctx.prescribed_d.size(); ++i) sys.moved_blocks[i] = !(ctx.prescribed_d[i].array() == 0).all();
  std::fill(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros(), 0.0);
  sys.k_matches_factor = false;
  sys.F.setZero(sys.unknowns);
  for (int i = 0; i < world.blocks().count(); ++i) {
    add_coupling(sys, ctx, sys.diagonal_slot[i], i, i, ctx.block_k[i]);
    add_load(sys, i, ctx.block_f[i]);
  }
  sys.base_values.assign(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros());
  sys.base_rhs = sys.F;
  sys.assembled_states.clear();  // the contact terms go on new block terms
}

}  // namespace dda
