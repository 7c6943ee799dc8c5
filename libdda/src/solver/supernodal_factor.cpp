// SPDX-License-Identifier: MIT
#include "supernodal_factor.h"

#ifdef DDA_HAVE_CHOLMOD

#include <algorithm>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <queue>

#include "group_by_key.h"

// The BLAS and LAPACK under CHOLMOD, through their own headers (found by libdda/CMakeLists.txt):
// CBLAS in column-major order, which calls the routines cholmod_factorize calls with the same
// arguments, and LAPACK's declaration of its Fortran dpotrf.
#include <cblas.h>
#include <lapack.h>

namespace dda {

SupernodalPlan plan_supernodal(const SupernodalFactor& lay, const int* outer, const int* inner) {
  SupernodalPlan plan;
  plan.n = lay.n;
  plan.nsuper = lay.nsuper;
  const int n = plan.n, ns = plan.nsuper;
  std::vector<int> column_super(n);  // per column (factor order): its supernode
  for (int k = 0; k < ns; ++k)
    for (int j = lay.super[k]; j < lay.super[k + 1]; ++j) column_super[j] = k;
  // Tree and update lists: d updates every supernode that holds one of its rows below its own
  // columns (its rows ascend, so those in one supernode form one run); the first of them is
  // its parent. Found with d ascending, which each target's list keeps.
  struct Update {
    int d, row, inside;
  };
  std::vector<Update> found;
  std::vector<std::pair<int, int>> by_target;  // (s, index into found)
  plan.parent.assign(ns, -1);
  for (int d = 0; d < ns; ++d) {
    const int* rows = lay.s + lay.pi[d];
    for (int q = lay.columns(d); q < lay.rows(d);) {
      const int s = column_super[rows[q]];
      const int first = q;
      while (q < lay.rows(d) && rows[q] < lay.super[s + 1]) ++q;
      if (plan.parent[d] < 0) plan.parent[d] = s;
      by_target.emplace_back(s, static_cast<int>(found.size()));
      found.push_back({d, first, q - first});
    }
  }
  std::vector<int> order;
  group_by_key(ns, by_target, plan.update_begin, order);
  plan.update_from.resize(order.size());
  plan.update_row.resize(order.size());
  plan.update_inside.resize(order.size());
  // Each update's place, the largest update buffer, and the flops of the whole factorisation:
  // per supernode its potrf and trsm, then the syrk and gemm of its updates.
  for (int s = 0; s < ns; ++s) {
    const double c = lay.columns(s), r = lay.rows(s);
    double f = c * c * c / 3 + (r - c) * c * c;
    for (int u = plan.update_begin[s]; u < plan.update_begin[s + 1]; ++u) {
      const Update& up = found[order[u]];
      plan.update_from[u] = up.d;
      plan.update_row[u] = up.row;
      plan.update_inside[u] = up.inside;
      const double r1 = up.inside, r2 = lay.rows(up.d) - up.row;
      f += 2.0 * lay.columns(up.d) * r1 * (r2 - r1 / 2);
      plan.update_buffer = std::max(plan.update_buffer, static_cast<size_t>(r1 * r2));
    }
    plan.total_flops += f;
  }
  // K's values by supernode, with their places in L.x: entry (r, c) of K (r >= c) is entry
  // (max, min) of P K P^T in the factor's numbering.
  const int* perm = lay.perm;
  std::vector<int> inverse(n);
  for (int k = 0; k < n; ++k) inverse[perm[k]] = k;
  const size_t k_nonzeros = static_cast<size_t>(outer[n]);
  std::vector<int> factor_row(k_nonzeros);
  std::vector<std::pair<int, int>> by_column;  // (factor column, value index)
  by_column.reserve(k_nonzeros);
  for (int c = 0; c < n; ++c)
    for (int p = outer[c]; p < outer[c + 1]; ++p) {
      const int a = inverse[inner[p]], b = inverse[c];
      by_column.emplace_back(std::min(a, b), p);
      factor_row[p] = std::max(a, b);
    }
  std::vector<int> column_begin, column_values;
  group_by_key(n, by_column, column_begin, column_values);
  std::vector<int> position(n, -1);  // row -> its place in the current supernode's row list
  plan.entry_begin.assign(static_cast<size_t>(ns) + 1, 0);
  plan.entry_value.reserve(k_nonzeros);
  plan.entry_target.reserve(k_nonzeros);
  for (int s = 0; s < ns; ++s) {
    const int* rows = lay.s + lay.pi[s];
    const int nsrow = lay.rows(s);
    for (int q = 0; q < nsrow; ++q) position[rows[q]] = q;
    for (int j = lay.super[s]; j < lay.super[s + 1]; ++j)
      for (int e = column_begin[j]; e < column_begin[j + 1]; ++e) {
        const int p = column_values[e];
        plan.entry_value.push_back(p);
        plan.entry_target.push_back(lay.px[s] + static_cast<long>(j - lay.super[s]) * nsrow + position[factor_row[p]]);
      }
    plan.entry_begin[s + 1] = static_cast<int>(plan.entry_value.size());
  }
  return plan;
}

namespace {

// One thread's scratch: each row's place in the supernode being computed, and the buffer of a
// descendant's update.
struct Workspace {
  std::vector<int> position;
  std::vector<double> update;
};

// Computes supernode s of L from K's values and its (final) descendants: L(s) = K(s) - sum over
// descendants d of L(d rows in s and below) L(d rows in s)^T, then the Cholesky factor of the
// diagonal block and the triangular solve below it. False when the diagonal block is not
// positive definite (*bad_column: its first bad column, factor order).
bool compute_supernode(const SupernodalPlan& plan, const SupernodalFactor& lay, const double* values, double* x, int s,
                       Workspace& w, int* bad_column) {
  const int k1 = lay.super[s], k2 = lay.super[s + 1], nscol = k2 - k1, nsrow = lay.rows(s);
  const int* rows = lay.s + lay.pi[s];
  double* ls = x + lay.px[s];
  std::fill(ls, ls + static_cast<size_t>(nsrow) * nscol, 0.0);
  for (int e = plan.entry_begin[s]; e < plan.entry_begin[s + 1]; ++e) x[plan.entry_target[e]] = values[plan.entry_value[e]];
  for (int q = 0; q < nsrow; ++q) w.position[rows[q]] = q;
  for (int u = plan.update_begin[s]; u < plan.update_begin[s + 1]; ++u) {
    const int d = plan.update_from[u], pos = plan.update_row[u];
    const int ndcol = lay.columns(d), ndrow = lay.rows(d);
    const int* drows = lay.s + lay.pi[d];
    const int r1 = plan.update_inside[u], r2 = ndrow - pos, r3 = r2 - r1;
    const double* ld = x + lay.px[d] + pos;  // rows pos.. of d, leading dimension ndrow
    double* c = w.update.data();             // r2 x r1, leading dimension r2
    cblas_dsyrk(CblasColMajor, CblasLower, CblasNoTrans, r1, ndcol, 1.0, ld, ndrow, 0.0, c, r2);
    if (r3 > 0)
      cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, r3, r1, ndcol, 1.0, ld + r1, ndrow, ld, ndrow, 0.0, c + r1,
                  r2);
    for (int j = 0; j < r1; ++j) {
      double* target = ls + static_cast<size_t>(drows[pos + j] - k1) * nsrow;
      const double* cj = c + static_cast<size_t>(j) * r2;
      for (int i = j; i < r2; ++i) target[w.position[drows[pos + i]]] -= cj[i];
    }
  }
  lapack_int info = 0;
  LAPACK_dpotrf("L", &nscol, ls, &nsrow, &info);
  if (info != 0) {
    *bad_column = k1 + std::max(0, info - 1);
    return false;
  }
  const int below = nsrow - nscol;
  if (below > 0)
    cblas_dtrsm(CblasColMajor, CblasRight, CblasLower, CblasTrans, CblasNonUnit, below, nscol, 1.0, ls, nsrow,
                ls + nscol, nsrow);
  return true;
}

}  // namespace

int factorize_supernodal(const SupernodalPlan& plan, const double* values, const SupernodalFactor& lay,
                         TaskSystem& tasks) {
  double* x = lay.x;
  const int ns = plan.nsuper;
  // A supernode is ready when every child it waits for is done (left-looking: it reads only
  // its descendants, each final once computed).
  std::vector<int> waiting(ns, 0);
  const int to_do = ns;
  for (int s = 0; s < ns; ++s)
    if (plan.parent[s] >= 0) ++waiting[plan.parent[s]];
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;  // lowest first: postorder
  for (int s = 0; s < ns; ++s)
    if (waiting[s] == 0) ready.push(s);
  std::mutex m;
  std::condition_variable cv;
  int done = 0, bad = -1;
  const int workers = std::max(1, std::min(tasks.threads(), to_do));
  std::vector<Workspace> spaces(workers);  // allocated here: a helper thread must not throw
  for (Workspace& w : spaces) {
    w.position.assign(plan.n, 0);
    w.update.resize(std::max<size_t>(plan.update_buffer, 1));
  }
  auto work = [&](Workspace& w) {
    std::unique_lock<std::mutex> lock(m);
    for (;;) {
      cv.wait(lock, [&] { return !ready.empty() || done == to_do || bad >= 0; });
      if (done == to_do || bad >= 0) return;
      const int s = ready.top();
      ready.pop();
      lock.unlock();
      int bad_column = -1;
      const bool ok = compute_supernode(plan, lay, values, x, s, w, &bad_column);
      lock.lock();
      if (!ok) {
        bad = bad < 0 ? bad_column : std::min(bad, bad_column);
        cv.notify_all();
        return;
      }
      ++done;
      const int p = plan.parent[s];
      if (p >= 0 && --waiting[p] == 0) ready.push(p);
      cv.notify_all();
    }
  };
  std::vector<std::uint64_t> helpers;
  for (int t = 1; t < workers; ++t) helpers.push_back(tasks.enqueue([&work, &w = spaces[t]] { work(w); }));
  work(spaces[0]);
  for (const std::uint64_t ticket : helpers) tasks.finish(ticket);
  return bad;
}

void write_simplicial_ldl(const SupernodalFactor& lay, int* lp, int* lnz, int* li, double* to) {
  const double* from = lay.x;
  for (int s = 0; s < lay.nsuper; ++s) {
    const int k1 = lay.super[s], nscol = lay.columns(s), nsrow = lay.rows(s), psi = lay.pi[s], psx = lay.px[s];
    for (int jj = 0; jj < nscol; ++jj) {
      const int j = k1 + jj;
      const int p = psx + jj + jj * nsrow;  // L(j, j), first in column j
      double ljj = from[p];
      if (ljj <= 0) {
        to[p] = ljj;  // not positive definite: copied undivided, as CHOLMOD does
        ljj = 1;
      } else {
        to[p] = ljj * ljj;
      }
      lp[j] = p;
      li[p] = j;
      lnz[j] = nsrow - jj;
      for (int ii = jj + 1; ii < nsrow; ++ii) {
        li[p + ii - jj] = lay.s[psi + ii];
        to[p + ii - jj] = from[p + ii - jj] / ljj;
      }
    }
  }
  lp[lay.n] = static_cast<int>(lay.xsize);  // the end of the columns' space (where a moved column would go)
}

}  // namespace dda

#endif  // DDA_HAVE_CHOLMOD
