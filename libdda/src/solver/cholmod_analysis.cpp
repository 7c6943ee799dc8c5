// SPDX-License-Identifier: MIT
// The symbolic analysis of the CHOLMOD path: the fill-reducing ordering of the block graph,
// CHOLMOD's analysis (simplicial or supernodal) and the supernodal plan, and installing an
// analysis, made here or ahead, as the factor's.
#ifdef DDA_HAVE_CHOLMOD

#include <algorithm>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

#include "solver_internal.h"

namespace dda::solver_detail {

PatternOwner PatternOwner::of(const World& world) { return {world.blocks().count(), world.step_count()}; }

namespace {
// Fill-reducing ordering of the unknowns: the ordering of the block graph (one node per block
// with free unknowns, an edge per block pair in the pattern), each block's unknowns kept
// together in their local order.
std::vector<int> block_ordering(const PatternOwner& owner, const SolverState& sys, FillOrdering o, cholmod_common& c) {
  const int n = owner.blocks;
  std::vector<int> node(n, -1), members;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (int a = 0; a < 6; ++a) any = any || sys.dof_index[i][a] >= 0;
    if (any) {
      node[i] = static_cast<int>(members.size());
      members.push_back(i);
    }
  }
  const int m = static_cast<int>(members.size());
  std::vector<std::vector<int>> rows(m);
  for (auto [i, j] : sys.slots) {
    if (i == j || node[i] < 0 || node[j] < 0) continue;
    const int lo = std::min(node[i], node[j]), hi = std::max(node[i], node[j]);
    rows[lo].push_back(hi);
  }
  std::vector<int> p(m + 1, 0), idx;
  for (int k = 0; k < m; ++k) {
    std::sort(rows[k].begin(), rows[k].end());
    rows[k].erase(std::unique(rows[k].begin(), rows[k].end()), rows[k].end());
    p[k + 1] = p[k] + static_cast<int>(rows[k].size());
    idx.insert(idx.end(), rows[k].begin(), rows[k].end());
  }
  std::vector<int> perm(m);
  for (int k = 0; k < m; ++k) perm[k] = k;
  if (m > 2 && !idx.empty()) {
    cholmod_sparse G = lower_triangle_view(static_cast<size_t>(m), idx.size(), p.data(), idx.data(), nullptr);
    int ok = 0;
    if (o == FillOrdering::BlockMetis) {
      ok = cholmod_metis(&G, nullptr, 0, true, perm.data(), &c);
    } else if (o == FillOrdering::BlockNesdis) {
      std::vector<int> cparent(m), cmember(m);
      ok = cholmod_nested_dissection(&G, nullptr, 0, perm.data(), cparent.data(), cmember.data(), &c) >= 0;
    }
    if (!ok) ok = cholmod_amd(&G, nullptr, 0, perm.data(), &c);
    if (!ok) throw_cholmod(owner.step, c, "block ordering");
  }
  std::vector<int> out;
  out.reserve(sys.unknowns);
  for (int k = 0; k < m; ++k)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[members[perm[k]]][a] >= 0) out.push_back(sys.dof_index[members[perm[k]]][a]);
  return out;
}

// Makes `a` the factor's analysis: the last factor (and its record) goes.
void install_analysis(const World& world, SolverState& sys, CholmodFactor& f, PatternAnalysis a) {
  cholmod_common& c = f.common;
  f.retire_copy();
  f.retire_factor();
  const bool beside = a.L.get_deleter().c != &c;
  if (beside) {
    f.L = cholmod_copy_factor(a.L.get(), &c);  // into this workspace (symbolic: small)
    if (!f.L) throw_cholmod(world, c, "analysis copy");
  } else {
    f.L = a.L.release();
  }
  f.full_values.clear();
  f.plan = std::move(a.plan);
  f.valid = false;
  f.inverse_perm.clear();
  f.parent.clear();
  f.block_path_work.clear();
  f.analysed_pairs.clear();
  for (const auto& entry : sys.pair_slot) f.analysed_pairs.push_back(entry.first);
  std::sort(f.analysed_pairs.begin(), f.analysed_pairs.end());
  f.symbolic_covers_k = true;
  sys.analysed = true;
  ++sys.analyses;
  sys.factor_nonzeros = a.lnz;
  sys.factor_flops = a.flops;
  sys.supernodal = f.L->is_super;
  sys.supernodes = f.L->is_super ? static_cast<long>(f.L->nsuper) : 0;
  sys.analyse_seconds = a.seconds;
  if (sys.diagnostics.trace_solver)
    std::fprintf(stderr, "libdda solver: step %ld analysis (%s): n %d, nnz(K) %ld, nnz(L) %.0f, flops %.3g, %zu supernodes, %.4f s (ordering %.4f s)%s\n",
                 world.step_count(), to_string(a.ordering), sys.unknowns, static_cast<long>(sys.K.nonZeros()), a.lnz,
                 a.flops, static_cast<size_t>(f.L->nsuper), a.seconds, a.ordering_seconds,
                 beside ? ", made ahead" : "");
}
}  // namespace

// The symbolic analysis of K's current pattern, in workspace `c`: a fill-reducing ordering
// (SolverDiagnostics::fill_ordering), then CHOLMOD's analysis, which also picks simplicial or supernodal
// (kSupernodalSwitch), and for a supernodal factor the plan of factorize_supernodal. It reads
// only K's pattern, the blocks' unknowns and the pair slots, so it may run on another thread
// beside a solve in another workspace. The factor it makes
// belongs to `c` and is freed with it when not taken (install_analysis copies it).
PatternAnalysis analyse_pattern(const PatternOwner& owner, const SolverState& sys, cholmod_common& c) {
  SolverState::SparseMatrix& K = const_cast<SolverState::SparseMatrix&>(sys.K);  // (read only)
  cholmod_sparse A = view(K);
  const auto t0 = Clock::now();
  PatternAnalysis a;
  a.ordering = sys.diagnostics.fill_ordering;
  cholmod_factor* L = nullptr;
  if (a.ordering == FillOrdering::Scalar) {
    c.nmethods = 0;  // CHOLMOD's default: AMD, and METIS when AMD fills badly
    L = cholmod_analyze(&A, &c);
  } else {
    const auto tq = Clock::now();
    std::vector<int> perm = block_ordering(owner, sys, a.ordering, c);
    a.ordering_seconds = seconds_since(tq);
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    c.postorder = true;
    L = cholmod_analyze_p(&A, perm.data(), nullptr, 0, &c);
  }
  a.L = std::unique_ptr<cholmod_factor, FreeFactor>(L, FreeFactor{&c});
  if (!L || c.status < CHOLMOD_OK) throw_cholmod(owner.step, c, "analysis");
  a.lnz = c.lnz;
  a.flops = c.fl;
  if (L->is_super && sys.diagnostics.own_supernodal_factorization)
    a.plan = plan_supernodal(supernodal_view(L), K.outerIndexPtr(), K.innerIndexPtr());
  a.seconds = seconds_since(t0);
  return a;
}

// Makes K's current pattern the factor's analysis: the one started ahead if there is one (the
// same analysis, made meanwhile on another thread), else one made here.
void analyse_cholmod(const World& world, SolverState& sys, CholmodFactor& f) {
  if (f.ahead.valid()) {
    install_analysis(world, sys, f, f.ahead.get());  // (rethrows the analysis's SolverError)
    ++sys.analyses_ahead;
    return;
  }
  install_analysis(world, sys, f, analyse_pattern(PatternOwner::of(world), sys, f.common));
}

}  // namespace dda::solver_detail

#endif  // DDA_HAVE_CHOLMOD
