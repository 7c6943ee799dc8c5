// SPDX-License-Identifier: MIT
// The contact springs (assemble_contact.h): the springs each state puts into K, K's contact part
// as exactly the sum of the springs the assembly hands over (StepContext::springs), and the
// change between two sets of springs that the CHOLMOD factor's low-rank updates apply.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "assemble_block.h"
#include "assemble_contact.h"
#include "dda/dda.h"
#include "stage_fixtures.h"
#include "solver/block_cholesky.h"
#include "solver/linear_solve.h"

using namespace dda;

namespace {

constexpr std::array<ContactState, 3> kStates{ContactState::Open, ContactState::Sliding, ContactState::Locked};
constexpr double kPn = 3e9, kKs = 1.2e9;

// A contact whose four rows differ, so that every spring is told apart by its rows.
ContactKinematics sample_kinematics() {
  ContactKinematics k;
  k.a = 2;
  k.b = 5;
  k.normal_a << 0.1, 0.9, -0.3, 0.02, 0.04, -0.01;
  k.normal_b << -0.1, -0.9, 0.2, -0.03, 0.01, 0.05;
  k.tangent_a << 0.9, -0.1, 0.4, 0.01, -0.02, 0.03;
  k.tangent_b << -0.9, 0.1, -0.5, 0.02, 0.03, -0.04;
  k.gap0 = -2e-6;
  k.shear0 = 5e-7;
  return k;
}

// stiffness r r^T over the twelve unknowns [D_a; D_b] of one contact's blocks.
using Mat12 = Eigen::Matrix<double, 12, 12>;
Mat12 pair_matrix(const ContactSpring& s) {
  Eigen::Matrix<double, 12, 1> r;
  r << s.ra, s.rb;
  return s.stiffness * r * r.transpose();
}
Mat12 pair_matrix(const ContactSprings& springs) {
  Mat12 m = Mat12::Zero();
  for (const ContactSpring& s : springs) m += pair_matrix(s);
  return m;
}

// Blocks resting on a fixed base and on each other after two steps of gravity, and the next
// step's contacts detected into ctx with its dt, pn and ks (as World::step has them).
World resting_blocks(StepContext& ctx) {
  Scene s;
  BlockSpec base{{{-1, -1}, {7, -1}, {7, 0}, {-1, 0}}};
  base.model = BlockModel::Fixed;
  s.add_block(base);
  for (int i = 0; i < 6; ++i) s.add_block(BlockSpec{{{1.0 * i, 0}, {1.0 * i + 1, 0}, {1.0 * i + 1, 1}, {1.0 * i, 1}}});
  for (int i = 0; i < 3; ++i)
    s.add_block(BlockSpec{{{2.0 * i + 0.5, 1}, {2.0 * i + 1.5, 1}, {2.0 * i + 1.5, 2}, {2.0 * i + 0.5, 2}}});
  s.settings.mode = AnalysisMode::Static;
  s.settings.gravity = Vec2(0, -9.81);
  World world(s);
  world.step();
  world.step();
  detect_next_step(world, ctx);
  return world;
}

// Every state on a third of the contacts each (shifted by `round`).
void cycle_states(World& world, int round) {
  std::vector<Contact>& contacts = WorldAccess::state(world).contacts;
  for (size_t c = 0; c < contacts.size(); ++c) {
    contacts[c].state = kStates[(c + round) % 3];
    contacts[c].slip_sign = contacts[c].state == ContactState::Sliding ? 1 : 0;
  }
}

// K as a dense symmetric matrix (K stores its lower triangle).
Eigen::MatrixXd dense(const SolverState::SparseMatrix& K) {
  const SolverState::SparseMatrix full = K.selfadjointView<Eigen::Lower>();
  return Eigen::MatrixXd(full);
}

}  // namespace

TEST(ContactSprings, OpenHasNoneSlidingTheNormalLockedTheNormalThenTheShear) {
  const ContactKinematics k = sample_kinematics();
  EXPECT_EQ(contact_springs(k, ContactState::Open, kPn, kKs).count, 0);
  const ContactSpring normal{k.a, k.b, k.normal_a, k.normal_b, k.gap0, kPn};
  const ContactSpring shear{k.a, k.b, k.tangent_a, k.tangent_b, k.shear0, kKs};
  const ContactSprings sliding = contact_springs(k, ContactState::Sliding, kPn, kKs);
  ASSERT_EQ(sliding.count, 1);
  EXPECT_TRUE(sliding.spring[0] == normal);
  const ContactSprings locked = contact_springs(k, ContactState::Locked, kPn, kKs);
  ASSERT_EQ(locked.count, 2);
  EXPECT_TRUE(locked.spring[0] == normal);
  EXPECT_TRUE(locked.spring[1] == shear);
}

// The change that try_update applies to the factor (append_spring_change of the factor's springs
// and the current ones) is springs(now) - springs(was) for every pair of states: the springs
// that appeared with +k, then those that went with -k, none twice.
TEST(ContactSprings, ChangeIsTheSpringsOfNowMinusThoseOfWas) {
  const ContactKinematics k = sample_kinematics();
  for (ContactState was : kStates)
    for (ContactState now : kStates) {
      SCOPED_TRACE(std::string(to_string(was)) + " -> " + to_string(now));
      const ContactSprings before = contact_springs(k, was, kPn, kKs), after = contact_springs(k, now, kPn, kKs);
      std::vector<ContactSpring> change;
      append_spring_change(before, after, change);
      Mat12 sum = Mat12::Zero();
      bool went = false;
      for (const ContactSpring& s : change) {
        went = went || s.stiffness < 0;
        EXPECT_FALSE(went && s.stiffness > 0) << "an update after a downdate";
        sum += pair_matrix(s);
      }
      const Mat12 expected = pair_matrix(after) - pair_matrix(before);
      EXPECT_LE((sum - expected).cwiseAbs().maxCoeff(), 1e-12 * kPn);
      // Open <-> closed moves the normal spring (and the shear one with locked), sliding <->
      // locked the shear spring only.
      const size_t moved = (was == ContactState::Open) != (now == ContactState::Open) ? 1 : 0;
      const size_t sheared = (was == ContactState::Locked) != (now == ContactState::Locked) ? 1 : 0;
      EXPECT_EQ(change.size(), moved + sheared);
      if (was == now) {
        EXPECT_TRUE(change.empty());
      }
    }
}

// K after the contact assembly is the block terms plus, over ctx.springs, each spring's
// stiffness r r^T on its blocks' free unknowns; each contact's springs are contact_springs of
// its state. Both factorisations' patterns, and the incremental assembly after states change.
TEST(ContactSprings, AssembledKIsTheBlockTermsPlusTheHandedOverSprings) {
  std::vector<LinearSolverKind> kinds{LinearSolverKind::EigenLdlt, LinearSolverKind::BlockCholesky};
  if (cholmod_available()) kinds.push_back(LinearSolverKind::CholmodSupernodal);
  for (LinearSolverKind kind : kinds) {
    SCOPED_TRACE(to_string(kind));
    StepContext ctx;
    World world = resting_blocks(ctx);
    SolverState sys(kind);
    build_system_pattern(world, ctx, sys);
    assemble_block(world, ctx);
    load_block_terms(world, ctx, sys);
    const Eigen::MatrixXd base = dense(sys.K);
    int springs_seen = 0;
    for (int round = 0; round < 3; ++round) {
      cycle_states(world, round);
      assemble_contact(world, ctx, sys);
      const std::vector<Contact>& contacts = world.contacts();
      ASSERT_EQ(ctx.springs.size(), contacts.size());
      Eigen::MatrixXd sum = base;
      for (size_t c = 0; c < contacts.size(); ++c) {
        EXPECT_TRUE(ctx.springs[c] == contact_springs(ctx.kin[c], contacts[c].state, ctx.penalty, ctx.shear_penalty));
        for (const ContactSpring& s : ctx.springs[c]) {
          std::vector<std::pair<int, double>> r;  // (unknown, entry) over the free unknowns
          for (int q = 0; q < 6; ++q) {
            if (sys.dof_index[s.a][q] >= 0) r.emplace_back(sys.dof_index[s.a][q], s.ra[q]);
            if (sys.dof_index[s.b][q] >= 0) r.emplace_back(sys.dof_index[s.b][q], s.rb[q]);
          }
          for (auto [i, ri] : r)
            for (auto [j, rj] : r) sum(i, j) += s.stiffness * ri * rj;
          ++springs_seen;
        }
      }
      const Eigen::MatrixXd K = dense(sys.K);
      EXPECT_LE((K - sum).cwiseAbs().maxCoeff(), 1e-12 * K.cwiseAbs().maxCoeff()) << "round " << round;
    }
    EXPECT_GT(springs_seen, 30);
  }
}

// With CHOLMOD, a change of states between two solves goes as a low-rank update of the factor:
// try_update checks its change (the springs that appeared and went) against K's actual change
// entry by entry and factorises instead on a mismatch, so an update counted is a change that
// equals springs(now) - springs(was) in K.
TEST(ContactSprings, StateChangesGoAsTheirSpringsUpdates) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  StepContext ctx;
  World world = resting_blocks(ctx);
  SolverState sys(LinearSolverKind::CholmodSupernodal);
  build_system_pattern(world, ctx, sys);
  assemble_block(world, ctx);
  load_block_terms(world, ctx, sys);
  for (int round = 0; round < 3; ++round) {
    cycle_states(world, round);
    assemble_contact(world, ctx, sys);
    EXPECT_LT(linear_solve(world, ctx, sys), 1e-12) << "round " << round;
    const auto [diff, scale] = difference_from_fresh(world, ctx);
    EXPECT_LT(diff, 1e-9 * scale) << "round " << round;
  }
  EXPECT_EQ(sys.factorizations, 1);
  EXPECT_EQ(sys.updates, 2);
}

// On the block L D L^T path, a state change between two solves refactorises only the columns of
// the factor that the changed slots reach (and their elimination-tree ancestors): each round
// changes one contact, and the solve has the bits of a fresh factorisation of the same K.
TEST(ContactSprings, ABlockFactorRedoesOnlyTheColumnsAChangeReachesWithTheBitsOfAFreshOne) {
  StepContext ctx;
  World world = resting_blocks(ctx);
  SolverState sys(LinearSolverKind::BlockCholesky);
  build_system_pattern(world, ctx, sys);
  assemble_block(world, ctx);
  load_block_terms(world, ctx, sys);
  cycle_states(world, 0);
  assemble_contact(world, ctx, sys);
  linear_solve(world, ctx, sys);
  ASSERT_EQ(sys.active, LinearSolverKind::BlockCholesky);
  std::vector<Contact>& contacts = WorldAccess::state(world).contacts;
  const int rounds = static_cast<int>(contacts.size());
  for (int c = 0; c < rounds; ++c) {
    contacts[c].state = contacts[c].state == ContactState::Open ? ContactState::Locked : ContactState::Open;
    contacts[c].slip_sign = 0;
    assemble_contact(world, ctx, sys);
    linear_solve(world, ctx, sys);
    SolverState fresh(LinearSolverKind::BlockCholesky);
    const StepContext fctx = solve_fresh(world, ctx, fresh);
    EXPECT_EQ(fresh.partial_refactorizations, 0);
    for (size_t i = 0; i < ctx.d.size(); ++i) EXPECT_EQ(ctx.d[i], fctx.d[i]) << "contact " << c << ", block " << i;
  }
  const int nodes = sys.blocks->nodes;
  std::printf("[measured] %d single-contact changes over %d factor columns: %ld columns redone (%.2f of a full factor)\n",
              rounds, nodes, sys.refactored_columns, sys.refactored_columns / (1.0 * rounds * nodes));
  EXPECT_EQ(sys.partial_refactorizations, rounds);
  EXPECT_LT(sys.refactored_columns, rounds * nodes);
  EXPECT_GT(sys.refactored_columns, 0);
}
