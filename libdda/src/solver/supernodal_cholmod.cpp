// SPDX-License-Identifier: MIT
#include "supernodal_cholmod.h"

#ifdef DDA_HAVE_CHOLMOD

#include <algorithm>

// The view reads cholmod_factor's supernodal fields (super, pi, px, s, x, int indices) as
// CHOLMOD 3 lays them out. libdda/CMakeLists.txt refuses a CHOLMOD of another major version at
// configure time; this keeps another version's header from compiling the view.
static_assert(CHOLMOD_MAIN_VERSION == 3,
              "supernodal_cholmod.cpp is written against CHOLMOD 3's factor layout (CHOLMOD_MAIN_VERSION 3)");

namespace dda {

SupernodalFactor supernodal_view(const cholmod_factor* L) {
  SupernodalFactor f;
  f.n = static_cast<int>(L->n);
  f.nsuper = static_cast<int>(L->nsuper);
  f.super = static_cast<const int*>(L->super);
  f.pi = static_cast<const int*>(L->pi);
  f.px = static_cast<const int*>(L->px);
  f.s = static_cast<const int*>(L->s);
  f.perm = static_cast<const int*>(L->Perm);
  f.x = static_cast<double*>(L->x);
  f.xsize = L->xsize;
  return f;
}

cholmod_factor* allocate_simplicial_ldl(size_t n, size_t capacity, cholmod_common* c) {
  cholmod_factor* F = cholmod_allocate_factor(n, c);  // simplicial symbolic: Perm and ColCount
  if (!F) return nullptr;
  F->p = cholmod_malloc(n + 1, sizeof(int), c);
  F->nz = cholmod_malloc(n, sizeof(int), c);
  F->next = cholmod_malloc(n + 2, sizeof(int), c);
  F->prev = cholmod_malloc(n + 2, sizeof(int), c);
  F->i = cholmod_malloc(capacity, sizeof(int), c);
  F->x = cholmod_malloc(capacity, sizeof(double), c);
  F->nzmax = capacity;  // (cholmod_free_factor frees i and x by it)
  F->xtype = CHOLMOD_REAL;
  F->dtype = CHOLMOD_DOUBLE;
  F->is_ll = false;
  F->is_super = false;
  if (c->status < CHOLMOD_OK) cholmod_free_factor(&F, c);
  return F;
}

void copy_to_simplicial_ldl(const cholmod_factor* L, cholmod_factor* Lu) {
  const SupernodalFactor from = supernodal_view(L);
  const int n = from.n;
  std::copy_n(from.perm, n, static_cast<int*>(Lu->Perm));
  std::copy_n(static_cast<const int*>(L->ColCount), n, static_cast<int*>(Lu->ColCount));
  Lu->ordering = L->ordering;
  Lu->minor = L->minor;
  Lu->is_ll = false;
  Lu->is_super = false;
  Lu->is_monotonic = true;
  // The columns in their natural order: a doubly linked list with head n + 1 and tail n.
  int* next = static_cast<int*>(Lu->next);
  int* prev = static_cast<int*>(Lu->prev);
  for (int j = 0; j < n; ++j) {
    next[j] = j + 1;
    prev[j] = j - 1;
  }
  next[n + 1] = 0;
  prev[n + 1] = -1;
  next[n] = -1;
  prev[n] = n - 1;
  prev[0] = n + 1;
  write_simplicial_ldl(from, static_cast<int*>(Lu->p), static_cast<int*>(Lu->nz), static_cast<int*>(Lu->i),
                       static_cast<double*>(Lu->x));
}

}  // namespace dda

#endif  // DDA_HAVE_CHOLMOD
