// SPDX-License-Identifier: MIT
// packing_state: contact counts, coordination and porosities on a hand-made world whose answer
// is counted by hand, and the lattice porosity of the paper's layout.
#include <gtest/gtest.h>

#include <cmath>

#include "dda/biaxial.h"
#include "dda/errors.h"
#include "dda/geometry.h"
#include "dda/packing_state.h"
#include "world_access.h"

using namespace dda;

namespace {
// Grains 0, 1, 2: squares of side 0.9 centred at (0.5, 0.5), (1.5, 0.5), (2.5, 0.5); grain 3 on
// grain 1 at (1.5, 1.5); block 4 a plate under the row, block 5 a plate right of it.
World hand_made_world() {
  Scene s;
  auto square = [&](double cx, double cy) {
    BlockSpec b{rectangle(cx - 0.45, cy - 0.45, cx + 0.45, cy + 0.45)};
    return s.add_block(b);
  };
  square(0.5, 0.5);
  square(1.5, 0.5);
  square(2.5, 0.5);
  square(1.5, 1.5);
  for (auto r : {rectangle(-1, -0.5, 4, 0), rectangle(3, 0.1, 3.5, 2)}) {
    BlockSpec b{r};
    b.model = BlockModel::Fixed;
    b.joint_group = 1;
    s.add_block(b);
  }
  return World(s);
}
Contact record(int a, int b, ContactState state, double gap = 0) {
  Contact c;
  c.gap = gap;
  c.a = a;
  c.b = b;
  c.state = state;
  return c;
}
}  // namespace

TEST(PackingState, HandMadeContactsCountedByHand) {
  World w = hand_made_world();
  using S = ContactState;
  std::vector<Contact>& contacts = WorldAccess::state(w).contacts;
  contacts = {
      record(0, 1, S::Locked), record(1, 0, S::Sliding),  // one pair, two records: one neighbour
      record(1, 2, S::Open, 2e-3), record(2, 1, S::Open, 1e-3),  // the open bond: smallest gap 1 mm
      record(3, 1, S::Locked), record(0, 3, S::Open, 5e-3),  // 0-3 is no lattice bond: its gap is not read
      record(0, 4, S::Locked), record(2, 4, S::Open),     record(1, 4, S::Sliding),  // on the bottom plate
      record(2, 5, S::Open),                                                          // open on the side plate
  };
  const PackingState p = packing_state(w, 4, 0.25, 0.1, 1.2);
  EXPECT_EQ(p.grains, 4);
  EXPECT_EQ(p.contacts, 10);
  EXPECT_EQ(p.open, 5);
  EXPECT_EQ(p.sliding, 2);
  EXPECT_EQ(p.locked, 3);
  EXPECT_EQ(p.grain_grain, 6);
  EXPECT_EQ(p.gg_open, 3);
  EXPECT_EQ(p.gg_sliding, 1);
  EXPECT_EQ(p.gg_locked, 2);
  EXPECT_EQ(p.grain_plate, 4);
  EXPECT_EQ(p.gp_open, 2);
  EXPECT_EQ(p.gp_sliding, 1);
  EXPECT_EQ(p.gp_locked, 1);
  // Closed neighbour grains: 0 {1}, 1 {0, 3}, 2 {} (its contacts are open), 3 {1}.
  EXPECT_EQ(p.neighbours, (std::vector<int>{1, 2, 0, 1}));
  // On a plate (closed): 0 and 1; grain 2's plate contacts are open, so it is interior.
  EXPECT_EQ(p.on_plate, (std::vector<bool>{true, true, false, false}));
  EXPECT_EQ(p.interior_grains, 2);
  EXPECT_DOUBLE_EQ(p.coordination_all, 1.0);        // (1 + 2 + 0 + 1) / 4
  EXPECT_DOUBLE_EQ(p.coordination_interior, 0.5);   // (0 + 1) / 2
  EXPECT_DOUBLE_EQ(p.plate_coordination, 0.5);      // (1 + 1 + 0 + 0) / 4
  EXPECT_EQ(p.rattlers, 2);                         // grains 2 (0 closed) and 3 (1 closed)
  // Initial centres within 1.2: 0-1, 1-2, 1-3 (0-3 is sqrt 2 apart); 0-1 and 1-3 are closed.
  EXPECT_EQ(p.lattice_bonds, 3);
  EXPECT_EQ(p.lattice_bonds_closed, 2);
  EXPECT_DOUBLE_EQ(p.open_bond_gap_max, 1e-3);
  // Without the open bond's records the bond is beyond reach: +inf.
  contacts.erase(contacts.begin() + 2, contacts.begin() + 4);
  EXPECT_EQ(packing_state(w, 4, 0.25, 0.1, 1.2).open_bond_gap_max, INFINITY);
  EXPECT_DOUBLE_EQ(p.box_porosity, 0.25);
  EXPECT_DOUBLE_EQ(p.lattice_porosity, 0.1);
}

TEST(PackingState, RefusesBadArguments) {
  const World w = hand_made_world();
  try {
    packing_state(w, 7, 0, 0);
    FAIL() << "accepted more grains than blocks";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grains"), std::string::npos) << e.what();
  }
  EXPECT_THROW(packing_state(w, 4, 0, 0, -1), InputError);
}

TEST(PackingState, LatticePorosityOfThePapersLayout) {
  // 11-gon of R = 10 mm: A = 5.5 R^2 sin(2 pi / 11); the circles' cell d^2 sin 60.
  const double area = 5.5 * 1e-4 * std::sin(2 * kPi / 11);
  SpecimenLayout circles;
  circles.closed_lattice = false;
  EXPECT_NEAR(lattice_porosity(circles), 1 - area / (4e-4 * std::sqrt(3.0) / 2), 1e-15);
  EXPECT_NEAR(lattice_porosity(circles), 0.1417, 1e-4);
  // The closed lattice's cell: its resolved spacing times its pitch.
  const SpecimenLayout closed = resolved_layout(SpecimenLayout{});
  EXPECT_NEAR(lattice_porosity(SpecimenLayout{}), 1 - area / (closed.spacing * closed.row_pitch), 1e-15);
  SpecimenLayout l;
  l.spacing = 0.019;
  l.row_pitch = 0.016;
  EXPECT_NEAR(lattice_porosity(l), 1 - area / (0.019 * 0.016), 1e-15);
}

TEST(PackingState, FromAFreshBiaxialTestNothingIsClosed) {
  // Before any step the world holds no contact records: every grain is interior with 0 neighbours.
  BiaxialConfig c;
  c.layout.closed_lattice = false;
  const BiaxialTest t{c};
  const PackingState p = packing_state(t);
  EXPECT_EQ(p.grains, 50);
  EXPECT_EQ(p.contacts, 0);
  EXPECT_EQ(p.interior_grains, 50);
  EXPECT_EQ(p.coordination_all, 0);
  // The box holds the circles' bounding box: 50 grains in 0.100 x 0.1932 m.
  const double area = 50 * 5.5 * 1e-4 * std::sin(2 * kPi / 11);
  EXPECT_NEAR(p.box_porosity, 1 - area / (0.1 * (0.02 + 10 * 0.02 * std::sqrt(3.0) / 2)), 1e-12);
  // Lattice bonds of 5/4 rows: 5 rows of 4 bonds + 6 of 3 along rows, and 10 row pairs of 8 diagonals.
  EXPECT_EQ(p.lattice_bonds, 6 * 4 + 5 * 3 + 10 * 8);
}
