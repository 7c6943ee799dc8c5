// SPDX-License-Identifier: MIT
// The CHOLMOD path's workspace (CholmodFactor, solver_internal.h): its two CHOLMOD workspaces,
// the factor's memory kept from one factor to the next and the simplicial copy the updates work
// on; and the CHOLMOD view of K and CHOLMOD's failures as SolverErrors.
#ifdef DDA_HAVE_CHOLMOD

#include <cstring>
#include <sstream>
#include <utility>

#include "dda/errors.h"
#include "solver_internal.h"

namespace dda {

CholmodFactor::CholmodFactor(double supernodal_switch) {
  configure(common, supernodal_switch);
  configure(ahead_common, supernodal_switch);
}

void CholmodFactor::configure(cholmod_common& common, double supernodal_switch) {
  cholmod_start(&common);
  common.print = 0;  // failures are reported through SolverError, not printed
  // Supernodal only when the factor is dense enough for BLAS to pay (flops / nnz(L) >=
  // kSupernodalSwitch, dda/solver.h), else simplicial LDL^T, which the low-rank updates use as
  // it is (a copy, no conversion). With the engine's own supernodal kernel the supernodal
  // factors pay from CHOLMOD's own default switch, 40, up (the measurements that set it:
  // docs/performance.md, "the supernodal switch").
  common.supernodal = CHOLMOD_AUTO;
  common.supernodal_switch = supernodal_switch;
  common.final_ll = false;
}

CholmodFactor::~CholmodFactor() {
  if (ahead.valid()) ahead.wait();  // (its factor is freed with the task, in ahead_common)
  ahead = {};
  drop_copy_ahead();
  retire_copy();
  retire_factor();
  if (spare_copy) cholmod_free_factor(&spare_copy, &common);
  free_spare_values();
  cholmod_finish(&common);
  cholmod_finish(&ahead_common);
}

void CholmodFactor::free_spare_values() {
  if (spare_values) cholmod_free(spare_capacity, sizeof(double), spare_values, &common);
  spare_values = nullptr;
  spare_capacity = 0;
}

void CholmodFactor::keep_values(double* values, size_t capacity) {
  if (capacity < spare_capacity) std::swap(values, spare_values), std::swap(capacity, spare_capacity);
  free_spare_values();
  spare_values = values;
  spare_capacity = capacity;
}

void CholmodFactor::retire_factor() {
  drop_copy_ahead();  // (it reads L)
  if (!L) return;
  if (L->is_super && L->x) {
    keep_values(static_cast<double*>(L->x), values_capacity);
    L->x = nullptr;  // (cholmod_free_factor frees only what is left)
    L->xtype = CHOLMOD_PATTERN;
  }
  cholmod_free_factor(&L, &common);
}

bool CholmodFactor::give_values(long& kept) {
  if (fresh_memory || spare_capacity < L->xsize) {
    free_spare_values();
    const size_t capacity = with_room(L->xsize);
    L->x = cholmod_malloc(capacity, sizeof(double), &common);
    if (!L->x) return false;
    values_capacity = capacity;
  } else {
    L->x = spare_values;
    values_capacity = spare_capacity;
    spare_values = nullptr;
    spare_capacity = 0;
    ++kept;
  }
  L->xtype = CHOLMOD_REAL;
  L->dtype = CHOLMOD_DOUBLE;
  L->minor = L->n;
  return true;
}

void CholmodFactor::retire_copy() {
  if (!Lu) return;
  if (spare_copy) cholmod_free_factor(&spare_copy, &common);
  spare_copy = Lu;
  Lu = nullptr;
}

bool CholmodFactor::make_copy(long& kept) {
  if (!L->is_super || fresh_memory) {
    Lu = cholmod_copy_factor(L, &common);
    if (Lu && cholmod_change_factor(CHOLMOD_REAL, false, false, false, true, Lu, &common)) return true;
    if (Lu) cholmod_free_factor(&Lu, &common);
    return false;
  }
  cholmod_factor* copy = take_copy_ahead();
  if (!copy) {
    copy = spare_fitting_copy();
    if (copy)
      ++kept;
    else
      copy = allocate_simplicial_ldl(L->n, with_room(L->xsize), &common);
    if (!copy) return false;
    copy_to_simplicial_ldl(L, copy);
  }
  Lu = copy;
  return true;
}

cholmod_factor* CholmodFactor::spare_fitting_copy() {
  cholmod_factor* copy = spare_copy;
  spare_copy = nullptr;
  // (an update may have reallocated the arrays: CHOLMOD keeps nzmax and the pointers so)
  if (copy && (copy->n != L->n || copy->nzmax < L->xsize || copy->is_super || copy->xtype != CHOLMOD_REAL ||
               !copy->p || !copy->i || !copy->x || !copy->nz || !copy->next || !copy->prev))
    cholmod_free_factor(&copy, &common);
  return copy;
}

void CholmodFactor::start_copy_ahead(TaskSystem& tasks, long& kept) {
  if (!L || !L->is_super || !L->x || Lu || copy_ahead.valid() || fresh_memory) return;
  pending_copy = spare_fitting_copy();
  if (!pending_copy) return;
  ++kept;
  cholmod_factor* to = pending_copy;
  const cholmod_factor* from = L;
  copy_ahead = Task<void>::start(tasks, [from, to] { copy_to_simplicial_ldl(from, to); });
}

cholmod_factor* CholmodFactor::take_copy_ahead() {
  if (!copy_ahead.valid()) return nullptr;
  copy_ahead.get();
  cholmod_factor* copy = pending_copy;
  pending_copy = nullptr;
  return copy;
}

void CholmodFactor::drop_copy_ahead() {
  cholmod_factor* copy = take_copy_ahead();
  if (!copy) return;
  if (spare_copy) cholmod_free_factor(&spare_copy, &common);
  spare_copy = copy;
}

}  // namespace dda

namespace dda::solver_detail {

// A CHOLMOD view of K (lower triangle, CSC, int indices), no copy.
cholmod_sparse view(SolverState::SparseMatrix& K) {
  return lower_triangle_view(static_cast<size_t>(K.rows()), static_cast<size_t>(K.nonZeros()), K.outerIndexPtr(),
                             K.innerIndexPtr(), K.valuePtr());
}

cholmod_sparse lower_triangle_view(size_t n, size_t entries, int* p, int* i, double* x) {
  cholmod_sparse A;
  std::memset(&A, 0, sizeof A);
  A.nrow = A.ncol = n;
  A.nzmax = entries;
  A.p = p;
  A.i = i;
  A.x = x;
  A.stype = -1;
  A.itype = CHOLMOD_INT;
  A.xtype = x ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  return A;
}

[[noreturn]] void throw_cholmod(long step, const cholmod_common& c, const char* what) {
  std::ostringstream msg;
  msg << "CHOLMOD " << what << " failed at step " << step << " (status " << c.status << ")";
  throw SolverError(msg.str(), step);
}

[[noreturn]] void throw_cholmod(const World& world, const cholmod_common& c, const char* what) {
  throw_cholmod(world.step_count(), c, what);
}

}  // namespace dda::solver_detail

#endif  // DDA_HAVE_CHOLMOD
