// SPDX-License-Identifier: MIT
// The test-only door to a World's state: a test that crafts a state (contacts in given states,
// moved blocks) writes it here, where the public API has no way to. Not installed: the engine
// itself never needs it (World::step hands its stages the parts they write).
#pragma once
#include "dda/world.h"

namespace dda {

struct WorldAccess {
  // The state `world` steps from (blocks, contacts, moving points, clock); writes to it are the
  // world's, seen by its next step().
  static WorldState& state(World& world) { return world.state_; }
};

}  // namespace dda
