// SPDX-License-Identifier: MIT
// What the stage and solver tests share: a specimen pressed by its plates (a consolidation's
// state, contacts closed), the next step's contacts detected into a StepContext, a solve
// compared with a fresh factorisation, and a synthetic system of random springs.
#pragma once
#include <algorithm>
#include <utility>

#include "assemble_block.h"
#include "assemble_contact.h"
#include "broad_phase.h"
#include "contact_detect.h"
#include "dda/biaxial.h"
#include "dda/world.h"
#include "solver/linear_solve.h"
#include "step_context.h"
#include "world_access.h"

namespace dda {

// Holds the top plate's u0 and r0 and loads the three plates with 200 kPa for `steps` steps.
inline void press_plates(BiaxialTest& test, int steps = 5) {
  World& world = test.world();
  world.set_prescribed(test.top_plate(), 1 << kU0 | 1 << kR0, Vec6::Zero());
  for (int k = 0; k < steps; ++k) {
    world.set_point_load(0, Vec2(0, -200e3 * test.width()));
    world.set_point_load(1, Vec2(200e3 * test.height(), 0));
    world.set_point_load(2, Vec2(-200e3 * test.height(), 0));
    world.step();
  }
}

// The next step's contacts detected into ctx with its dt, pn and ks, as World::step has them
// before the open-close loop.
inline void detect_next_step(World& world, StepContext& ctx) {
  broad_phase(world, ctx);
  contact_detect(world, WorldAccess::state(world).contacts, ctx);
  ctx.dt = world.time_step();
  ctx.penalty = world.penalty();
  ctx.shear_penalty = world.settings().shear_stiffness_ratio * ctx.penalty;
}

// A copy of ctx solved by `fresh` (a new solver state) at the same contact states, its pattern
// over every candidate pair.
inline StepContext solve_fresh(const World& world, const StepContext& ctx, SolverState& fresh) {
  StepContext fctx = ctx;
  fctx.in_pattern.clear();
  build_system_pattern(world, fctx, fresh);
  load_block_terms(world, fctx, fresh);
  assemble_contact(world, fctx, fresh);
  linear_solve(world, fctx, fresh);
  return fctx;
}

// ctx.d (m, rad, strain per block) against a fresh CHOLMOD factorisation of the same contact
// states over every candidate pair: {largest |difference|, largest |d| of the fresh solve}.
inline std::pair<double, double> difference_from_fresh(const World& world, const StepContext& ctx) {
  SolverState fresh(LinearSolverKind::CholmodSupernodal);
  const StepContext fctx = solve_fresh(world, ctx, fresh);
  double diff = 0, scale = 0;
  for (size_t i = 0; i < ctx.d.size(); ++i) {
    diff = std::max(diff, (ctx.d[i] - fctx.d[i]).cwiseAbs().maxCoeff());
    scale = std::max(scale, fctx.d[i].cwiseAbs().maxCoeff());
  }
  return {diff, scale};
}

// A synthetic SPD system over the blocks of `world`: block terms, plus a spring k r r^T between
// the blocks of each pair, r over both blocks' six unknowns and k about 1e10 N/m, with a load
// on the pair's first block; `seed` varies r, k and the loads.
struct RandomSprings {
  StepContext ctx;
  std::vector<std::pair<int, int>> pairs;
  RandomSprings(const World& world, std::vector<std::pair<int, int>> block_pairs, double dt = 1e-3)
      : pairs(std::move(block_pairs)) {
    for (auto [a, b] : pairs) {
      ContactKinematics k;
      k.a = a;
      k.b = b;
      ctx.kin.push_back(k);
    }
    ctx.dt = dt;
    assemble_block(world, ctx);
  }
  void assemble(const World& world, SolverState& sys, unsigned seed) {
    load_block_terms(world, ctx, sys);
    unsigned state = seed;
    auto rnd = [&]() {
      state = state * 1664525u + 1013904223u;
      return static_cast<double>(state >> 8) / 16777216.0 - 0.5;
    };
    for (size_t c = 0; c < pairs.size(); ++c) {
      auto [a, b] = pairs[c];
      Vec6 ra, rb;
      for (int k = 0; k < 6; ++k) {
        ra[k] = rnd();
        rb[k] = rnd();
      }
      const double stiffness = 1e10 * (1 + rnd());
      add_coupling(sys, ctx, sys.diagonal_slot[a], a, a, stiffness * ra * ra.transpose());
      add_coupling(sys, ctx, sys.diagonal_slot[b], b, b, stiffness * rb * rb.transpose());
      add_coupling(sys, ctx, ctx.kin[c].pair_slot, a, b, stiffness * ra * rb.transpose());
      Vec6 f;
      for (int k = 0; k < 6; ++k) f[k] = 1e3 * rnd();
      add_load(sys, a, f);
    }
  }
};

// The free unknowns of ctx.d, in the system's numbering.
inline Eigen::VectorXd unknowns_of(const SolverState& sys, const StepContext& ctx) {
  Eigen::VectorXd x(sys.unknowns);
  for (size_t i = 0; i < sys.dof_index.size(); ++i)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[i][a] >= 0) x[sys.dof_index[i][a]] = ctx.d[i][a];
  return x;
}

}  // namespace dda
