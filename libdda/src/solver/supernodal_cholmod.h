// SPDX-License-Identifier: MIT
// The supernodal kernel (supernodal_factor.h) on CHOLMOD's factors (internal to the solver,
// libdda/src/solver/; built with CHOLMOD only): the kernel's own factor type as a view of a
// CHOLMOD supernodal factor, and the simplicial LDL^T copy that cholmod_updown updates.
#pragma once

#ifdef DDA_HAVE_CHOLMOD

#include <cholmod.h>

#include "supernodal_factor.h"

namespace dda {

// The kernel's view of CHOLMOD supernodal factor L (cholmod_analyze's symbolic factor, or a
// numeric LL^T one): L's own arrays (super, pi, px, s, Perm, x), which the view neither copies
// nor owns. x is null while L is symbolic (enough for plan_supernodal); the view reads L's
// fields when made, so it is made again after anything that reallocates them.
SupernodalFactor supernodal_view(const cholmod_factor* L);

// A simplicial numeric LDL^T factor of n unknowns, real, with room for `capacity` entries
// (nzmax), its arrays allocated in `c` and not yet filled (copy_to_simplicial_ldl fills them).
// Null if memory ran out (c->status says so).
cholmod_factor* allocate_simplicial_ldl(size_t n, size_t capacity, cholmod_common* c);

// Writes the numeric supernodal LL^T factor L into Lu as the simplicial LDL^T factor, unpacked
// and monotonic, that cholmod_change_factor(CHOLMOD_REAL, false, false, false, true, ...) makes
// of cholmod_copy_factor(L), with the same bits (write_simplicial_ldl); but into Lu's arrays,
// which are kept from one copy to the next instead of allocated afresh (fresh arrays of a
// 5,500-grain factor cost their page faults at every copy). Lu: from
// allocate_simplicial_ldl, Lu->n == L->n, Lu->nzmax >= L->xsize.
void copy_to_simplicial_ldl(const cholmod_factor* L, cholmod_factor* Lu);

}  // namespace dda

#endif  // DDA_HAVE_CHOLMOD
