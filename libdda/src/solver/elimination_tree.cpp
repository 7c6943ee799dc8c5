// SPDX-License-Identifier: MIT
// The elimination tree of a CHOLMOD factor, simplicial or supernodal, its entry counts and each
// block's path work: what a low-rank update costs and which columns it changes.
#ifdef DDA_HAVE_CHOLMOD

#include <algorithm>
#include <vector>

#include "solver_internal.h"

namespace dda::solver_detail {

// Entries of a simplicial factor, and its elimination tree: the parent of column k is the
// smallest row below k in column k (-1: a root).
size_t simplicial_entries(const cholmod_factor* L) {
  const int* nz = static_cast<const int*>(L->nz);
  size_t total = 0;
  for (size_t k = 0; k < L->n; ++k) total += static_cast<size_t>(nz[k]);
  return total;
}
// The elimination tree of a supernodal L's pattern, from its supernodes alone: within a
// supernode each column's parent is the next column; the last one's is the first row below the
// diagonal block (-1 at a root). Also the tree of a simplicial copy of L (copy_to_simplicial_ldl)
// whose columns have not grown.
std::vector<int> supernodal_etree(const cholmod_factor* L) {
  const int* super = static_cast<const int*>(L->super);
  const int* pi = static_cast<const int*>(L->pi);
  const int* ls = static_cast<const int*>(L->s);
  std::vector<int> parent(L->n, -1);
  for (size_t sn = 0; sn < L->nsuper; ++sn) {
    const int k1 = super[sn], k2 = super[sn + 1], rows = pi[sn + 1] - pi[sn];
    for (int j = k1; j < k2; ++j) parent[j] = j + 1 < k2 ? j + 1 : (rows > k2 - k1 ? ls[pi[sn] + (k2 - k1)] : -1);
  }
  return parent;
}
// The entries of a simplicial copy of supernodal L: each supernode's lower trapezoid.
size_t supernodal_entries(const cholmod_factor* L) {
  const int* super = static_cast<const int*>(L->super);
  const int* pi = static_cast<const int*>(L->pi);
  size_t total = 0;
  for (size_t sn = 0; sn < L->nsuper; ++sn) {
    const size_t c = super[sn + 1] - super[sn], r = pi[sn + 1] - pi[sn];
    total += c * r - c * (c - 1) / 2;
  }
  return total;
}
std::vector<int> simplicial_etree(const cholmod_factor* L) {
  const int* lp = static_cast<const int*>(L->p);
  const int* li = static_cast<const int*>(L->i);
  const int* nz = static_cast<const int*>(L->nz);
  std::vector<int> parent(L->n, -1);
  for (int k = 0; k < static_cast<int>(L->n); ++k)
    for (int p = lp[k]; p < lp[k] + nz[k]; ++p)
      if (li[p] > k && (parent[k] < 0 || li[p] < parent[k])) parent[k] = li[p];
  return parent;
}

// Per block: the entries of L on the elimination-tree path from the block's first unknown in
// factor order to the root (`inverse_perm`: factor position of each unknown), from a numeric
// factor, simplicial or supernodal. A column's parent is its first row below the diagonal; in a
// supernode, the next column, and for the last one the supernode's first row below its own
// columns. Parents come after their children, so one pass from the end sums the paths.
std::vector<double> block_path_work_of(const cholmod_factor* L, const SolverState& sys,
                                       const std::vector<int>& inverse_perm) {
  const int n = static_cast<int>(L->n);
  std::vector<int> parent;
  std::vector<double> path(n, 0);  // the column's own entries, then its path's
  if (L->is_super) {
    parent = supernodal_etree(L);
    const int* super = static_cast<const int*>(L->super);
    const int* pi = static_cast<const int*>(L->pi);
    for (size_t sn = 0; sn < L->nsuper; ++sn)
      for (int j = super[sn]; j < super[sn + 1]; ++j) path[j] = pi[sn + 1] - pi[sn] - (j - super[sn]);
  } else {
    parent = simplicial_etree(L);
    const int* nz = static_cast<const int*>(L->nz);
    for (int j = 0; j < n; ++j) path[j] = nz[j];
  }
  for (int j = n - 1; j >= 0; --j)
    if (parent[j] >= 0) path[j] += path[parent[j]];
  std::vector<double> work(sys.dof_index.size(), 0);
  for (size_t b = 0; b < sys.dof_index.size(); ++b) {
    int first = n;
    for (int u : sys.dof_index[b])
      if (u >= 0) first = std::min(first, inverse_perm[u]);
    if (first < n) work[b] = path[first];
  }
  return work;
}

}  // namespace dda::solver_detail

#endif  // DDA_HAVE_CHOLMOD
