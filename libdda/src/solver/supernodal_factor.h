// SPDX-License-Identifier: MIT
// The numeric supernodal Cholesky factorisation K = L L^T over a CHOLMOD symbolic analysis
// (internal to the solver, libdda/src/solver/; built with CHOLMOD only).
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
//    side by side (docs/performance.md has its figures).
// The factor stays a CHOLMOD factor: cholmod_solve, cholmod_copy_factor and
// cholmod_change_factor read it as they read one of cholmod_factorize. The simplicial copy
// that the low-rank updates need is written here too (copy_to_simplicial_ldl), into kept
// arrays.
#pragma once

#ifdef DDA_HAVE_CHOLMOD

#include <cholmod.h>

#include <vector>

#include "dda/tasks.h"

namespace dda {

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
  // columns, and where each goes in L->x (the lower triangle of P K P^T).
  std::vector<int> entry_begin, entry_value;
  std::vector<long> entry_target;
  double total_flops = 0;    // of the whole factorisation (updates, potrf, trsm)
  size_t update_buffer = 0;  // largest descendant update (doubles)
};

// The plan for symbolic supernodal factor L (cholmod_analyze of K's pattern; L->Perm its
// ordering) and K's lower-triangle pattern, CSC in the original numbering: outer (n + 1) and
// inner (outer[n]) indices.
SupernodalPlan plan_supernodal(const cholmod_factor* L, const int* outer, const int* inner);

// Factorises K (values: K's value array, in the plan's pattern) into L, which must be the
// plan's factor in CHOLMOD's numeric supernodal LL^T form (L->x allocated). `tasks.threads()`
// threads (the calling one and tasks.threads() - 1 tasks) share the independent subtrees; the
// BLAS under them must run on one thread (use_blas_threads(1)). The bits do not depend on the
// count. Returns -1 on success (L->minor
// = n), else a column (factor order) of a supernode whose diagonal block is not positive
// definite, L then being partly overwritten.
int factorize_supernodal(const SupernodalPlan& plan, const double* values, cholmod_factor* L, TaskSystem& tasks);

// A simplicial numeric LDL^T factor of n unknowns, real, with room for `capacity` entries
// (nzmax), its arrays allocated in `c` and not yet filled (copy_to_simplicial_ldl fills them).
// Null if memory ran out (c->status says so).
cholmod_factor* allocate_simplicial_ldl(size_t n, size_t capacity, cholmod_common* c);

// Writes the numeric supernodal LL^T factor L into Lu as the simplicial LDL^T factor, unpacked
// and monotonic, that cholmod_change_factor(CHOLMOD_REAL, false, false, false, true, ...) makes
// of cholmod_copy_factor(L): the same layout (column j at its diagonal's place in L->x), the
// same operations (D(j) = L(j,j)^2, L(i,j) / L(j,j)), so the same bits; but into Lu's arrays,
// which are kept from one copy to the next instead of allocated afresh (fresh arrays of a
// 5,500-grain factor cost their page faults at every copy). Lu: from
// allocate_simplicial_ldl, Lu->n == L->n, Lu->nzmax >= L->xsize.
void copy_to_simplicial_ldl(const cholmod_factor* L, cholmod_factor* Lu);

}  // namespace dda

#endif  // DDA_HAVE_CHOLMOD
