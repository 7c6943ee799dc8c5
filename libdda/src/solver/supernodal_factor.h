// SPDX-License-Identifier: MIT
// The numeric supernodal Cholesky factorisation K = L L^T of a symbolic supernodal factor
// (internal to the solver, libdda/src/solver/; built with CHOLMOD only, whose BLAS and LAPACK
// it calls).
//
// The same left-looking supernodal method as CHOLMOD's cholmod_factorize (Ng and Peyton 1993):
// each supernode gathers the updates of its descendants, then factorises its diagonal block
// (potrf) and solves the block below it (trsm). Two differences:
//  - each supernode takes its descendants' updates in a fixed order (ascending), so the bits do
//    not depend on the order in which supernodes finish, and the independent subtrees of the
//    supernodal elimination tree are factorised on several threads with the bits of one;
//  - the scatter of K into L and the descendant lists are planned once per analysis
//    (plan_supernodal), where CHOLMOD transposes and permutes K and builds its lists at every
//    factorisation. It stays while it is at least 2x faster than cholmod_factorize at its best
//    BLAS setting on the 5,500-grain loading step: examples/bench_supernodal measures the two
//    side by side (docs/results/performance.md has its latest table and verdict).
// The kernel reads and writes a factor of its own type, SupernodalFactor, whose arrays follow
// CHOLMOD's supernodal layout; supernodal_cholmod.h maps a CHOLMOD factor onto it (the engine's
// factors are CHOLMOD's, so cholmod_solve, cholmod_copy_factor and cholmod_change_factor read
// the kernel's factor as they read one of cholmod_factorize), and writes the simplicial copy
// that the low-rank updates need from the arithmetic here (write_simplicial_ldl).
#pragma once

#ifdef DDA_HAVE_CHOLMOD

#include <cstddef>
#include <vector>

#include "dda/tasks.h"

namespace dda {

// A supernodal factor L of n unknowns: its structure, its ordering and its values, as arrays
// the factor's owner keeps (the type owns nothing). Numbering: "factor order" is the numbering
// of P K P^T, in which L is lower triangular; column and row indices below are in it.
// A supernode is a run of consecutive columns of L with the same pattern below their diagonal
// block, stored as one dense column-major block: supernode k holds columns super[k] to
// super[k+1]-1 and the rows s[pi[k]] to s[pi[k+1]-1]; its values are the
// rows(k) x columns(k) block at x[px[k]], leading dimension rows(k) = pi[k+1] - pi[k].
struct SupernodalFactor {
  int n = 0;       // unknowns (columns of L)
  int nsuper = 0;  // supernodes
  // nsuper + 1 entries: super[k] is the first column of supernode k, super[nsuper] = n.
  const int* super = nullptr;
  // nsuper + 1 entries: supernode k's row indices are s[pi[k]] .. s[pi[k+1]-1].
  const int* pi = nullptr;
  // nsuper + 1 entries: supernode k's values start at x[px[k]]; px[k+1] = px[k] + rows(k) * columns(k).
  const int* px = nullptr;
  // pi[nsuper] row indices (factor order): per supernode, ascending, its own columns first
  // (s[pi[k] + j] = super[k] + j for j < columns(k)), then the rows below its diagonal block.
  const int* s = nullptr;
  // n entries: the ordering, perm[k] = the original unknown of factor column k (P's rows).
  const int* perm = nullptr;
  // xsize >= px[nsuper] values of L: per supernode, column by column, the entries at its
  // rows; the upper triangle of each diagonal block is not part of L (factorize_supernodal
  // leaves zeros there).
  double* x = nullptr;
  size_t xsize = 0;
  int columns(int k) const { return super[k + 1] - super[k]; }
  int rows(int k) const { return pi[k + 1] - pi[k]; }
};

// What the numeric factorisation needs of a symbolic supernodal factor and K's pattern, made
// once per analysis (plan_supernodal).
struct SupernodalPlan {
  int n = 0;       // unknowns
  int nsuper = 0;  // supernodes
  std::vector<int> parent;  // per supernode: its parent in the supernodal elimination tree, -1 at a root
  // Per supernode s (CSR over s): the descendants d whose columns update s, ascending, the
  // position in d's row list of d's first row inside s, and how many of d's rows are inside s.
  std::vector<int> update_begin, update_from, update_row, update_inside;
  // Per supernode s (CSR over s): the values of K (index into K's value array) that fall in s's
  // columns, and where each goes in L.x (the lower triangle of P K P^T).
  std::vector<int> entry_begin, entry_value;
  std::vector<long> entry_target;
  double total_flops = 0;    // of the whole factorisation (updates, potrf, trsm)
  size_t update_buffer = 0;  // largest descendant update (doubles)
};

// The plan for the structure of L (its x is not read; L.perm the ordering) and K's
// lower-triangle pattern, CSC in the original numbering: outer (n + 1) and inner (outer[n])
// indices. L's pattern must hold the fill of P K P^T (a symbolic analysis of K's pattern).
SupernodalPlan plan_supernodal(const SupernodalFactor& L, const int* outer, const int* inner);

// Factorises K (values: K's value array, in the plan's pattern) into L.x; L must have the plan's
// structure. `tasks.threads()` threads (the calling one and tasks.threads() - 1 tasks) share
// the independent subtrees; the BLAS under them must run on one thread (use_blas_threads(1)).
// The bits do not depend on the count. Returns -1 on success, else the column (factor order)
// at which the diagonal block of a supernode stops being positive definite (the smallest of
// those columns when several threads' supernodes fail before the workers stop), L.x then being
// partly overwritten.
int factorize_supernodal(const SupernodalPlan& plan, const double* values, const SupernodalFactor& L,
                         TaskSystem& tasks);

// Writes the numeric L L^T factor L as the simplicial LDL^T factor, unpacked, that
// cholmod_change_factor(CHOLMOD_REAL, false, false, false, true, ...) makes of a copy of it:
// the same layout (column j at its diagonal's place in L.x), the same operations (D(j) =
// L(j,j)^2, L(i,j) / L(j,j)), so the same bits. Column j: p[j] the place of D(j) in lx (and of
// its row j in li), then its nz[j] - 1 entries below, rows (factor order) in li; p[n] = L.xsize.
// Arrays: p n + 1, nz n, li and lx at least L.xsize.
void write_simplicial_ldl(const SupernodalFactor& L, int* p, int* nz, int* li, double* lx);

}  // namespace dda

#endif  // DDA_HAVE_CHOLMOD
