// SPDX-License-Identifier: MIT
// The only translation unit that includes CGAL triangulations.
#include "dda/analysis/neighbours.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace dda::analysis {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

using Dt_vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Dt_tds = CGAL::Triangulation_data_structure_2<Dt_vb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Dt_tds>;

using Rt_vb0 = CGAL::Regular_triangulation_vertex_base_2<K>;
using Rt_vb = CGAL::Triangulation_vertex_base_with_info_2<int, K, Rt_vb0>;
using Rt_fb = CGAL::Regular_triangulation_face_base_2<K>;
using Rt_tds = CGAL::Triangulation_data_structure_2<Rt_vb, Rt_fb>;
using Regular = CGAL::Regular_triangulation_2<K, Rt_tds>;

// Odd size, non-finite values and coincident points are caught here, before CGAL (which
// would silently merge coincident points).
std::size_t check_points(std::span<const double> xy, const char* who) {
  if (xy.size() % 2 != 0)
    throw std::invalid_argument(std::string(who) + ": xy has odd size " + std::to_string(xy.size()));
  const std::size_t n = xy.size() / 2;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(xy[2 * i]) || !std::isfinite(xy[2 * i + 1]))
      throw std::invalid_argument(std::string(who) + ": point " + std::to_string(i) + " is not finite");
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int i) { return std::pair(xy[2 * i], xy[2 * i + 1]); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  for (std::size_t k = 1; k < n; ++k)
    if (key(order[k]) == key(order[k - 1]))
      throw std::invalid_argument(std::string(who) + ": points " + std::to_string(std::min(order[k], order[k - 1])) +
                                  " and " + std::to_string(std::max(order[k], order[k - 1])) + " coincide");
  return n;
}

Adjacency to_csr(std::size_t n, std::vector<std::pair<int, int>>& edges) {
  for (auto& e : edges)
    if (e.first > e.second) std::swap(e.first, e.second);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Adjacency adj;
  adj.begin.assign(n + 1, 0);
  for (const auto& e : edges) {
    ++adj.begin[e.first + 1];
    ++adj.begin[e.second + 1];
  }
  for (std::size_t i = 0; i < n; ++i) adj.begin[i + 1] += adj.begin[i];
  adj.index.resize(adj.begin[n]);
  std::vector<int> fill(adj.begin.begin(), adj.begin.end() - 1);
  for (const auto& e : edges) {
    adj.index[fill[e.first]++] = e.second;
    adj.index[fill[e.second]++] = e.first;
  }
  for (std::size_t i = 0; i < n; ++i) std::sort(adj.index.begin() + adj.begin[i], adj.index.begin() + adj.begin[i + 1]);
  return adj;
}

// Finite edges exist in dimension 1 (collinear points) and 2.
template <class Triangulation>
std::vector<std::pair<int, int>> finite_edges(const Triangulation& t) {
  std::vector<std::pair<int, int>> edges;
  if (t.dimension() < 1) return edges;
  for (auto e = t.finite_edges_begin(); e != t.finite_edges_end(); ++e) {
    const int i = e->first->vertex(Triangulation::cw(e->second))->info();
    const int j = e->first->vertex(Triangulation::ccw(e->second))->info();
    edges.emplace_back(i, j);
  }
  return edges;
}

}  // namespace

Adjacency delaunay_neighbours(std::span<const double> xy) {
  const std::size_t n = check_points(xy, "delaunay_neighbours");
  std::vector<std::pair<K::Point_2, int>> pts;
  pts.reserve(n);
  for (std::size_t i = 0; i < n; ++i) pts.emplace_back(K::Point_2(xy[2 * i], xy[2 * i + 1]), static_cast<int>(i));
  Delaunay t(pts.begin(), pts.end());
  std::vector<std::pair<int, int>> edges = finite_edges(t);
  return to_csr(n, edges);
}

Adjacency power_neighbours(std::span<const double> xy, std::span<const double> weights) {
  const std::size_t n = check_points(xy, "power_neighbours");
  if (weights.size() != n)
    throw std::invalid_argument("power_neighbours: " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(n) + " points");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(weights[i]))
      throw std::invalid_argument("power_neighbours: weight " + std::to_string(i) + " is not finite");
  std::vector<std::pair<K::Weighted_point_2, int>> pts;
  pts.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    pts.emplace_back(K::Weighted_point_2(K::Point_2(xy[2 * i], xy[2 * i + 1]), weights[i]), static_cast<int>(i));
  Regular t(pts.begin(), pts.end());
  std::vector<std::pair<int, int>> edges = finite_edges(t);
  Adjacency adj = to_csr(n, edges);
  std::vector<char> present(n, 0);
  for (auto v = t.finite_vertices_begin(); v != t.finite_vertices_end(); ++v) present[v->info()] = 1;
  for (std::size_t i = 0; i < n; ++i)
    if (!present[i]) adj.hidden.push_back(static_cast<int>(i));
  return adj;
}

}  // namespace dda::analysis
