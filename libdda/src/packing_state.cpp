// SPDX-License-Identifier: MIT
#include "dda/packing_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dda/biaxial.h"
#include "dda/errors.h"

namespace dda {

PackingState packing_state(const World& world, int grains, double box_porosity, double lattice_porosity,
                           double bond_length) {
  const Blocks& b = world.blocks();
  if (grains < 0 || grains > b.count())
    throw InputError("packing_state: grains must be in [0, " + std::to_string(b.count()) + "] (the world's blocks), got " +
                     std::to_string(grains));
  if (!(bond_length >= 0)) throw InputError("packing_state: bond_length must be >= 0 (m), got " + std::to_string(bond_length));
  PackingState s;
  s.grains = grains;
  s.box_porosity = box_porosity;
  s.lattice_porosity = lattice_porosity;
  // Closed neighbours as sorted lists: a pair may hold several records, each counted once.
  std::vector<std::vector<int>> grain_nb(grains), plate_nb(grains);
  std::vector<std::pair<std::pair<int, int>, double>> open_gaps;  // (pair, gap) of open grain-grain records
  for (const Contact& c : world.contacts()) {
    const bool ga = c.a < grains, gb = c.b < grains;
    if (!ga && !gb) continue;  // plate-plate: no such contacts, kept out anyway
    const bool closed = c.state != ContactState::Open;
    ++s.contacts;
    int& n_state = c.state == ContactState::Open ? s.open : c.state == ContactState::Sliding ? s.sliding : s.locked;
    ++n_state;
    if (ga && gb) {
      ++s.grain_grain;
      ++(c.state == ContactState::Open ? s.gg_open : c.state == ContactState::Sliding ? s.gg_sliding : s.gg_locked);
      if (closed) {
        grain_nb[c.a].push_back(c.b);
        grain_nb[c.b].push_back(c.a);
      } else {
        open_gaps.push_back({{std::min(c.a, c.b), std::max(c.a, c.b)}, c.gap});
      }
    } else {
      ++s.grain_plate;
      ++(c.state == ContactState::Open ? s.gp_open : c.state == ContactState::Sliding ? s.gp_sliding : s.gp_locked);
      if (closed) plate_nb[ga ? c.a : c.b].push_back(ga ? c.b : c.a);
    }
  }
  auto distinct = [](std::vector<int>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return static_cast<int>(v.size());
  };
  s.neighbours.resize(grains);
  s.on_plate.resize(grains);
  long sum_all = 0, sum_interior = 0, sum_plates = 0;
  for (int i = 0; i < grains; ++i) {
    const int g = distinct(grain_nb[i]), p = distinct(plate_nb[i]);
    s.neighbours[i] = g;
    s.on_plate[i] = p > 0;
    sum_all += g;
    sum_plates += p;
    if (p == 0) {
      ++s.interior_grains;
      sum_interior += g;
    }
    if (g + p < 2) ++s.rattlers;
  }
  if (grains > 0) {
    s.coordination_all = static_cast<double>(sum_all) / grains;
    s.plate_coordination = static_cast<double>(sum_plates) / grains;
  }
  if (s.interior_grains > 0) s.coordination_interior = static_cast<double>(sum_interior) / s.interior_grains;
  std::sort(open_gaps.begin(), open_gaps.end());  // by pair, then gap: a pair's smallest gap first
  if (bond_length > 0) {
    // All pairs: bonds are counted once per consolidated state, and a specimen read this way has
    // tens to a few thousand grains; a sweep in x keeps it near linear.
    std::vector<int> order(grains);
    for (int i = 0; i < grains; ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](int p, int q) { return b.initial_centroid[p].x() < b.initial_centroid[q].x(); });
    for (int p = 0; p < grains; ++p)
      for (int q = p + 1; q < grains; ++q) {
        const int i = order[p], j = order[q];
        if (b.initial_centroid[j].x() - b.initial_centroid[i].x() >= bond_length) break;
        if ((b.initial_centroid[j] - b.initial_centroid[i]).norm() >= bond_length) continue;
        ++s.lattice_bonds;
        if (std::binary_search(grain_nb[i].begin(), grain_nb[i].end(), j)) {
          ++s.lattice_bonds_closed;
          continue;
        }
        const std::pair<int, int> key{std::min(i, j), std::max(i, j)};
        const auto it = std::lower_bound(open_gaps.begin(), open_gaps.end(), std::make_pair(key, -std::numeric_limits<double>::infinity()));
        const double gap = it != open_gaps.end() && it->first == key ? it->second : INFINITY;
        s.open_bond_gap_max = std::max(s.open_bond_gap_max, gap);
      }
  }
  return s;
}

double lattice_porosity(const SpecimenLayout& layout) {
  if (!(layout.diameter > 0) || layout.order < 3) throw InputError("lattice_porosity: needs diameter > 0 (m) and order >= 3");
  const SpecimenLayout l = resolved_layout(layout);
  const double s = l.spacing > 0 ? l.spacing : l.diameter;
  const double p = l.row_pitch > 0 ? l.row_pitch : s * std::sqrt(3.0) / 2;
  const double r = l.diameter / 2;
  const double area = 0.5 * l.order * r * r * std::sin(2 * kPi / l.order);
  return 1 - area / (s * p);  // one grain per cell of s by p
}

PackingState packing_state(const BiaxialTest& test) {
  const int n = test.particles();
  double area = 0;
  for (int i = 0; i < n; ++i) area += test.world().blocks().area[i];
  const double box = 1 - area / (test.width() * test.height());
  const BiaxialConfig& c = test.config();
  if (c.specimen) return packing_state(test.world(), n, box, std::numeric_limits<double>::quiet_NaN(), 0);
  const SpecimenLayout l = resolved_layout(c.layout);
  const double s = l.spacing > 0 ? l.spacing : l.diameter;
  const double p = l.row_pitch > 0 ? l.row_pitch : s * std::sqrt(3.0) / 2;
  const double bond = 1.2 * std::max(s, std::hypot(s / 2, p));
  return packing_state(test.world(), n, box, lattice_porosity(l), bond);
}

}  // namespace dda
