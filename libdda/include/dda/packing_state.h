// SPDX-License-Identifier: MIT
// The packing of a consolidated specimen, read from the contacts: how many are closed, how many
// neighbours each grain has, and how much void the box holds against the lattice it was built as.
// The paper calls its consolidated specimen "the most compact state with almost triangle
// layout"; these figures say whether a specimen is that (a closed triangular lattice gives each
// interior grain 6 neighbours).
#pragma once
#include <vector>

#include "dda/specimen.h"
#include "dda/world.h"

namespace dda {

class BiaxialTest;

struct PackingState {
  int grains = 0;            // particles (blocks 0 .. grains-1; every later block is a plate)
  int interior_grains = 0;   // grains with no closed contact on a plate
  // Contact records by state. A record is one vertex against an edge or a vertex (World::
  // contacts), so a face-to-face pair of grains can hold two; plate-plate pairs never interact.
  int contacts = 0, open = 0, sliding = 0, locked = 0;               // all records
  int grain_grain = 0, gg_open = 0, gg_sliding = 0, gg_locked = 0;   // between two grains
  int grain_plate = 0, gp_open = 0, gp_sliding = 0, gp_locked = 0;   // between a grain and a plate
  // Coordination: the distinct neighbour grains of a grain with at least one closed (sliding
  // or locked) record, averaged over every grain and over the interior grains (0 when there are
  // none); plate_coordination: the distinct plates with a closed record, averaged over every grain.
  double coordination_all = 0, coordination_interior = 0, plate_coordination = 0;
  int rattlers = 0;          // grains with fewer than 2 closed neighbours, grains and plates counted
  // Lattice bonds: grain pairs whose initial centres lay within the bond length (0 when none was
  // given) and how many of them hold a closed record now.
  int lattice_bonds = 0, lattice_bonds_closed = 0;
  // How open the open lattice bonds are (m): over the bonds without a closed record, the largest
  // of each pair's smallest record gap (Contact::gap, end of the last step); 0 when every bond is
  // closed, +inf when an open bond holds no record at all (its grains are beyond the search
  // distance). A bond open by a micrometre and one open by a millimetre count alike in the
  // coordination; this tells them apart.
  double open_bond_gap_max = 0;
  double box_porosity = 0;      // 1 - grain area / (W H) between the plates' inner faces (-)
  double lattice_porosity = 0;  // 1 - polygon area / lattice cell area of the layout (-); NaN: no regular layout
  // Per grain: distinct closed neighbour grains, and whether the grain touches a plate.
  std::vector<int> neighbours;
  std::vector<bool> on_plate;
};

// From a world whose blocks 0 .. grains-1 are the grains and every later block a plate.
//   box_porosity      (-) stored as given (the caller knows the box; NaN if none)
//   lattice_porosity  (-) stored as given (NaN: no regular layout)
//   bond_length       (m) grains whose initial centroids (Blocks::initial_centroid) lie closer
//                     than this are a lattice bond; 0: no lattice bonds are counted
// Throws InputError when grains is not in [0, block count] or bond_length < 0.
PackingState packing_state(const World& world, int grains, double box_porosity, double lattice_porosity,
                           double bond_length = 0);

// From a biaxial test in its current state (consolidated or not): box porosity from the plates'
// inner faces as BiaxialSample::porosity; lattice porosity and bond length from config().layout
// unless the test runs its own config().specimen (NaN and 0 then). Bond length: 1.2 times the
// longer of the spacing and the diagonal bond, below any second neighbour's distance.
PackingState packing_state(const BiaxialTest& test);

// The lattice's own porosity (-): 1 - A / (s p), A = (n / 2) R^2 sin(2 pi / n) the polygon's area,
// s the layout's spacing and p its row pitch (m; their defaults when 0). The paper's layout: 14.2 %.
double lattice_porosity(const SpecimenLayout& layout);

}  // namespace dda
