// SPDX-License-Identifier: MIT
// The low-rank updates of the CHOLMOD factor within the open-close loop: when they pay, the
// springs that changed, the check that they account for K's whole change, cholmod_updown and
// the pivot check of the columns it changed.
#ifdef DDA_HAVE_CHOLMOD

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "solver_internal.h"

namespace dda::solver_detail {

namespace {
// Low-rank modification of the factor within the open-close loop. Within one attempt of a step
// the block terms, the contact kinematics and pn, ks are fixed, so K changes between two
// iterations only by the contact springs that the assembly put in or left out (StepContext::
// springs, by state: assemble_contact.h): those of the factor's K against the current ones.
// Each spring that appeared or went is one sparse column (at most 12 entries) of an update or a
// downdate, which cholmod_updown applies to a simplicial LDL^T copy of the factor (whose pattern
// it grows when the spring's pair came in after the analysis). The change so predicted is
// checked entry by entry against the actual change of K; a mismatch (K assembled some other
// way), a large change, a failed downdate or a small pivot means a full factorisation instead.
// When an update pays (try_update). For springs of block pairs that were in K at the analysis,
// the work of cholmod_updown is, per spring, the entries of L on the tree paths from its rows
// to the root (Davis and Hager 1999): summed over the springs (`path_work`) it is set against
// the analysis's factorisation flops. A unit of path work costs about what a flop of a
// simplicial factorisation costs, so an update pays up to about half of the flops;
// kUpdateWorkShare leaves a margin for the factor's copy and the pivot check. A spring of a pair
// that came in after the analysis adds fill the path count does not see: beyond kNewPairSprings
// of them the rank alone decides, at most max(64, n / 80) springs (which also go as an update
// whatever their path work). SolverDiagnostics::update_max_rank replaces both rules by a fixed
// rank limit (for measurements). A supernodal factor of a pattern that still covers K is
// refactorised by the engine's kernel (supernodal_factor.h), several times faster per flop than
// cholmod_factorize: an update of any rank pays when kUpdateFlopsPerPathWork x its path work is
// below that factorisation's flops. The measurements behind the three constants are in
// docs/performance.md ("updates chosen by their cost").
constexpr double kUpdateWorkShare = 0.4;
constexpr double kUpdateFlopsPerPathWork = 9;
constexpr int kNewPairSprings = 8;

// Adds kij (rows: unknowns of block i, columns: of block j) into `values` at the stored entries
// of `slot`, exactly as add_coupling places it in K (free unknowns only); records the positions.
void accumulate(const SolverState& sys, int slot, int i, int j, const Mat6& kij, std::vector<double>& values,
                std::vector<int>& touched) {
  const bool swapped = i > j;
  const std::array<int, 36>& entry = sys.slot_entries[slot];
  for (int a = 0; a < 6; ++a)
    for (int c = 0; c < 6; ++c) {
      if (sys.dof_index[i][a] < 0 || sys.dof_index[j][c] < 0) continue;
      const int pos = swapped ? entry[c * 6 + a] : entry[a * 6 + c];
      if (pos < 0) continue;
      if (values[pos] == 0) touched.push_back(pos);
      values[pos] += kij(a, c);
    }
}

// The pivot test of first_bad_pivot on the columns of the updated factor f.Lu that the update
// changed: those on the tree paths from `rows` (factor order). The other columns' pivots and
// K(j, j) are as at the last check, which they passed. Without a tree of this pattern (the
// first update after an analysis, or an update that added entries) it takes the tree and
// checks every column.
bool updated_pivots_positive(CholmodFactor& f, const std::vector<int>& rows, const SolverState::SparseMatrix& K) {
  const cholmod_factor* L = f.Lu;
  const size_t entries = simplicial_entries(L);
  if (f.parent.size() != L->n || entries != f.tree_entries) {
    // (a copy of supernodal f.L whose columns have not grown has f.L's tree: O(n), not O(nnz))
    f.parent = f.L->is_super && entries == supernodal_entries(f.L) ? supernodal_etree(f.L) : simplicial_etree(L);
    f.tree_entries = entries;
    return first_bad_pivot(factor_pivots(L, static_cast<int>(L->n)), static_cast<const int*>(L->Perm), diagonal_of(K), -1) < 0;
  }
  const int* lp = static_cast<const int*>(L->p);
  const double* lx = static_cast<const double*>(L->x);
  const int* perm = static_cast<const int*>(L->Perm);
  f.on_path.resize(L->n, 0);
  std::vector<int> visited;
  bool ok = true;
  for (int start : rows)
    for (int k = start; k >= 0 && !f.on_path[k]; k = f.parent[k]) {
      f.on_path[k] = 1;
      visited.push_back(k);
      // simplicial LDL^T: D(k) comes first in column k
      ok = ok && pivot_holds(lx[lp[k]], diagonal_entry(K, perm[k]));
    }
  for (int k : visited) f.on_path[k] = 0;
  return ok;
}

// A refactorisation of the current pattern by factorize_supernodal: L supernodal, analysed for
// K's current pattern (not grown since) and already factorised so (its plan made).
bool own_refactorisation(const SolverState& sys, const CholmodFactor& f) {
  return sys.diagnostics.own_supernodal_factorization && f.L && f.L->is_super && f.L->x && f.symbolic_covers_k && f.plan.nsuper > 0;
}
}  // namespace

bool try_update(const World& world, const StepContext& ctx, SolverState& sys) {
  CholmodFactor& f = *sys.cholmod;
  cholmod_common& c = f.common;
  const std::vector<Contact>& contacts = world.contacts();
  if (f.stamp_step != world.step_count() || f.stamp_attempt != ctx.report.attempts || f.stamp_pn != ctx.penalty ||
      f.stamp_ks != ctx.shear_penalty || f.springs.size() != contacts.size() || ctx.springs.size() != contacts.size()) {
    f.why_full = "new step or attempt";
    return false;
  }
  const int n = sys.unknowns;
  // stiffness > 0: appeared (update), < 0: went (downdate)
  std::vector<ContactSpring> springs;
  for (size_t k = 0; k < contacts.size(); ++k)
    if (f.springs[k] != ctx.springs[k]) append_spring_change(f.springs[k], ctx.springs[k], springs);
  if (f.inverse_perm.size() != static_cast<size_t>(n)) {
    const int* perm = static_cast<const int*>(f.L->Perm);
    f.inverse_perm.assign(n, 0);
    for (int k = 0; k < n; ++k) f.inverse_perm[perm[k]] = k;
  }
  const int rank = static_cast<int>(springs.size());
  const int fixed_rank = sys.diagnostics.update_max_rank > 0 ? sys.diagnostics.update_max_rank : -1;
  bool pays = rank <= (fixed_rank >= 0 ? fixed_rank : std::max(64, n / 80));
  const bool own = fixed_rank < 0 && own_refactorisation(sys, f);
  if (fixed_rank < 0 && (own || !pays)) {
    // A spring's path work: the longer of its two blocks' paths (the two meet on the way up).
    if (f.block_path_work.empty()) f.block_path_work = block_path_work_of(f.L, sys, f.inverse_perm);
    double path_work = 0;
    int new_pair_springs = 0;
    for (const ContactSpring& sp : springs) {
      const long long key = pair_key(std::min(sp.a, sp.b), std::max(sp.a, sp.b));
      new_pair_springs += !std::binary_search(f.analysed_pairs.begin(), f.analysed_pairs.end(), key);
      path_work += std::max(f.block_path_work[sp.a], f.block_path_work[sp.b]);
    }
    f.last_path_work = path_work;
    f.last_new_pairs = new_pair_springs;
    // (own: every spring's pair is in the analysed pattern, which still covers K)
    pays = own ? kUpdateFlopsPerPathWork * path_work <= f.plan.total_flops
               : new_pair_springs <= kNewPairSprings && path_work <= kUpdateWorkShare * sys.factor_flops;
  }
  if (!pays) {
    f.why_full = "many contacts changed";
    return false;
  }
  // Predicted change of K, checked against the actual one.
  f.predicted.resize(static_cast<size_t>(sys.K.nonZeros()), 0.0);
  std::vector<int> touched;
  double scale = 0;
  for (const ContactSpring& sp : springs) {
    const int slot = sys.pair_slot.at(pair_key(std::min(sp.a, sp.b), std::max(sp.a, sp.b)));
    accumulate(sys, sys.diagonal_slot[sp.a], sp.a, sp.a, sp.stiffness * sp.ra * sp.ra.transpose(), f.predicted, touched);
    accumulate(sys, sys.diagonal_slot[sp.b], sp.b, sp.b, sp.stiffness * sp.rb * sp.rb.transpose(), f.predicted, touched);
    accumulate(sys, slot, sp.a, sp.b, sp.stiffness * sp.ra * sp.rb.transpose(), f.predicted, touched);
    scale = std::max(scale, std::abs(sp.stiffness) * std::max(sp.ra.squaredNorm(), sp.rb.squaredNorm()));
  }
  // One pass compares and records K as the factor's matrix; any failure below ends in a full
  // factorisation, which records K again. When the assembly rewrote only some entries, the
  // others hold what the factor's K had (the springs predicted fall in the rewritten slots).
  const double* v = sys.K.valuePtr();
  double* old = f.factored.data();
  bool match = true;
  auto compare = [&](Eigen::Index p) {
    const double actual = v[p] - old[p], predicted = f.predicted[p];
    if (actual != predicted) {
      const double tol = 1e-10 * (std::abs(v[p]) + std::abs(old[p]) + std::abs(predicted)) + 1e-12 * scale;
      match = std::abs(actual - predicted) <= tol;
    }
    old[p] = v[p];
  };
  if (sys.rewrote_all)
    for (Eigen::Index p = 0; p < sys.K.nonZeros() && match; ++p) compare(p);
  else
    for (size_t q = 0; q < sys.rewritten.size() && match; ++q) compare(sys.rewritten[q]);
  for (int p : touched) f.predicted[p] = 0;
  if (!match) {
    f.why_full = "K changed otherwise";
    return false;
  }
  if (!springs.empty()) {
    if (!f.Lu) {
      const auto tc = Clock::now();
      if (!f.make_copy(sys.kept_copy_arrays)) {
        f.why_full = "conversion failed";
        return false;
      }
      f.last_conversion_seconds = seconds_since(tc);
    }
    // One column per spring: sqrt(k) r over the free unknowns, rows in the factor's order.
    std::vector<int> rows;  // every row of every column: where the changed tree paths start
    auto apply = [&](bool update) {
      std::vector<std::vector<std::pair<int, double>>> cols;
      for (const ContactSpring& sp : springs) {
        if ((sp.stiffness > 0) != update) continue;
        const double w = std::sqrt(std::abs(sp.stiffness));
        std::vector<std::pair<int, double>> col;
        for (int k = 0; k < 6; ++k) {
          if (sys.dof_index[sp.a][k] >= 0 && sp.ra[k] != 0) col.emplace_back(f.inverse_perm[sys.dof_index[sp.a][k]], w * sp.ra[k]);
          if (sys.dof_index[sp.b][k] >= 0 && sp.rb[k] != 0) col.emplace_back(f.inverse_perm[sys.dof_index[sp.b][k]], w * sp.rb[k]);
        }
        if (col.empty()) continue;
        std::sort(col.begin(), col.end());
        for (const auto& entry : col) rows.push_back(entry.first);
        cols.push_back(std::move(col));
      }
      if (cols.empty()) return true;
      size_t nz = 0;
      for (const auto& col : cols) nz += col.size();
      cholmod_sparse* C = cholmod_allocate_sparse(n, cols.size(), nz, true, true, 0, CHOLMOD_REAL, &c);
      if (!C) return false;
      int* cp = static_cast<int*>(C->p);
      int* ci = static_cast<int*>(C->i);
      double* cx = static_cast<double*>(C->x);
      size_t at = 0;
      for (size_t k = 0; k < cols.size(); ++k) {
        cp[k] = static_cast<int>(at);
        for (auto [row, x] : cols[k]) {
          ci[at] = row;
          cx[at++] = x;
        }
      }
      cp[cols.size()] = static_cast<int>(at);
      const int ok = cholmod_updown(update, C, f.Lu, &c);
      cholmod_free_sparse(&C, &c);
      return ok && c.status == CHOLMOD_OK;
    };
    // Updates first, so that the intermediate matrix stays positive definite.
    if (!apply(true) || !apply(false)) {
      f.why_full = "downdate failed";
      f.retire_copy();
      return false;
    }
    if (!updated_pivots_positive(f, rows, sys.K)) {
      // the full path diagnoses it
      f.why_full = "small pivot";
      f.retire_copy();
      return false;
    }
  }
  f.springs = ctx.springs;
  f.last_rank = static_cast<int>(springs.size());
  ++sys.updates;
  return true;
}

}  // namespace dda::solver_detail

#endif  // DDA_HAVE_CHOLMOD
