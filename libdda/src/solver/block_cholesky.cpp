// SPDX-License-Identifier: MIT
// The block Cholesky path (block_cholesky.h): AMD on the block graph, the symbolic factor by the
// elimination tree, and a left-looking numeric L D L^T and solve over 6 x 6 blocks.
#include "block_cholesky.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "dda/world.h"
#include "solver_internal.h"

namespace dda::solver_detail {

namespace {
using Block = BlockFactor::Block;
using Vector = BlockFactor::Vector;

// The fill-reducing order of the block graph's vertices (AMD): order[new] = old. `adjacent` is
// the graph in CSR form (both directions).
std::vector<int> block_ordering(int vertices, const std::vector<int>& begin, const std::vector<int>& adjacent) {
  Eigen::SparseMatrix<int, Eigen::ColMajor, int> graph(vertices, vertices);
  graph.resizeNonZeros(static_cast<Eigen::Index>(adjacent.size()));
  std::copy(begin.begin(), begin.end(), graph.outerIndexPtr());
  std::copy(adjacent.begin(), adjacent.end(), graph.innerIndexPtr());
  std::fill_n(graph.valuePtr(), adjacent.size(), 1);
  // Eigen's AMD returns the inverse permutation (as its SimplicialCholesky reads it): entry
  // `new` holds the old index.
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
  Eigen::AMDOrdering<int>()(graph, inverse);
  return {inverse.indices().data(), inverse.indices().data() + vertices};
}

// In-place L D L^T of the lower triangle of a 6 x 6 block: its strict lower triangle becomes the
// unit-diagonal L, pivot[c] gets D(c, c). Stops at the first pivot that is not positive (returns
// its index; 6 when all are). (L D L^T rather than L L^T: no square roots, so that a diagonal K
// is solved with one rounding per unknown, as a free block's inertia term is.)
int ldlt6(Block& a, double* pivot) {
  for (int c = 0; c < 6; ++c) {
    double w[6];
    double d = a(c, c);
    for (int k = 0; k < c; ++k) {
      w[k] = a(c, k) * pivot[k];
      d -= a(c, k) * w[k];
    }
    pivot[c] = d;
    if (!(d > 0)) return c;
    for (int r = c + 1; r < 6; ++r) {
      double s = a(r, c);
      for (int k = 0; k < c; ++k) s -= a(r, k) * w[k];
      a(r, c) = s / d;
    }
  }
  return 6;
}

// x := x L^-T D^-1 for the unit lower-triangular L and the pivots D (the off-diagonal blocks of
// a column: L(r, j) = A(r, j) L(j, j)^-T D(j)^-1).
void solve_right_transposed(const Block& l, const double* pivot, Block& x) {
  for (int c = 0; c < 6; ++c)
    for (int k = 0; k < c; ++k) x.col(c) -= x.col(k) * l(c, k);
  for (int c = 0; c < 6; ++c) x.col(c) /= pivot[c];
}

void solve_unit_lower(const Block& l, Vector& v) {
  for (int c = 0; c < 6; ++c)
    for (int k = 0; k < c; ++k) v(c) -= l(c, k) * v(k);
}

void solve_unit_lower_transposed(const Block& l, Vector& v) {
  for (int c = 5; c >= 0; --c)
    for (int k = c + 1; k < 6; ++k) v(c) -= l(k, c) * v(k);
}
}  // namespace

void analyse_blocks(const World& world, const SolverState& sys, BlockFactor& f) {
  const int blocks = static_cast<int>(sys.dof_index.size());
  // Graph vertices: the blocks with free unknowns, in block order.
  std::vector<int> vertex_of_block(blocks, -1), block_of_vertex;
  for (int i = 0; i < blocks; ++i)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[i][a] >= 0) {
        vertex_of_block[i] = static_cast<int>(block_of_vertex.size());
        block_of_vertex.push_back(i);
        break;
      }
  const int n = static_cast<int>(block_of_vertex.size());
  // Edges: the off-diagonal slots between two such blocks (slots after the diagonal ones).
  std::vector<std::pair<int, int>> edges;
  for (size_t s = static_cast<size_t>(blocks); s < sys.slots.size(); ++s) {
    const int u = vertex_of_block[sys.slots[s].first], v = vertex_of_block[sys.slots[s].second];
    if (u >= 0 && v >= 0) {
      edges.emplace_back(u, v);
      edges.emplace_back(v, u);
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<int> begin(n + 1, 0), adjacent(edges.size());
  for (size_t e = 0; e < edges.size(); ++e) {
    ++begin[edges[e].first + 1];
    adjacent[e] = edges[e].second;
  }
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  const std::vector<int> order = block_ordering(n, begin, adjacent);

  f.nodes = n;
  f.block_of_node.resize(n);
  f.node_of_block.assign(blocks, -1);
  std::vector<int> node_of_vertex(n);
  for (int j = 0; j < n; ++j) {
    node_of_vertex[order[j]] = j;
    f.block_of_node[j] = block_of_vertex[order[j]];
    f.node_of_block[f.block_of_node[j]] = j;
  }
  // Symbolic factor: column j's rows are its later neighbours and its children's rows other than
  // j, the parent of a column being its first row (the elimination tree).
  std::vector<std::vector<int>> column(n), children(n);
  std::vector<int> mark(n, -1);
  for (int j = 0; j < n; ++j) {
    std::vector<int>& rows = column[j];
    mark[j] = j;
    const int v = order[j];
    for (int q = begin[v]; q < begin[v + 1]; ++q) {
      const int r = node_of_vertex[adjacent[q]];
      if (r > j && mark[r] != j) {
        mark[r] = j;
        rows.push_back(r);
      }
    }
    for (int c : children[j])
      for (int r : column[c])
        if (mark[r] != j) {
          mark[r] = j;
          rows.push_back(r);
        }
    std::sort(rows.begin(), rows.end());
    if (!rows.empty()) children[rows.front()].push_back(j);
  }
  f.column_begin.assign(n + 1, 0);
  for (int j = 0; j < n; ++j) f.column_begin[j + 1] = f.column_begin[j] + static_cast<int>(column[j].size());
  f.rows.clear();
  f.rows.reserve(f.column_begin[n]);
  for (int j = 0; j < n; ++j) f.rows.insert(f.rows.end(), column[j].begin(), column[j].end());
  f.row_begin.assign(n + 1, 0);
  for (int r : f.rows) ++f.row_begin[r + 1];
  std::partial_sum(f.row_begin.begin(), f.row_begin.end(), f.row_begin.begin());
  f.row_blocks.resize(f.rows.size());
  f.row_columns.resize(f.rows.size());
  std::vector<int> fill(f.row_begin.begin(), f.row_begin.end() - 1);
  for (int k = 0; k < n; ++k)  // columns in increasing order: each row's list comes out sorted
    for (int q = f.column_begin[k]; q < f.column_begin[k + 1]; ++q) {
      f.row_columns[fill[f.rows[q]]] = k;
      f.row_blocks[fill[f.rows[q]]++] = q;
    }

  // Where each stored scalar comes from in K. A slot's entry a * 6 + c is its coupling's
  // (unknown a of the lower block, unknown c of the higher one): solver/pattern.cpp.
  const size_t stored = 36 * (static_cast<size_t>(n) + f.rows.size());
  f.source.assign(stored, -1);
  f.free_mask.assign(n, 0);
  f.stored_diagonal.assign(6 * static_cast<size_t>(n), 0.0);
  f.scalar_entries = 0;
  std::vector<int> free_count(n, 0);
  for (int j = 0; j < n; ++j) {
    const int i = f.block_of_node[j];
    const std::array<int, 36>& e = sys.slot_entries[sys.diagonal_slot[i]];
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[i][a] >= 0) {
        f.free_mask[j] |= static_cast<unsigned char>(1u << a);
        ++free_count[j];
      }
    for (int c = 0; c < 6; ++c)
      for (int r = c; r < 6; ++r) f.source[36 * static_cast<size_t>(j) + c * 6 + r] = e[r * 6 + c];
    f.scalar_entries += free_count[j] * (free_count[j] + 1) / 2.0;
  }
  for (size_t s = static_cast<size_t>(blocks); s < sys.slots.size(); ++s) {
    const auto [lo, hi] = sys.slots[s];
    const int nl = f.node_of_block[lo], nh = f.node_of_block[hi];
    if (nl < 0 || nh < 0) continue;
    const bool high_row = nh > nl;  // the block is L(nh, nl), K(hi, lo) = coupling^T
    const int row = high_row ? nh : nl, col = high_row ? nl : nh;
    const int q = static_cast<int>(std::lower_bound(f.rows.begin() + f.column_begin[col],
                                                    f.rows.begin() + f.column_begin[col + 1], row) -
                                   f.rows.begin());
    const std::array<int, 36>& e = sys.slot_entries[s];
    int* to = f.source.data() + 36 * (static_cast<size_t>(n) + q);
    for (int c = 0; c < 6; ++c)
      for (int r = 0; r < 6; ++r) to[c * 6 + r] = high_row ? e[c * 6 + r] : e[r * 6 + c];
  }
  for (int j = 0; j < n; ++j)
    for (int q = f.column_begin[j]; q < f.column_begin[j + 1]; ++q) f.scalar_entries += free_count[j] * free_count[f.rows[q]];
  f.diagonal.resize(n);
  f.pivots.resize(6 * static_cast<size_t>(n));
  f.off.resize(f.rows.size());
  f.position.assign(n, -1);
  f.rhs.resize(n);
  if (sys.diagnostics.trace_solver)
    std::fprintf(stderr, "libdda solver: step %ld analysis (blocks, AMD): %d blocks, %zu blocks below the diagonal, nnz(L) %.0f\n",
                 world.step_count(), n, f.rows.size(), f.scalar_entries);
}

namespace {
// Loads column j of the factor (its diagonal block and the blocks below it) with K's values;
// a prescribed unknown gets the identity.
void load_column(BlockFactor& f, const double* values, int j) {
  const int n = f.nodes;
  double* to = f.diagonal[j].data();
  const int* source = f.source.data() + 36 * static_cast<size_t>(j);
  for (int t = 0; t < 36; ++t) to[t] = source[t] >= 0 ? values[source[t]] : 0.0;
  for (int a = 0; a < 6; ++a) {
    const bool free = f.free_mask[j] >> a & 1;
    f.stored_diagonal[6 * static_cast<size_t>(j) + a] = free ? f.diagonal[j](a, a) : 1.0;
    if (!free) f.diagonal[j](a, a) = 1.0;
  }
  for (int q = f.column_begin[j]; q < f.column_begin[j + 1]; ++q) {
    double* off = f.off[q].data();
    const int* from = f.source.data() + 36 * (static_cast<size_t>(n) + q);
    for (int t = 0; t < 36; ++t) off[t] = from[t] >= 0 ? values[from[t]] : 0.0;
  }
}

// Column j of L and D from its loaded values and the finished columns k < j of row j
// (left-looking): it reads nothing else, so a column whose inputs did not change comes out with
// the same bits.
void factor_column(const World& world, const SolverState& sys, BlockFactor& f, int j) {
  using Block = BlockFactor::Block;
  using Vector = BlockFactor::Vector;
  for (int q = f.column_begin[j]; q < f.column_begin[j + 1]; ++q) f.position[f.rows[q]] = q;
  Block& d = f.diagonal[j];
  for (int p = f.row_begin[j]; p < f.row_begin[j + 1]; ++p) {
    const int qk = f.row_blocks[p];  // L(j, k), in column k
    const Block ljk_t = Eigen::Map<const Vector>(&f.pivots[6 * static_cast<size_t>(f.row_columns[p])]).asDiagonal() *
                        f.off[qk].transpose();  // D(k) L(j, k)^T
    d.noalias() -= f.off[qk] * ljk_t;
    // The rows of column k after j are rows of column j too (they fill it).
    const int k_end = f.column_begin[f.row_columns[p] + 1];
    for (int q2 = qk + 1; q2 < k_end; ++q2) f.off[f.position[f.rows[q2]]].noalias() -= f.off[q2] * ljk_t;
  }
  double* pivot = &f.pivots[6 * static_cast<size_t>(j)];
  const int stop = ldlt6(d, pivot);
  const int block = f.block_of_node[j];
  for (int a = 0; a < 6; ++a) {
    if (!(f.free_mask[j] >> a & 1)) continue;
    if (a >= stop || !pivot_holds(pivot[a], f.stored_diagonal[6 * static_cast<size_t>(j) + a]))
      throw_singular(world, sys, sys.dof_index[block][a]);
  }
  if (stop < 6) throw_singular(world, sys, -1);  // (not reached: a padded pivot is 1)
  for (int q = f.column_begin[j]; q < f.column_begin[j + 1]; ++q) solve_right_transposed(d, pivot, f.off[q]);
}

// Marks in f.changed the columns whose factor a change of K in `slots` changes: the column
// holding each slot's blocks, and its ancestors in the elimination tree (the parent of column j
// is its first row below the diagonal). Returns the first marked column, or f.nodes.
int mark_changed_columns(const SolverState& sys, BlockFactor& f, const std::vector<int>& slots) {
  f.changed.assign(static_cast<size_t>(f.nodes), 0);
  int first = f.nodes;
  for (int slot : slots) {
    const int nl = f.node_of_block[sys.slots[slot].first], nh = f.node_of_block[sys.slots[slot].second];
    if (nl < 0 || nh < 0) continue;  // (a block without free unknowns has no entry of K)
    for (int j = std::min(nl, nh); j >= 0 && !f.changed[j];
         j = f.column_begin[j] < f.column_begin[j + 1] ? f.rows[f.column_begin[j]] : -1) {
      f.changed[j] = 1;
      first = std::min(first, j);
    }
  }
  return first;
}
}  // namespace

void factor_blocks(const World& world, SolverState& sys) {
  if (!sys.blocks) sys.blocks = std::make_unique<BlockFactor>();
  BlockFactor& f = *sys.blocks;
  if (!sys.analysed) {
    const auto t0 = Clock::now();
    analyse_blocks(world, sys, f);
    sys.analysed = true;
    sys.factorizations_since_analysis = 0;
    ++sys.analyses;
    sys.analyse_seconds = seconds_since(t0);
    sys.factor_nonzeros = f.scalar_entries;
  }
  // Only the columns that K's rewritten slots reach are redone when K is the last factor's but
  // for them (assemble_contact after state changes): every other column's inputs are as they
  // were, and each column is computed as in a full factorisation, so the factor's bits are a
  // full factorisation's.
  const bool partial = sys.k_matches_factor && sys.factorizations_since_analysis > 0;
  sys.k_matches_factor = false;  // (until this factorisation has finished)
  const int n = f.nodes;
  if (n == 0) return;
  const double* values = sys.K.valuePtr();
  // (Column j's factor writes only its own blocks, so each column is loaded just before it.)
  for (int j = partial ? mark_changed_columns(sys, f, sys.slots_since_factor) : 0; j < n; ++j) {
    if (partial && !f.changed[j]) continue;
    load_column(f, values, j);
    factor_column(world, sys, f, j);
    if (partial) ++sys.refactored_columns;
  }
  if (partial) ++sys.partial_refactorizations;
  ++sys.factorizations;
  ++sys.factorizations_since_analysis;
  sys.k_matches_factor = true;
  sys.slots_since_factor.clear();
}

void solve_blocks(SolverState& sys, Eigen::VectorXd& x) {
  BlockFactor& f = *sys.blocks;
  const int n = f.nodes;
  for (int j = 0; j < n; ++j) {
    const std::array<int, 6>& dof = sys.dof_index[f.block_of_node[j]];
    for (int a = 0; a < 6; ++a) f.rhs[j](a) = dof[a] >= 0 ? sys.F[dof[a]] : 0.0;
  }
  for (int j = 0; j < n; ++j) {
    solve_unit_lower(f.diagonal[j], f.rhs[j]);
    for (int q = f.column_begin[j]; q < f.column_begin[j + 1]; ++q) f.rhs[f.rows[q]].noalias() -= f.off[q] * f.rhs[j];
  }
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 6; ++a) f.rhs[j](a) /= f.pivots[6 * static_cast<size_t>(j) + a];
  for (int j = n - 1; j >= 0; --j) {
    for (int q = f.column_begin[j]; q < f.column_begin[j + 1]; ++q)
      f.rhs[j].noalias() -= f.off[q].transpose() * f.rhs[f.rows[q]];
    solve_unit_lower_transposed(f.diagonal[j], f.rhs[j]);
  }
  x.resize(sys.unknowns);
  for (int j = 0; j < n; ++j) {
    const std::array<int, 6>& dof = sys.dof_index[f.block_of_node[j]];
    for (int a = 0; a < 6; ++a)
      if (dof[a] >= 0) x[dof[a]] = f.rhs[j](a);
  }
}

}  // namespace dda::solver_detail
