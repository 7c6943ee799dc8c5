// SPDX-License-Identifier: MIT
// The linear solve on its own (linear_solve.h): both factorisations (Eigen SimplicialLDLT and,
// when built with it, CHOLMOD supernodal with the block ordering and the low-rank updates of the
// open-close loop) on systems assembled through the engine's own pattern and coupling code.
#include <dlfcn.h>

#include <filesystem>
#include <thread>
#include <optional>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "assemble_block.h"
#include "assemble_contact.h"
#include "dda/biaxial.h"
#include "dda/dda.h"
#include "solver/linear_solve.h"
#include "open_close.h"
#include "world_access.h"
#include "dda/verification_scenes.h"
#include "stage_fixtures.h"

using namespace dda;

namespace {

std::vector<LinearSolverKind> kinds() {
  std::vector<LinearSolverKind> k{LinearSolverKind::EigenLdlt, LinearSolverKind::BlockCholesky};
  if (cholmod_available()) k.push_back(LinearSolverKind::CholmodSupernodal);
  return k;
}

// A row of `count` deformable unit squares, static mode (inertia 2M/dt^2 keeps K positive
// definite), gravity; block 0 fixed.
Scene square_row(int count, AnalysisMode mode = AnalysisMode::Static) {
  Scene s;
  for (int i = 0; i < count; ++i) {
    BlockSpec b{{{1.0 * i, 0}, {1.0 * i + 1, 0}, {1.0 * i + 1, 1}, {1.0 * i, 1}}};
    if (i == 0) b.model = BlockModel::Fixed;
    s.add_block(b);
  }
  s.settings.mode = mode;
  s.settings.gravity = Vec2(0, -9.81);
  return s;
}

// Random springs (stage_fixtures.h) between each pair (i, i+1) and every third (i, i+2).
struct Synthetic : RandomSprings {
  static std::vector<std::pair<int, int>> chain(int n) {
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i + 1 < n; ++i) pairs.emplace_back(i, i + 1);
    for (int i = 0; i + 2 < n; i += 3) pairs.emplace_back(i, i + 2);
    return pairs;
  }
  explicit Synthetic(const World& world, double dt = 1e-3) : RandomSprings(world, chain(world.blocks().count()), dt) {}
};

// The paper's specimen (or `config`'s) after 5 consolidation steps, and the next step's contacts detected into
// ctx with its dt, pn and ks, as World::step has them before the open-close loop.
// The solver tests' fixture is the circles' layout (closed_lattice false), whose consolidation
// closes its contacts over many steps: the state changes these tests are for.
BiaxialConfig circles_config() {
  BiaxialConfig c;
  c.layout.closed_lattice = false;
  return c;
}
BiaxialTest consolidating_specimen(StepContext& ctx, const BiaxialConfig& config = circles_config()) {
  BiaxialTest test{config};
  press_plates(test);
  World& world = test.world();
  detect_next_step(world, ctx);
  return test;
}

// The pattern of the closed contacts' pairs only (as World::step flags them, here without the
// closing ones) and the block terms loaded into `sys`: the contact assembly and solve come next.
void closed_pairs_system(World& world, StepContext& ctx, SolverState& sys) {
  const std::vector<Contact>& contacts = world.contacts();
  ctx.in_pattern.assign(contacts.size(), 0);
  for (size_t c = 0; c < contacts.size(); ++c) ctx.in_pattern[c] = contacts[c].state != ContactState::Open;
  build_system_pattern(world, ctx, sys);
  assemble_block(world, ctx);
  load_block_terms(world, ctx, sys);
}

}  // namespace

TEST(LinearSolve, SmallSpdSystemToResidualBelow1e12) {
  World world(square_row(40));
  for (LinearSolverKind kind : kinds()) {
    SCOPED_TRACE(to_string(kind));
    Synthetic sy(world);
    SolverState sys(kind);
    build_system_pattern(world, sy.ctx, sys);
    sy.assemble(world, sys, 7u);
    const double residual = linear_solve(world, sy.ctx, sys);
    // Against a dense solve of the same matrix.
    const SolverState::SparseMatrix full = sys.K.selfadjointView<Eigen::Lower>();
    const Eigen::MatrixXd K = Eigen::MatrixXd(full);
    const Eigen::VectorXd exact = K.ldlt().solve(sys.F);
    const Eigen::VectorXd x = unknowns_of(sys, sy.ctx);
    const Eigen::VectorXd r = K * x - sys.F;
    std::printf("[measured] %s, %d unknowns: residual %.2e (reported %.2e), |x - dense| / |x| = %.2e\n",
                to_string(kind), sys.unknowns, r.norm() / sys.F.norm(), residual, (x - exact).norm() / x.norm());
    EXPECT_EQ(sys.unknowns, 39 * 6);
    EXPECT_LT(residual, 1e-12);
    EXPECT_LT(r.norm() / sys.F.norm(), 1e-12);
    EXPECT_LT((x - exact).norm() / exact.norm(), 1e-10);
  }
}

TEST(LinearSolve, BothFactorisationsAgree) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  World world(square_row(60));
  Synthetic a(world), b(world);
  SolverState ldlt(LinearSolverKind::EigenLdlt), chol(LinearSolverKind::CholmodSupernodal);
  build_system_pattern(world, a.ctx, ldlt);
  build_system_pattern(world, b.ctx, chol);
  a.assemble(world, ldlt, 11u);
  b.assemble(world, chol, 11u);
  linear_solve(world, a.ctx, ldlt);
  linear_solve(world, b.ctx, chol);
  const Eigen::VectorXd x = unknowns_of(ldlt, a.ctx), y = unknowns_of(chol, b.ctx);
  std::printf("[measured] ldlt vs cholmod: |x - y| / |x| = %.2e\n", (x - y).norm() / x.norm());
  EXPECT_LT((x - y).norm() / x.norm(), 1e-10);
}

TEST(LinearSolve, PatternReuseGivesTheFreshAnswer) {
  World world(square_row(40));
  for (LinearSolverKind kind : kinds()) {
    SCOPED_TRACE(to_string(kind));
    Synthetic sy(world);
    SolverState reused(kind);
    build_system_pattern(world, sy.ctx, reused);
    sy.assemble(world, reused, 1u);
    linear_solve(world, sy.ctx, reused);
    // Same pattern, new values: the analysis is kept.
    build_system_pattern(world, sy.ctx, reused);
    EXPECT_TRUE(sy.ctx.report.pattern_reused);
    sy.assemble(world, reused, 2u);
    linear_solve(world, sy.ctx, reused);
    EXPECT_EQ(reused.analyses, 1);
    const Eigen::VectorXd x = unknowns_of(reused, sy.ctx);

    Synthetic fresh_sy(world);
    SolverState fresh(kind);
    build_system_pattern(world, fresh_sy.ctx, fresh);
    EXPECT_FALSE(fresh_sy.ctx.report.pattern_reused);
    fresh_sy.assemble(world, fresh, 2u);
    linear_solve(world, fresh_sy.ctx, fresh);
    const Eigen::VectorXd y = unknowns_of(fresh, fresh_sy.ctx);
    std::printf("[measured] %s: reused analysis vs fresh: |x - y| / |y| = %.2e\n", to_string(kind),
                (x - y).norm() / y.norm());
    // Same ordering from the same pattern: the same factorisation, to the bit.
    EXPECT_EQ(x, y);
  }
}

// The open-close loop of a biaxial specimen, run by hand: contact states are changed between
// solves, so the CHOLMOD path updates its factor (rank-one update / downdate per spring) instead
// of factorising; every solve is compared with a fresh factorisation of the same matrix.
// Both factor kinds: simplicial LDL^T (what this size gets) and supernodal LL^T (forced by a
// supernodal switch of 0; dense factors of large packings get it), which the updates convert.
class LowRankUpdates : public ::testing::TestWithParam<double> {};
INSTANTIATE_TEST_SUITE_P(LinearSolve, LowRankUpdates, ::testing::Values(kSupernodalSwitch, 0.0));

TEST_P(LowRankUpdates, MatchFreshFactorisations) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  StepContext ctx;
  BiaxialTest test = consolidating_specimen(ctx);
  World& world = test.world();
  SolverState updated(LinearSolverKind::CholmodSupernodal);
  updated.supernodal_switch = GetParam();
  build_system_pattern(world, ctx, updated);
  assemble_block(world, ctx);
  load_block_terms(world, ctx, updated);
  std::vector<Contact>& contacts = WorldAccess::state(world).contacts;
  ASSERT_GT(contacts.size(), 50u);
  double worst = 0;
  for (int it = 0; it < 6; ++it) {
    assemble_contact(world, ctx, updated);
    const double residual = linear_solve(world, ctx, updated);
    const auto [diff, scale] = difference_from_fresh(world, ctx);
    worst = std::max(worst, diff / scale);
    EXPECT_LT(residual, 1e-12) << "iteration " << it;
    EXPECT_LT(diff, 1e-9 * scale) << "iteration " << it;
    // Change some states by hand (as the open-close iteration would): cycle open -> locked ->
    // sliding -> open on every fifth contact, shifted each iteration. A supernodal factor of a
    // pattern that still covers K is refactorised when an update's path work exceeds about a
    // ninth of its flops (try_update), which here a few springs do: every 40th contact.
    const size_t stride = GetParam() == 0 ? 40 : 5;
    for (size_t c = it % stride; c < contacts.size(); c += stride) {
      Contact& con = contacts[c];
      if (con.state == ContactState::Open) {
        con.state = ContactState::Locked;
      } else if (con.state == ContactState::Locked) {
        con.state = ContactState::Sliding;
        con.slip_sign = 1;
      } else {
        con.state = ContactState::Open;
        con.slip_sign = 0;
      }
    }
  }
  std::printf("[measured] %s factor: %ld factorisations, %ld low-rank updates over 6 solves; worst |d - d_fresh| / |d| = %.2e\n",
              updated.supernodal ? "supernodal" : "simplicial", updated.factorizations, updated.updates, worst);
  EXPECT_EQ(updated.supernodal, GetParam() == 0);
  EXPECT_GE(updated.updates, 4);
  EXPECT_EQ(updated.analyses, 1);
}

// A supernodal factor's value array and the simplicial copy that updates work on are kept from
// one factor to the next, and the copy is written by the engine (copy_to_simplicial_ldl), not
// by cholmod_copy_factor and cholmod_change_factor (linear_solve.cpp). Over patterns that
// shrink (to the closed pairs: a new analysis) and grow again (to every candidate pair: the
// factor kept, the new pairs' springs as updates), four times, each solved three times with
// contact states changed between: the bits of the same sequence run with fresh memory and
// CHOLMOD's copies (SolverDiagnostics::fresh_factor_memory), at every solve.
TEST(LinearSolve, KeptFactorMemoryGivesTheBitsOfFreshMemory) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  StepContext ctx;
  BiaxialTest test = consolidating_specimen(ctx);
  World& world = test.world();
  std::vector<Contact>& contacts = WorldAccess::state(world).contacts;
  const std::vector<Contact> initial = contacts;
  auto run = [&](SolverState& sys) {
    contacts = initial;
    sys.supernodal_switch = 0;  // supernodal at any size
    std::vector<Eigen::VectorXd> out;
    for (int round = 0; round < 8; ++round) {
      StepContext c = ctx;
      if (round % 2 == 0) {
        c.in_pattern.clear();  // every candidate pair
        build_system_pattern(world, c, sys);
        assemble_block(world, c);
        load_block_terms(world, c, sys);
      } else {
        closed_pairs_system(world, c, sys);
      }
      for (int it = 0; it < 3; ++it) {
        assemble_contact(world, c, sys);
        EXPECT_LT(linear_solve(world, c, sys), 1e-12) << "round " << round << ", solve " << it;
        EXPECT_TRUE(sys.supernodal);
        out.push_back(unknowns_of(sys, c));
        // A few closed contacts change between locked and sliding (inside either pattern).
        int closed = 0;
        for (Contact& con : contacts) {
          if (con.state == ContactState::Open || closed++ % 40 != (round + it) % 40) continue;
          con.slip_sign = con.state == ContactState::Locked ? 1 : 0;
          con.state = con.state == ContactState::Locked ? ContactState::Sliding : ContactState::Locked;
        }
      }
    }
    return out;
  };
  SolverState kept(LinearSolverKind::CholmodSupernodal), fresh(LinearSolverKind::CholmodSupernodal);
  const std::vector<Eigen::VectorXd> a = run(kept);
  fresh.diagnostics.fresh_factor_memory = true;
  const std::vector<Eigen::VectorXd> b = run(fresh);
  int same = 0;
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) same += a[k] == b[k];
  std::printf("[measured] 8 patterns (%d unknowns at the last), %ld analyses, %ld factorisations, %ld updates; factorisations "
              "into a kept value array %ld, copies into kept arrays %ld; solves with the bits of fresh memory: %d of %zu\n",
              kept.unknowns, kept.analyses, kept.factorizations, kept.updates, kept.kept_value_arrays,
              kept.kept_copy_arrays, same, a.size());
  EXPECT_EQ(kept.analyses, 5);  // the first pattern's and each shrunk one's
  EXPECT_EQ(kept.analyses, fresh.analyses);
  EXPECT_EQ(kept.updates, fresh.updates);
  EXPECT_GE(kept.updates, 8);
  EXPECT_GE(kept.kept_value_arrays, 4);  // (the first pattern's is the largest)
  EXPECT_GE(kept.kept_copy_arrays, 4);
  EXPECT_EQ(fresh.kept_value_arrays + fresh.kept_copy_arrays, 0);
  EXPECT_EQ(same, static_cast<int>(a.size()));
}

// Which changes go as an update (linear_solve.cpp, update_pays): up to max(64, n / 80) springs
// always; more only while their tree-path work stays below kUpdateWorkShare of a
// factorisation's flops and they bring at most a few pairs the analysis did not see. Here every
// locked contact of a consolidating specimen slides (one shear spring each, more than 64, all
// inside the analysed pattern): an update, whose answer matches a fresh factorisation. The same
// springs with the pattern grown by a dozen new pairs' springs: a full factorisation.
TEST(LinearSolve, ManySpringsInsideTheAnalysedPatternGoAsAnUpdate) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  StepContext ctx;
  BiaxialConfig config;
  config.layout = layout_filling(0.100, 0.193, 0.008);  // 300-odd grains of 8 mm in the paper's box
  config.layout.closed_lattice = false;
  BiaxialTest test = consolidating_specimen(ctx, config);
  World& world = test.world();
  std::vector<Contact>& contacts = WorldAccess::state(world).contacts;
  SolverState sys(LinearSolverKind::CholmodSupernodal);
  closed_pairs_system(world, ctx, sys);
  assemble_contact(world, ctx, sys);
  linear_solve(world, ctx, sys);
  ASSERT_EQ(sys.factorizations, 1);
  int locked = 0;
  for (Contact& con : contacts)
    if (con.state == ContactState::Locked) {
      con.state = ContactState::Sliding;
      con.slip_sign = 1;
      ++locked;
    }
  std::printf("[measured] %d unknowns, %d locked contacts set sliding\n", sys.unknowns, locked);
  ASSERT_GT(locked, std::max(64, sys.unknowns / 80));
  // Solves the current states; the counts of factorisations and updates so far, and the answer
  // against a fresh factorisation.
  auto solve_and_expect = [&](const char* what, long factorizations, long updates) {
    assemble_contact(world, ctx, sys);
    const double residual = linear_solve(world, ctx, sys);
    const auto [diff, scale] = difference_from_fresh(world, ctx);
    std::printf("[measured] %s: %ld factorisations, %ld updates; residual %.2e, |d - d_fresh| / |d| = %.2e\n", what,
                sys.factorizations, sys.updates, residual, diff / scale);
    EXPECT_EQ(sys.factorizations, factorizations) << what;
    EXPECT_EQ(sys.updates, updates) << what;
    EXPECT_LT(residual, 1e-12) << what;
    EXPECT_LT(diff, 1e-9 * scale) << what;
  };
  solve_and_expect("all locked contacts sliding", 1, 1);
  // Back to locked, and a dozen open contacts outside the pattern closed (locked: a normal and a
  // shear spring of a new pair each).
  for (Contact& con : contacts)
    if (con.state == ContactState::Sliding) {
      con.state = ContactState::Locked;
      con.slip_sign = 0;
    }
  int added = 0;
  for (size_t c = 0; c < contacts.size() && added < 12; ++c)
    if (contacts[c].state == ContactState::Open && !ctx.in_pattern[c] &&
        !sys.pair_slot.count(static_cast<long long>(std::min(ctx.kin[c].a, ctx.kin[c].b)) << 32 |
                             static_cast<unsigned>(std::max(ctx.kin[c].a, ctx.kin[c].b)))) {
      contacts[c].state = ContactState::Locked;
      ctx.in_pattern[c] = 1;
      ++added;
    }
  ASSERT_EQ(added, 12);
  build_system_pattern(world, ctx, sys);
  load_block_terms(world, ctx, sys);
  solve_and_expect("back to locked, 12 new pairs", 2, 1);
}

// Within an attempt assemble_contact rewrites only the slots of contacts that changed state and
// sums F from a record of its terms redone only for them: K and F must equal a fresh assembly's
// bit for bit (the same sums in the same order), a prescribed plate move and a friction re-solve
// (no state change, new normal forces) included, so that the engine's results do not depend on it.
TEST(LinearSolve, IncrementalContactAssemblyEqualsAFreshOneBitForBit) {
  for (LinearSolverKind kind : kinds()) {
    StepContext ctx;
    BiaxialTest test = consolidating_specimen(ctx);
    World& world = test.world();
    SolverState sys(kind);
    build_system_pattern(world, ctx, sys);
    assemble_block(world, ctx);
    ctx.prescribed_d[test.top_plate()][kU0] = 1e-7;  // a known move, so couplings reach F
    load_block_terms(world, ctx, sys);
    assemble_contact(world, ctx, sys);
    EXPECT_TRUE(sys.rewrote_all);
    std::vector<Contact>& contacts = WorldAccess::state(world).contacts;
    for (int round = 0; round < 4; ++round) {
      for (size_t c = round % 7; c < contacts.size(); c += 7) {
        Contact& con = contacts[c];
        if (ctx.kin[c].pair_slot < 0) continue;  // outside the pattern: must stay open
        con.state = con.state == ContactState::Open ? ContactState::Locked
                    : con.state == ContactState::Locked ? ContactState::Sliding
                                                        : ContactState::Open;
        con.slip_sign = con.state == ContactState::Sliding ? (round % 2 ? -1 : 1) : 0;
        ctx.kin[c].normal_force_prev *= 1.5;  // friction follows the last iterate
      }
      assemble_contact(world, ctx, sys);
      EXPECT_FALSE(sys.rewrote_all);
      const size_t rewritten = sys.rewritten.size();
      EXPECT_GT(rewritten, 0u);
      EXPECT_LT(rewritten, static_cast<size_t>(sys.K.nonZeros()));
      const std::vector<double> k(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros());
      const Eigen::VectorXd f = sys.F;
      sys.assembled_states.clear();  // forces a fresh assembly
      assemble_contact(world, ctx, sys);
      EXPECT_TRUE(sys.rewrote_all);
      size_t differ = 0;
      for (size_t p = 0; p < k.size(); ++p) differ += k[p] != sys.K.valuePtr()[p];
      EXPECT_EQ(differ, 0u) << to_string(kind) << ", round " << round;
      ASSERT_EQ(f.size(), sys.F.size());
      size_t fdiffer = 0;
      for (Eigen::Index q = 0; q < f.size(); ++q) fdiffer += f[q] != sys.F[q];
      EXPECT_EQ(fdiffer, 0u) << to_string(kind) << ", round " << round;
      if (round == 0)
        std::printf("[measured] incremental assembly (%s): %zu of %ld entries of K rewritten after %zu state changes\n",
                    to_string(kind), rewritten, static_cast<long>(sys.K.nonZeros()), contacts.size() / 7);
    }
    // A friction re-solve's assembly: no state changes, new normal forces and one slip reversed.
    // F comes from the record of its terms; it must be a fresh assembly's to the bit.
    assemble_contact(world, ctx, sys);  // (after the fresh one above: the record is of these states)
    int sliding = 0;
    for (size_t c = 0; c < contacts.size(); ++c)
      if (contacts[c].state == ContactState::Sliding) {
        ctx.kin[c].normal_force_prev *= 0.7;
        if (sliding++ == 0) contacts[c].slip_sign = -contacts[c].slip_sign;
      }
    ASSERT_GT(sliding, 0);
    const std::vector<int> terms_before(sys.rhs_term_begin);
    assemble_contact(world, ctx, sys);
    EXPECT_FALSE(sys.rewrote_all);
    EXPECT_TRUE(sys.rewritten.empty());
    EXPECT_EQ(sys.rhs_term_begin, terms_before);
    const Eigen::VectorXd f_friction = sys.F;
    sys.assembled_states.clear();
    assemble_contact(world, ctx, sys);
    size_t fdiffer = 0;
    for (Eigen::Index q = 0; q < f_friction.size(); ++q) fdiffer += f_friction[q] != sys.F[q];
    EXPECT_EQ(fdiffer, 0u) << to_string(kind) << ", friction only";
    EXPECT_GT((f_friction - sys.base_rhs).norm(), 0) << "the contacts add to F";
  }
}

// The pattern of closed pairs grown within a step (World::step does this when a contact closes
// outside it): the CHOLMOD factor is kept and the springs of the pairs that came in are applied as
// updates in the old ordering, without a new analysis; the first full factorisation after that
// (a new attempt here) takes the grown pattern's analysis, made on the second thread since the
// growth (start_analysis_ahead). Each solve is compared with a fresh factorisation of the
// matrix over every candidate pair.
TEST(LinearSolve, GrownPatternKeepsTheFactor) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  StepContext ctx;
  BiaxialTest test = consolidating_specimen(ctx);
  World& world = test.world();
  std::vector<Contact>& contacts = WorldAccess::state(world).contacts;
  SolverState sys(LinearSolverKind::CholmodSupernodal);
  closed_pairs_system(world, ctx, sys);
  // Solves the current states, checks the answer against a fresh full-pattern factorisation.
  auto solve_and_compare = [&](const char* what) {
    assemble_contact(world, ctx, sys);
    const double residual = linear_solve(world, ctx, sys);
    const auto [diff, scale] = difference_from_fresh(world, ctx);
    std::printf("[measured] %s: %ld analyses, %ld factorisations, %ld updates; residual %.2e, |d - d_fresh| / |d| = %.2e\n",
                what, sys.analyses, sys.factorizations, sys.updates, residual, diff / scale);
    EXPECT_LT(residual, 1e-12) << what;
    EXPECT_LT(diff, 1e-9 * scale) << what;
  };
  solve_and_compare("closed pairs");
  ASSERT_EQ(sys.analyses, 1);
  ASSERT_EQ(sys.factorizations, 1);
  // Close open contacts whose block pairs are outside the pattern (every fourth such pair).
  auto key = [](int a, int b) { return static_cast<long long>(std::min(a, b)) << 32 | static_cast<unsigned>(std::max(a, b)); };
  int closed = 0, outside = 0;
  for (size_t c = 0; c < contacts.size(); ++c) {
    const ContactKinematics& k = ctx.kin[c];
    if (contacts[c].state != ContactState::Open || sys.pair_slot.count(key(k.a, k.b))) continue;
    if (outside++ % 4) continue;
    contacts[c].state = ContactState::Locked;
    ctx.in_pattern[c] = 1;
    ++closed;
  }
  ASSERT_GT(closed, 5);
  const Eigen::Index entries_before = sys.K.nonZeros();
  build_system_pattern(world, ctx, sys);
  load_block_terms(world, ctx, sys);
  EXPECT_GT(sys.K.nonZeros(), entries_before);
  solve_and_compare("grown pattern");
  EXPECT_EQ(sys.analyses, 1);  // the factor was kept ...
  EXPECT_EQ(sys.factorizations, 1);
  EXPECT_EQ(sys.updates, 1);  // ... and the new springs applied to it
  // A new attempt factorises afresh: L's analysis did not cover the grown pattern, so it is redone.
  ctx.report.attempts += 1;
  solve_and_compare("new attempt");
  EXPECT_EQ(sys.analyses, 2);
  EXPECT_EQ(sys.analyses_ahead, 1);  // (the first pattern came before the factor workspace)
  EXPECT_EQ(sys.factorizations, 2);
  std::printf("[measured] %d contacts closed outside the pattern; K grew from %ld to %ld entries\n", closed,
              static_cast<long>(entries_before), static_cast<long>(sys.K.nonZeros()));
  // The next step's flags (World::step: closed and closing contacts) inside the last pattern:
  // keep_last_pattern flags the rest of its pairs' contacts, and the analysis is reused.
  StepContext next = ctx;
  for (size_t c = 0; c < contacts.size(); ++c) next.in_pattern[c] = contacts[c].state != ContactState::Open;
  keep_last_pattern(next, sys);
  int flagged = 0, in_last = 0;
  for (size_t c = 0; c < contacts.size(); ++c) {
    flagged += next.in_pattern[c];
    in_last += sys.pair_slot.count(key(ctx.kin[c].a, ctx.kin[c].b)) > 0;
  }
  EXPECT_EQ(flagged, in_last);
  build_system_pattern(world, next, sys);
  EXPECT_TRUE(next.report.pattern_reused);
  // A flagged contact outside the last pattern: the flags stay as they are (a new pattern).
  StepContext other = ctx;
  for (size_t c = 0; c < contacts.size(); ++c) other.in_pattern[c] = contacts[c].state != ContactState::Open;
  int added = -1;
  for (size_t c = 0; c < contacts.size() && added < 0; ++c)
    if (!sys.pair_slot.count(key(ctx.kin[c].a, ctx.kin[c].b))) added = static_cast<int>(c);
  ASSERT_GE(added, 0);
  other.in_pattern[added] = 1;
  const std::vector<char> before = other.in_pattern;
  keep_last_pattern(other, sys);
  EXPECT_EQ(other.in_pattern, before);
}

// A pure-static scene with one free block and nothing holding it: the step throws a SolverError
// naming that block (World::step, whatever solver the environment selects).
TEST(LinearSolve, SingularSystemNamesTheFreeBlock) {
  Scene s;
  BlockSpec base{{{-1, -1}, {1, -1}, {1, -0.5}, {-1, -0.5}}};
  base.model = BlockModel::Fixed;
  s.add_block(base);
  s.add_block(BlockSpec{regular_polygon(7, 0.2, Vec2(0, 1))});  // far above the base: no contact
  s.settings.mode = AnalysisMode::PureStatic;
  World world(s);
  try {
    world.step();
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    std::printf("[measured] %s\n", e.what());
    EXPECT_EQ(e.block(), 1);
    EXPECT_NE(std::string(e.what()).find("block 1 is not restrained"), std::string::npos) << e.what();
  }
}

// The same diagnosis through each factorisation, in a larger system where the culprit is one
// block among many held ones, so that the failing pivot must be mapped back through the
// fill-reducing permutation. A supernodal factor (a supernodal switch of 0) through the
// engine's kernel and through cholmod_factorize: the kernel's failed pivot sends the factor
// back to cholmod_factorize, whose status and minor the solver diagnoses, so both name the
// block in the same words.
TEST(LinearSolve, SingularSystemDiagnosisThroughEachFactorisation) {
  Scene s;
  const int count = 30, culprit = 17;
  for (int i = 0; i < count; ++i) {
    const double x = 2.0 * i;
    s.add_block(BlockSpec{{{x, 0}, {x + 1, 0}, {x + 1, 1}, {x, 1}}});
    if (i == culprit) continue;
    s.anchored_points.push_back(AnchoredPoint{i, Vec2(x + 0.2, 0.5)});  // two points hold u, v and r
    s.anchored_points.push_back(AnchoredPoint{i, Vec2(x + 0.8, 0.5)});
  }
  s.settings.mode = AnalysisMode::PureStatic;
  World world(s);
  struct Case {
    LinearSolverKind kind;
    double supernodal_switch;
    bool own_kernel;
  };
  std::vector<Case> cases;
  for (LinearSolverKind kind : kinds()) cases.push_back({kind, kSupernodalSwitch, true});
  if (cholmod_available()) {
    for (bool own : {true, false}) cases.push_back({LinearSolverKind::CholmodSupernodal, 0.0, own});
  }
  std::vector<std::string> supernodal_messages;
  for (const Case& c : cases) {
    const bool supernodal = c.supernodal_switch == 0;
    const char* how = !supernodal ? "" : c.own_kernel ? " (supernodal, own kernel)" : " (supernodal, cholmod_factorize)";
    SCOPED_TRACE(std::string(to_string(c.kind)) + how);
    StepContext ctx;
    ctx.dt = world.time_step();
    SolverState sys(c.kind);
    sys.supernodal_switch = c.supernodal_switch;
    sys.diagnostics.own_supernodal_factorization = c.own_kernel;
    build_system_pattern(world, ctx, sys);
    assemble_block(world, ctx);
    load_block_terms(world, ctx, sys);
    assemble_contact(world, ctx, sys);
    try {
      linear_solve(world, ctx, sys);
      FAIL() << "expected a SolverError";
    } catch (const SolverError& e) {
      std::printf("[measured] %s%s: %s\n", to_string(c.kind), how, e.what());
      EXPECT_EQ(e.block(), culprit);
      EXPECT_NE(std::string(e.what()).find("block " + std::to_string(culprit) + " is not restrained in"),
                std::string::npos);
      if (supernodal) {
        EXPECT_TRUE(sys.supernodal);
        supernodal_messages.push_back(e.what());
      }
    }
  }
  if (supernodal_messages.size() == 2) {
    EXPECT_EQ(supernodal_messages[0], supernodal_messages[1]);
  }
}

TEST(LinearSolve, SettingsChooseTheSolver) {
  // The plane-strain block between plates (well posed: every contact closed and locked):
  // Auto resolves to the block Cholesky (below 1,000 unknowns); an explicit choice is kept whatever the
  // size, and both factorisations give the same vertices to round-off.
  std::printf("[measured] CHOLMOD %s, ordering %s\n", cholmod_available() ? "linked" : "absent", to_string(SolverDiagnostics{}.fill_ordering));
  std::vector<std::pair<LinearSolverKind, LinearSolverKind>> cases{{LinearSolverKind::Auto, LinearSolverKind::BlockCholesky},
                                                                   {LinearSolverKind::EigenLdlt, LinearSolverKind::EigenLdlt}};
  if (cholmod_available()) cases.emplace_back(LinearSolverKind::CholmodSupernodal, LinearSolverKind::CholmodSupernodal);
  std::vector<Vec2> reference;
  for (auto [requested, expected] : cases) {
    Scene s = scenes::compressed_block(1e6);
    s.settings.linear_solver = requested;
    World w(s);
    EXPECT_EQ(w.solver_state().kind, available_solver(requested));
    w.run(20);
    EXPECT_EQ(w.solver_state().active, expected) << to_string(requested);
    EXPECT_GT(w.solver_state().factorizations, 0);
    std::vector<Vec2> c;
    for (int k = 0; k < w.blocks().vertex_count(1); ++k) c.push_back(w.blocks().vertex(1, k));
    if (reference.empty()) reference = c;
    double moved = 0, differs = 0;
    for (size_t i = 0; i < c.size(); ++i) {
      moved = std::max(moved, (c[i] - s.blocks[1].vertices[i]).norm());
      differs = std::max(differs, (c[i] - reference[i]).norm());
    }
    std::printf("[measured] %s: largest vertex move %.3e m, largest difference from auto %.3e m\n", to_string(requested),
                moved, differs);
    EXPECT_GT(moved, 1e-4);
    EXPECT_LE(differs, 1e-9 * moved) << to_string(requested);
  }
  if (!cholmod_available()) {
    Scene s = square_row(3);
    s.settings.linear_solver = LinearSolverKind::CholmodSupernodal;
    EXPECT_THROW(World{s}, InputError);
  }
}

TEST(LinearSolve, PatternOfClosedPairsGivesTheFullPatternsRun) {
  // On the CHOLMOD path the matrix pattern holds only the block pairs of closed contacts (and of
  // open ones about to close), and grows within a step when another contact closes. K is zero on
  // the pairs left out, so the run must be the one that Eigen's LDL^T gives with every candidate
  // pair in its pattern: the same contact states at every step and the same positions to
  // round-off. In a box of 100 falling grains contacts close from afar.
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  // The falling grains are chaotic: any two orderings' round-off grows by about 1e3 per 20 steps
  // once they collide (measured: 9e-15 m after 40 steps, 6e-13 after 60, 7e-10 after 80), so the
  // comparison stops at 60 steps, where the pattern has grown 3 times and 10 contacts are closed.
  const int kSteps = 60;
  auto run = [&](LinearSolverKind kind, int& growths, std::vector<std::vector<ContactState>>& states) {
    Scene s = scenes::granular_box(10, 10);
    s.settings.linear_solver = kind;
    // The state prediction (CHOLMOD path only) starts the open-close loop elsewhere, so the
    // loop may settle on other allowed states: this comparison of patterns runs without it.
    s.settings.prediction_iterations = 0;
    World w(s);
    for (int k = 0; k < kSteps; ++k) {
      growths += w.step().pattern_growths;
      std::vector<ContactState> st;
      for (const Contact& c : w.contacts()) st.push_back(c.state);
      states.push_back(st);
    }
    EXPECT_EQ(w.solver_state().active, kind);
    return w;
  };
  int grown_cholmod = 0, grown_ldlt = 0;
  std::vector<std::vector<ContactState>> s_cholmod, s_ldlt;
  const World a = run(LinearSolverKind::CholmodSupernodal, grown_cholmod, s_cholmod);
  const World b = run(LinearSolverKind::EigenLdlt, grown_ldlt, s_ldlt);
  int closed = 0;
  for (ContactState c : s_cholmod.back()) closed += c != ContactState::Open;
  double moved = 0, differs = 0;
  for (int i = 0; i < a.blocks().count(); ++i)
    for (int k = 0; k < a.blocks().vertex_count(i); ++k) {
      moved = std::max(moved, (a.blocks().vertex(i, k) - a.scene().blocks[i].vertices[k]).norm());
      differs = std::max(differs, (a.blocks().vertex(i, k) - b.blocks().vertex(i, k)).norm());
    }
  std::printf("[measured] %d steps: pattern grown %d times (ldlt %d), %d of %zu contacts closed at the end, largest "
              "vertex move %.3e m, largest difference cholmod - ldlt %.3e m\n",
              kSteps, grown_cholmod, grown_ldlt, closed, s_cholmod.back().size(), moved, differs);
  EXPECT_GT(grown_cholmod, 0);  // the growth path ran
  EXPECT_EQ(grown_ldlt, 0);     // LDL^T keeps every candidate pair
  EXPECT_GE(closed, 10);
  ASSERT_EQ(s_cholmod.size(), s_ldlt.size());
  for (size_t k = 0; k < s_cholmod.size(); ++k) ASSERT_EQ(s_cholmod[k], s_ldlt[k]) << "contact states differ at step " << k;
  EXPECT_GT(moved, 1e-2);
  EXPECT_LE(differs, 1e-9 * moved);
}

// The state prediction (Settings::prediction_iterations, CHOLMOD path) only picks where the
// open-close loop starts; the loop converges by the same rules. With CHOLMOD forced on small
// scenes of known answer, prediction on: the block on a 30 deg incline (friction 20 deg)
// slides its analytic distance, and a stack of ten blocks rests on the base with its weight.
TEST(LinearSolve, StatePredictionKeepsTheAnalyticAnswers) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  {
    Scene s = scenes::incline(30, 20, AnalysisMode::Dynamic);
    s.settings.linear_solver = LinearSolverKind::CholmodSupernodal;
    ASSERT_GT(s.settings.prediction_iterations, 0);  // the default
    World world(s);
    while (world.time() < 1.0 - 1e-9) world.step();
    EXPECT_GT(world.solver_state().predictions, 0);
    const double a = deg_to_rad(30), phi = deg_to_rad(20), t = world.time();
    const double exact = 0.5 * 9.81 * (std::sin(a) - std::cos(a) * std::tan(phi)) * t * t;
    const double d = scenes::incline_displacement(world, 30);
    std::printf("[measured] incline, CHOLMOD with prediction: d = %.8f m, analytic %.8f m\n", d, exact);
    EXPECT_NEAR(d, exact, 0.01 * exact);
    for (const Contact& c : world.contacts()) EXPECT_EQ(c.state, ContactState::Sliding);
  }
  {
    const int count = 10;
    Scene s = scenes::stack(count, 1.0, 9.81, 2000);
    s.settings.linear_solver = LinearSolverKind::CholmodSupernodal;
    World world(s);
    world.run(500);
    EXPECT_GT(world.solver_state().predictions, 0);
    double reaction = 0;
    for (const Contact& c : world.contacts())
      if (c.b == 0 || c.a == 0) {
        const Vec2 f = contact_force_on_a(c);  // on block a
        reaction += c.a == 0 ? -f.y() : f.y();
      }
    const double weight = count * 2000 * 9.81;
    std::printf("[measured] stack, CHOLMOD with prediction: reaction / weight - 1 = %.2e\n", reaction / weight - 1);
    EXPECT_NEAR(reaction, weight, 1e-3 * weight);
  }
}

// The prediction runs in a jammed packing and not in a loose one (kPredictionMinCoordination):
// 100 grains falling into a box (CHOLMOD forced) predict nothing in their first 60 steps; the
// paper's 50 grains, consolidated and sheared (CHOLMOD forced), predict state changes in their
// loading steps, and every step settles. With prediction off (0) nothing is predicted.
TEST(LinearSolve, StatePredictionRunsInJammedPackingsOnly) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  {
    Scene s = scenes::granular_box(10, 10);
    s.settings.linear_solver = LinearSolverKind::CholmodSupernodal;
    World w(s);
    w.run(60);
    EXPECT_EQ(w.solver_state().predictions, 0);
  }
  long attempts = 0;
  auto shear = [&attempts](int iterations, long& predicted) {
    BiaxialConfig c = circles_config();
    c.settings.linear_solver = LinearSolverKind::CholmodSupernodal;
    c.settings.prediction_iterations = iterations;
    BiaxialTest t(c);
    t.consolidate();
    const long before = t.world().solver_state().predictions;
    for (int k = 0; k < 60; ++k) {
      t.prescribe_shear_step();
      const StepReport r = t.world().step();
      EXPECT_TRUE(r.converged) << "step " << r.step;
      predicted += r.predicted_changes;
      if (iterations > 0) attempts += r.attempts;
    }
    return t.world().solver_state().predictions - before;
  };
  long predicted_on = 0, predicted_off = 0;
  const long on = shear(6, predicted_on);
  const long off = shear(0, predicted_off);
  std::printf("[measured] 60 loading steps of the paper's 50 grains on CHOLMOD: %ld predictions in %ld attempts, %ld state "
              "changes predicted\n", on, attempts, predicted_on);
  // One per attempt but the first loading step's: its top plate goes from load to displacement
  // control (v0 prescribed), a new numbering of the unknowns, with no factor to predict from.
  EXPECT_GE(on, attempts - 1);
  EXPECT_GT(predicted_on, 0);
  EXPECT_EQ(off, 0);
  EXPECT_EQ(predicted_off, 0);
}

// Supernodal factors are made by factorize_supernodal (supernodal_factor.h) on
// Settings::threads threads, the BLAS under them on one: each supernode takes its
// descendants' updates in a fixed order, so the bits are those of one thread whatever the
// count and whichever thread finishes first (run repeatedly here to vary the schedule), and
// whatever thread count the BLAS was left at (OPENBLAS_NUM_THREADS=2 would leave 2). The answer
// is cholmod_factorize's to round-off (own_supernodal_factorization = false makes the factor with it).
TEST(LinearSolve, SupernodalFactorsBitsDoNotDependOnThreads) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  std::printf("[measured] BLAS: %s\n", blas_description().c_str());
  StepContext ctx;
  BiaxialConfig config;
  config.layout = layout_filling(0.100, 0.193, 0.008);  // 300-odd grains of 8 mm in the paper's box
  config.layout.closed_lattice = false;
  BiaxialTest test = consolidating_specimen(ctx, config);
  World& world = test.world();
  world.set_threads(1);
  size_t supernodes = 0;
  auto solve = [&](bool own_factorization = true) {
    SolverState sys(LinearSolverKind::CholmodSupernodal);
    sys.diagnostics.own_supernodal_factorization = own_factorization;
    sys.supernodal_switch = 0;  // supernodal at any size
    StepContext c = ctx;
    build_system_pattern(world, c, sys);
    assemble_block(world, c);
    load_block_terms(world, c, sys);
    assemble_contact(world, c, sys);
    const double residual = linear_solve(world, c, sys);
    EXPECT_TRUE(sys.supernodal);
    EXPECT_LT(residual, 1e-12);
    supernodes = static_cast<size_t>(sys.supernodes);
    return unknowns_of(sys, c);
  };
  const Eigen::VectorXd one = solve();
  ASSERT_GT(supernodes, 100u) << "too few supernodes for the threads to share";
  if (blas_thread_control()) {
    use_blas_threads(2);
    EXPECT_EQ(solve(), one) << "after the BLAS was left at 2 threads";
    EXPECT_EQ(blas_threads(), 1);
  }
  world.set_threads(2);
  int same = 0;
  for (int k = 0; k < 10; ++k) same += solve() == one;
  EXPECT_EQ(same, 10) << "solves on 2 threads with the bits of 1";
  world.set_threads(3);
  EXPECT_EQ(solve(), one) << "on 3 threads";
  world.set_threads(1);
  const Eigen::VectorXd cholmod = solve(false);
  const double differ = (cholmod - one).cwiseAbs().maxCoeff() / one.cwiseAbs().maxCoeff();
  std::printf("[measured] %d unknowns, %zu supernodes: 2 and 3 threads give the bits of 1 (%d of 10 repeats); "
              "cholmod_factorize against factorize_supernodal: largest difference / largest |d| = %.2e\n",
              static_cast<int>(one.size()), supernodes, same, differ);
  EXPECT_LT(differ, 1e-10);

  // Bad counts are refused, naming the setting.
  for (int bad : {0, kMaxThreads + 1}) {
    try {
      world.set_threads(bad);
      ADD_FAILURE() << "threads " << bad << " accepted";
    } catch (const InputError& e) {
      std::printf("[measured] %s\n", e.what());
      EXPECT_NE(std::string(e.what()).find("settings.threads"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(world.settings().threads, 1);
  if (blas_thread_control()) {
    try {
      use_blas_threads(100000);
      ADD_FAILURE() << "100,000 BLAS threads accepted";
    } catch (const InputError& e) {
      std::printf("[measured] %s\n", e.what());
      EXPECT_NE(std::string(e.what()).find("runs at most"), std::string::npos) << e.what();
    }
    use_blas_threads(1);
  }
}

// A new pattern's symbolic analysis runs on another thread from the moment the pattern is
// built, beside the assembly and the state prediction (linear_solve.h). It reads only the
// pattern, so the attempt's factorisation gives the bits of one that analyses there
// (SolverDiagnostics::analysis_ahead = false). The paper's 50 grains, CHOLMOD forced, consolidated (jammed, so the
// prediction runs), at a loading step's contacts: a factor of every candidate pair's pattern,
// then the closed pairs' pattern (new, so analysed), the prediction and the solve; twice, with
// the analysis ahead and without. Then a pattern built and rebuilt before any factorisation:
// the analysis of the first is dropped, the second's taken at the factorisation.
TEST(LinearSolve, AnalysisBesideThePredictionGivesTheSameBits) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  BiaxialConfig config = circles_config();
  config.settings.linear_solver = LinearSolverKind::CholmodSupernodal;
  BiaxialTest test{config};
  test.consolidate();
  test.prescribe_shear_step();
  World& world = test.world();
  StepContext ctx;
  detect_next_step(world, ctx);
  auto solve = [&](bool beside, long& analyses_beside) {
    SolverState sys(LinearSolverKind::CholmodSupernodal);
    StepContext c = ctx;
    build_system_pattern(world, c, sys);  // (c.in_pattern empty: every candidate pair)
    assemble_block(world, c);
    load_block_terms(world, c, sys);
    assemble_contact(world, c, sys);
    linear_solve(world, c, sys);  // the last factor, of every candidate pair's pattern
    sys.diagnostics.analysis_ahead = beside;
    closed_pairs_system(world, c, sys);  // a new pattern, not a grown one: to analyse
    sys.diagnostics.analysis_ahead = true;
    EXPECT_FALSE(sys.analysed);
    assemble_contact(world, c, sys);
    EXPECT_TRUE(predict_displacement(world, c, sys));
    const Eigen::VectorXd predicted = unknowns_of(sys, c);
    EXPECT_EQ(sys.analysed, beside);  // done beside the prediction, or still to do
    const double residual = linear_solve(world, c, sys);
    EXPECT_LT(residual, 1e-12);
    EXPECT_EQ(sys.analyses, 2);
    EXPECT_EQ(sys.analyses_ahead, sys.analyses_beside_prediction);
    analyses_beside = sys.analyses_beside_prediction;
    Eigen::VectorXd out(2 * sys.unknowns);
    out << predicted, unknowns_of(sys, c);
    return out;
  };
  long beside = -1, beside_off = -1;
  const Eigen::VectorXd with = solve(true, beside);
  const Eigen::VectorXd without = solve(false, beside_off);
  std::printf("[measured] %d unknowns: analyses beside the prediction %ld (%ld with the analysis ahead off); the "
              "prediction and the solve bit for bit equal: %s\n",
              static_cast<int>(with.size() / 2), beside, beside_off, with == without ? "yes" : "no");
  EXPECT_EQ(beside, 1);
  EXPECT_EQ(beside_off, 0);
  EXPECT_EQ(with, without);

  // Built twice before a factorisation (no prediction): the first pattern's analysis is
  // dropped unused, the second's is taken by the factorisation, with the bits of one made there.
  auto rebuilt = [&](bool ahead, long& taken) {
    SolverState sys(LinearSolverKind::CholmodSupernodal);
    StepContext c = ctx;
    build_system_pattern(world, c, sys);
    assemble_block(world, c);
    load_block_terms(world, c, sys);
    assemble_contact(world, c, sys);
    linear_solve(world, c, sys);  // (makes the factor workspace)
    sys.diagnostics.analysis_ahead = ahead;
    closed_pairs_system(world, c, sys);  // not yet factorised, so the next is not a growth
    closed_pairs_system(world, c, sys);
    sys.diagnostics.analysis_ahead = true;
    assemble_contact(world, c, sys);
    EXPECT_LT(linear_solve(world, c, sys), 1e-12);
    EXPECT_EQ(sys.analyses, 2);
    taken = sys.analyses_ahead;
    return unknowns_of(sys, c);
  };
  long taken = -1, taken_off = -1;
  const Eigen::VectorXd twice = rebuilt(true, taken), twice_off = rebuilt(false, taken_off);
  std::printf("[measured] pattern built twice before its factorisation: analyses taken from ahead %ld (%ld with "
              "the analysis ahead off); the solve bit for bit equal: %s\n",
              taken, taken_off, twice == twice_off ? "yes" : "no");
  EXPECT_EQ(taken, 1);
  EXPECT_EQ(taken_off, 0);
  EXPECT_EQ(twice, twice_off);
}

// An analysis started ahead holds no reference to the World that started it: the World moved
// away while the analysis may still run (its moved-from shell has no blocks), the solve takes
// the analysis with the bits of one made without the move.
TEST(LinearSolve, AnalysisAheadHoldsNothingOfAWorldThatMoves) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  BiaxialConfig config = circles_config();
  config.settings.linear_solver = LinearSolverKind::CholmodSupernodal;
  auto solve = [&](bool move_away) {
    BiaxialTest test{config};
    test.consolidate();
    test.prescribe_shear_step();
    StepContext c;
    detect_next_step(test.world(), c);
    SolverState sys(LinearSolverKind::CholmodSupernodal);
    build_system_pattern(test.world(), c, sys);
    assemble_block(test.world(), c);
    load_block_terms(test.world(), c, sys);
    assemble_contact(test.world(), c, sys);
    linear_solve(test.world(), c, sys);  // (makes the factor workspace)
    closed_pairs_system(test.world(), c, sys);  // a new pattern: its analysis starts ahead
    std::optional<World> moved;
    if (move_away) moved.emplace(std::move(test.world()));
    World& world = move_away ? *moved : test.world();
    assemble_contact(world, c, sys);
    EXPECT_LT(linear_solve(world, c, sys), 1e-12);
    EXPECT_EQ(sys.analyses_ahead, 1);
    return unknowns_of(sys, c);
  };
  EXPECT_EQ(solve(true), solve(false));
}

// OpenBLAS's pthread build keeps worker threads once it has run on more than one: a new
// SolverState stops them (release_idle_blas_threads), and the BLAS still runs on more threads
// afterwards when asked. Counted as the process's threads (/proc/self/task).
TEST(LinearSolve, ANewSolverStateStopsTheBlasIdleThreads) {
  auto threads = [] {
    int count = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) ++count;
    return count;
  };
  using Dgemm = void (*)(const char*, const char*, const int*, const int*, const int*, const double*, const double*,
                         const int*, const double*, const int*, const double*, double*, const int*);
  const auto dgemm = reinterpret_cast<Dgemm>(dlsym(RTLD_DEFAULT, "dgemm_"));
  if (!blas_thread_control() || !dgemm || std::thread::hardware_concurrency() < 2) {
    std::printf("[measured] %s, %u cores: no idle BLAS threads to stop\n", blas_description().c_str(),
                std::thread::hardware_concurrency());
    SolverState sys;  // (and nothing to fail)
    return;
  }
  const int n = 300;
  std::vector<double> a(n * n, 1.0), b(n * n, 2.0), c(n * n, 0.0);
  const double one = 1, zero = 0;
  auto multiply = [&] {
    dgemm("N", "N", &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c.data(), &n);
    return c[0];
  };
  use_blas_threads(2);
  multiply();  // the workers run
  const int with_workers = threads();
  { SolverState sys; }
  const int after = threads();
  EXPECT_EQ(multiply(), 2.0 * n);  // still runs, and starts its workers again
  const int again = threads();
  use_blas_threads(1);
  { SolverState sys; }
  std::printf("[measured] %s: %d threads with the BLAS workers, %d after a new SolverState, %d once the BLAS ran on "
              "2 threads again, %d after the next SolverState\n",
              blas_description().c_str(), with_workers, after, again, threads());
  EXPECT_LT(after, with_workers);
  EXPECT_EQ(again, with_workers);
}
