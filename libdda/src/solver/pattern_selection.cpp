// SPDX-License-Identifier: MIT
#include "pattern_selection.h"

#include <vector>

#include "../time_step.h"

namespace dda {

void select_system_pattern(const World& world, StepContext& ctx, SolverState& sys) {
  ctx.in_pattern.clear();
  if (pattern_of_flagged_pairs(world, sys)) {
    const std::vector<Contact>& contacts = world.contacts();
    std::vector<double>& moves = ctx.moves;
    largest_vertex_moves(world.blocks(), world.blocks().last_displacement, moves);
    ctx.in_pattern.resize(contacts.size());
    for (size_t c = 0; c < contacts.size(); ++c)
      ctx.in_pattern[c] = contacts[c].state != ContactState::Open ||
                          ctx.kin[c].gap0 < moves[contacts[c].a] + moves[contacts[c].b];
    keep_last_pattern(ctx, sys);
  }
  build_system_pattern(world, ctx, sys);
}

}  // namespace dda
