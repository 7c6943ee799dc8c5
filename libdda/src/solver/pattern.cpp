// SPDX-License-Identifier: MIT
// The unknown numbering and the sparsity pattern of K: which block pairs enter it, where each
// coupling's entries go, and whether a new pattern only grew the last one (so that the CHOLMOD
// factor survives it).
#include <algorithm>
#include <utility>
#include <vector>

#include "group_by_key.h"
#include "solver_internal.h"

namespace dda {
using namespace solver_detail;

namespace {
// Whether the lower-triangle pattern (outer, inner) holds every entry of (old_outer, old_inner)
// over the same unknowns; if so `positions` gets the new position of each old entry.
bool grown_positions(const std::vector<int>& old_outer, const std::vector<int>& old_inner, const std::vector<int>& outer,
                     const std::vector<int>& inner, std::vector<int>& positions) {
  if (old_outer.size() != outer.size()) return false;
  positions.resize(old_inner.size());
  for (size_t c = 0; c + 1 < outer.size(); ++c) {
    int p = outer[c];
    for (int q = old_outer[c]; q < old_outer[c + 1]; ++q) {
      while (p < outer[c + 1] && inner[p] < old_inner[q]) ++p;
      if (p == outer[c + 1] || inner[p] != old_inner[q]) return false;
      positions[q] = p;
    }
  }
  return true;
}
// K's pattern for sys.slots over sys.dof_index (the lower triangle's column structure; K made
// afresh when it changed, and the analysis then dropped unless the CHOLMOD factor survives it),
// and each slot's entry lookups (sys.slot_entries). Returns whether K's pattern stayed as it was
// with its analysis.
bool place_slots(const Blocks& b, SolverState& sys) {
  // Column structure of the lower triangle, block by block: unknowns are numbered block after
  // block, so the rows of a column of block j are j's own unknowns from the diagonal down, then
  // the unknowns of each higher block paired with j, in block order (sorted as they come).
  SolverState::PatternScratch& scratch = sys.scratch;
  const std::vector<std::pair<int, int>>& slots = sys.slots;
  const int n = b.count();
  const int next = sys.unknowns;
  std::vector<int>& higher_begin = scratch.higher_begin;
  std::vector<int>& higher = scratch.higher;
  scratch.higher_pairs.assign(slots.begin() + n, slots.end());
  group_by_key(n, scratch.higher_pairs, higher_begin, higher, scratch.group_at);
  std::vector<int>& outer = scratch.outer;
  std::vector<int>& inner = scratch.inner;
  outer.assign(static_cast<size_t>(next) + 1, 0);
  inner.clear();
  for (int j = 0; j < n; ++j) {
    std::sort(higher.begin() + higher_begin[j], higher.begin() + higher_begin[j + 1]);
    int below = 0;  // free unknowns of the higher paired blocks
    for (int q = higher_begin[j]; q < higher_begin[j + 1]; ++q) below += __builtin_popcount(b.free_dofs[higher[q]]);
    int own = 0;
    for (int c = 5; c >= 0; --c) {
      const int gj = sys.dof_index[j][c];
      if (gj < 0) continue;
      ++own;  // j's unknowns from gj on
      outer[gj + 1] = own + below;
    }
  }
  for (int c = 0; c < next; ++c) outer[c + 1] += outer[c];
  inner.reserve(outer[next]);
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 6; ++c) {
      const int gj = sys.dof_index[j][c];
      if (gj < 0) continue;
      for (int a = c; a < 6; ++a)
        if (sys.dof_index[j][a] >= 0) inner.push_back(sys.dof_index[j][a]);
      for (int q = higher_begin[j]; q < higher_begin[j + 1]; ++q)
        for (int a = 0; a < 6; ++a)
          if (sys.dof_index[higher[q]][a] >= 0) inner.push_back(sys.dof_index[higher[q]][a]);
    }
  const bool same = sys.analysed && outer == sys.last_outer && inner == sys.last_inner;
  if (!same) {
    // The CHOLMOD factor survives a pattern that only grew (see the header).
    // (A second growth before the factor took the first is analysed afresh, as any other change.)
    std::vector<int>& grown = scratch.grown;
    if (sys.analysed && sys.active == LinearSolverKind::CholmodSupernodal && sys.cholmod &&
        sys.grown_positions.empty() && grown_positions(sys.last_outer, sys.last_inner, outer, inner, grown)) {
      std::swap(sys.grown_positions, grown);
    } else {
      sys.analysed = false;
      sys.grown_positions.clear();  // positions into a pattern that is gone
    }
    sys.K = SolverState::SparseMatrix(next, next);
    sys.K.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
    std::copy(outer.begin(), outer.end(), sys.K.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), sys.K.innerIndexPtr());
    std::swap(sys.last_outer, outer);  // (the old lists' memory stays as scratch)
    std::swap(sys.last_inner, inner);
  }
  // Entry lookups per slot (entry a * 6 + c: row unknown a of block i, column unknown c of
  // block j, lower triangle only). A slot (i, j), i <= j, fills columns of block i, where the
  // rows of block j are consecutive (above): one search per column finds them all.
  const int* rows_of = sys.K.innerIndexPtr();
  const int* column_start = sys.K.outerIndexPtr();
  sys.slot_entries.resize(slots.size());
  for (size_t s = 0; s < slots.size(); ++s) {
    const auto [i, j] = slots[s];
    std::array<int, 36>& entry = sys.slot_entries[s];
    entry.fill(-1);
    int first_of_j = -1;
    for (int r = 0; r < 6 && first_of_j < 0; ++r) first_of_j = sys.dof_index[j][r];
    for (int col = 0; col < 6; ++col) {
      const int g = sys.dof_index[i][col];
      if (g < 0) continue;
      int p = i == j ? column_start[g]  // j's own rows, from the diagonal down
                     : static_cast<int>(std::lower_bound(rows_of + column_start[g], rows_of + column_start[g + 1],
                                                         first_of_j) - rows_of);
      for (int r = i == j ? col : 0; r < 6; ++r) {
        if (sys.dof_index[j][r] < 0) continue;
        if (i == j) entry[r * 6 + col] = p++;
        else entry[col * 6 + r] = p++;
      }
    }
  }
  return same;
}
}  // namespace

void build_system_pattern(const World& world, StepContext& ctx, SolverState& sys) {
  drop_analysis_ahead(sys);  // (an analysis of the last pattern must not read it as it changes)
  const Blocks& b = world.blocks();
  const int n = b.count();
  sys.dof_index.assign(n, {-1, -1, -1, -1, -1, -1});
  int next = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k)
      if (b.free_dofs[i] >> k & 1) sys.dof_index[i][k] = next++;
  sys.unknowns = next;
  // Block pairs: diagonal blocks plus each pair of blocks in contact (any state), the pairs'
  // slots numbered in the order of their first contact.
  SolverState::PatternScratch& scratch = sys.scratch;
  std::vector<std::pair<int, int>>& slots = sys.slots;
  slots.clear();
  sys.diagonal_slot.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    sys.diagonal_slot[i] = static_cast<int>(slots.size());
    slots.emplace_back(i, i);
  }
  const bool all_pairs = ctx.in_pattern.empty();
  std::vector<std::pair<long long, int>>& keyed = scratch.keyed;  // (pair key, contact)
  keyed.clear();
  for (size_t c = 0; c < ctx.kin.size(); ++c) {
    ContactKinematics& k = ctx.kin[c];
    k.pair_slot = -1;
    if (all_pairs || ctx.in_pattern[c]) keyed.emplace_back(pair_key(std::min(k.a, k.b), std::max(k.a, k.b)), static_cast<int>(c));
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::pair<int, int>>& leaders = scratch.leaders;  // (first contact, its place in keyed)
  leaders.clear();
  for (size_t q = 0; q < keyed.size(); ++q)
    if (q == 0 || keyed[q].first != keyed[q - 1].first) leaders.emplace_back(keyed[q].second, static_cast<int>(q));
  std::sort(leaders.begin(), leaders.end());
  for (const auto& [first_contact, at] : leaders) {
    const int slot = static_cast<int>(slots.size());
    slots.emplace_back(static_cast<int>(keyed[at].first >> 32), static_cast<int>(keyed[at].first & 0xffffffff));
    for (size_t q = static_cast<size_t>(at); q < keyed.size() && keyed[q].first == keyed[at].first; ++q)
      ctx.kin[keyed[q].second].pair_slot = slot;
  }
  sys.pair_slot.entries.clear();
  for (size_t q = 0; q < keyed.size(); ++q)
    if (q == 0 || keyed[q].first != keyed[q - 1].first)
      sys.pair_slot.entries.emplace_back(keyed[q].first, ctx.kin[keyed[q].second].pair_slot);
  // The same slots over the same unknowns as the last pattern built, which K and the analysis
  // still hold: its column structure and entry lookups are what the code below would make again.
  const bool unchanged = sys.analysed && slots == scratch.last_slots && sys.dof_index == scratch.last_dof_index;
  ctx.report.pattern_reused = unchanged || place_slots(b, sys);
  if (!unchanged) {
    scratch.last_slots.assign(slots.begin(), slots.end());
    scratch.last_dof_index.assign(sys.dof_index.begin(), sys.dof_index.end());
  }
  // The contacts of each block and of each pair slot, for assemble_contact's rewrites.
  std::vector<std::pair<int, int>>& by_block = scratch.by_block;
  std::vector<std::pair<int, int>>& by_slot = scratch.by_slot;
  by_block.clear();
  by_slot.clear();
  for (size_t c = 0; c < ctx.kin.size(); ++c) {
    const ContactKinematics& k = ctx.kin[c];
    by_block.emplace_back(k.a, static_cast<int>(c));
    by_block.emplace_back(k.b, static_cast<int>(c));
    if (k.pair_slot >= 0) by_slot.emplace_back(k.pair_slot, static_cast<int>(c));
  }
  group_by_key(n, by_block, sys.block_contact_begin, sys.block_contacts, scratch.group_at);
  group_by_key(static_cast<int>(slots.size()), by_slot, sys.slot_contact_begin, sys.slot_contacts, scratch.group_at);
  sys.F.setZero(next);
  sys.k_matches_factor = false;
  sys.assembled_states.clear();  // new slots: the contact terms are placed afresh
  start_analysis_ahead(world, sys);  // (a new pattern, on the CHOLMOD path)
}

void keep_last_pattern(StepContext& ctx, const SolverState& sys) {
  if (!sys.analysed || sys.active != LinearSolverKind::CholmodSupernodal) return;
  std::vector<char> in_last(ctx.kin.size());
  for (size_t c = 0; c < ctx.kin.size(); ++c) {
    const ContactKinematics& k = ctx.kin[c];
    in_last[c] = sys.pair_slot.count(pair_key(std::min(k.a, k.b), std::max(k.a, k.b))) > 0;
    if (ctx.in_pattern[c] && !in_last[c]) return;
  }
  for (size_t c = 0; c < ctx.kin.size(); ++c) ctx.in_pattern[c] = ctx.in_pattern[c] || in_last[c];
}

bool pattern_of_flagged_pairs(const World& world, const SolverState& sys) {
  const Blocks& b = world.blocks();
  int unknowns = 0;
  for (int i = 0; i < b.count(); ++i)
    for (int k = 0; k < 6; ++k) unknowns += b.free_dofs[i] >> k & 1;
  return resolved_solver(sys, unknowns) == LinearSolverKind::CholmodSupernodal;
}

}  // namespace dda
