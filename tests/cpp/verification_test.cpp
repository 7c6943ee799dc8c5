// SPDX-License-Identifier: MIT
// The engine's verification scenes, each asserted against an analytic answer (issue 2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dda/dda.h"
#include "dda/verification_scenes.h"

using namespace dda;

// 1. Block on a 30 deg incline with friction 35 deg stays: displacement < 1e-6 m over 1 s.
TEST(Verification, InclineBelowFrictionAngleStays) {
  World world(scenes::incline(30, 35, AnalysisMode::Dynamic));
  double largest = 0;
  while (world.time() < 1.0 - 1e-9) {
    world.step();
    largest = std::max(largest, (world.blocks().centroid[1] - world.blocks().initial_centroid[1]).norm());
  }
  std::printf("[measured] incline 30/35: largest displacement %.3e m over 1 s\n", largest);
  EXPECT_LT(largest, 1e-6);
  for (const Contact& c : world.contacts()) EXPECT_EQ(c.state, ContactState::Locked);
}

// 2. Sliding block, 30 deg incline, friction 20 deg, dynamic: d(1 s) within 1 % of
//    g (sin a - cos a tan phi) t^2 / 2.
TEST(Verification, InclineSlidingMatchesAnalytic) {
  World world(scenes::incline(30, 20, AnalysisMode::Dynamic));
  while (world.time() < 1.0 - 1e-9) world.step();
  const double a = deg_to_rad(30), phi = deg_to_rad(20);
  const double t = world.time();
  const double exact = 0.5 * 9.81 * (std::sin(a) - std::cos(a) * std::tan(phi)) * t * t;
  const double d = scenes::incline_displacement(world, 30);
  std::printf("[measured] incline 30/20: d = %.8f m, analytic %.8f m, relative error %.2e\n", d, exact,
              (d - exact) / exact);
  EXPECT_NEAR(d, exact, 0.01 * exact);
  for (const Contact& c : world.contacts()) EXPECT_EQ(c.state, ContactState::Sliding);
}

// 3. One block compressed between two rigid plates, plane strain: its strain matches
//    eps_y = -(1 - nu^2) P / (E L), eps_x = nu (1 + nu) P / (E L) within 1 %.
TEST(Verification, CompressedBlockPlaneStrain) {
  const double force = 1e5, e = 1e8, nu = 0.25, size = 1.0;
  World world(scenes::compressed_block(force, e, nu, size));
  for (int k = 0; k < 300; ++k) world.step();
  const Vec3 sigma = world.blocks().stress[1];
  const double sy = -force / size;
  // Block strain from its deformed shape: width and height of the (still rectangular) block.
  const auto v = world.blocks().vertices(1);
  const double width = (v[1] - v[0]).norm(), height = (v[3] - v[0]).norm();
  const double eps_x = width / size - 1, eps_y = height / size - 1;
  const double exact_y = (1 - nu * nu) * sy / e, exact_x = -nu * (1 + nu) * sy / e;
  std::printf("[measured] compression: eps_y %.6e (exact %.6e), eps_x %.6e (exact %.6e), sigma_y %.1f Pa\n",
              eps_y, exact_y, eps_x, exact_x, sigma[1]);
  EXPECT_NEAR(eps_y, exact_y, 0.01 * std::abs(exact_y));
  EXPECT_NEAR(eps_x, exact_x, 0.01 * std::abs(exact_x));
  EXPECT_NEAR(sigma[1], sy, 0.01 * std::abs(sy));
  EXPECT_NEAR(sigma[0], 0, 0.01 * std::abs(sy));
}

// 4. A free spinning block, 10 turns: area kept to 1e-9 with exact rotation; the linearised
//    update grows it by (1 + r0^2) per step.
TEST(Verification, SpinningBlockKeepsArea) {
  const double omega = 2 * kPi, dt = 1e-3;
  const int steps = 10000;  // 10 turns
  World exact(scenes::spinning_square(omega, dt, true));
  World linear(scenes::spinning_square(omega, dt, false));
  exact.run(steps);
  linear.run(steps);
  const double drift = exact.blocks().area[0] - 1.0;
  const double growth = linear.blocks().area[0] - 1.0;
  const double predicted = std::pow(1 + omega * dt * omega * dt, steps) - 1;
  std::printf("[measured] spinning: exact area change %.2e, linear %.4e (predicted (1+r^2)^n - 1 = %.4e)\n",
              drift, growth, predicted);
  EXPECT_LT(std::abs(drift), 1e-9);
  EXPECT_NEAR(exact.blocks().rotation_rad[0], 10 * 2 * kPi, 1e-9);
  EXPECT_NEAR(exact.blocks().velocity[0][kR0], omega, 1e-12);
  EXPECT_NEAR(growth, predicted, 1e-6 * predicted);
}

// 4b. Velocity damping in dynamic mode (Settings::velocity_ratio = beta): a free block carries
//     beta^n of its initial velocity after n steps and has moved v0 dt (1 - beta^n) / (1 - beta)
//     (each step moves D = v dt exactly: no force, so (2M/dt^2) D = (2/dt) M v).
TEST(Verification, DampedFreeFlightDecaysGeometrically) {
  const double omega = 3.0, dt = 1e-3, beta = 0.9;
  const int steps = 50;
  Scene s = scenes::spinning_square(omega, dt, true);
  s.blocks[0].initial_velocity[kU0] = 0.3;
  s.blocks[0].initial_velocity[kV0] = -0.2;
  s.settings.velocity_ratio = beta;
  World w(s);
  const Vec2 c0 = w.blocks().centroid[0];
  w.run(steps);
  const double decay = std::pow(beta, steps), travel = dt * (1 - decay) / (1 - beta);
  const Vec6& v = w.blocks().velocity[0];
  const Vec2 moved = w.blocks().centroid[0] - c0;
  std::printf("[measured] damped flight: u %.15f (expected %.15f), rotation %.15f (expected %.15f)\n", moved.x(),
              0.3 * travel, w.blocks().rotation_rad[0], omega * travel);
  EXPECT_NEAR(v[kU0], 0.3 * decay, 1e-14);
  EXPECT_NEAR(v[kV0], -0.2 * decay, 1e-14);
  EXPECT_NEAR(v[kR0], omega * decay, 1e-13);
  EXPECT_NEAR(moved.x(), 0.3 * travel, 1e-14);
  EXPECT_NEAR(moved.y(), -0.2 * travel, 1e-14);
  EXPECT_NEAR(w.blocks().rotation_rad[0], omega * travel, 1e-13);
  // Leaving dynamic mode zeroes the velocities; a ratio outside [0, 1] is refused by name.
  w.set_analysis_mode(AnalysisMode::Static);
  EXPECT_EQ(w.blocks().velocity[0], Vec6::Zero());
  EXPECT_EQ(w.settings().mode, AnalysisMode::Static);
  try {
    w.set_analysis_mode(AnalysisMode::Dynamic, 1.5);
    ADD_FAILURE() << "a velocity ratio of 1.5 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("velocity_ratio"), std::string::npos) << e.what();
  }
  EXPECT_EQ(w.settings().mode, AnalysisMode::Static);  // the refused switch changed nothing
}

// 5. Ten blocks stacked on a fixed base under gravity: the base reaction equals the total
//    weight within 0.1 %, and settlement stops over 1000 steps.
TEST(Verification, StackBaseReactionAndNoCreep) {
  const int count = 10;
  const double size = 1.0, g = 9.81, rho = 2000;
  World world(scenes::stack(count, size, g, rho));
  world.run(500);
  const double top_500 = world.blocks().centroid[count].y();
  world.run(500);
  const double top_1000 = world.blocks().centroid[count].y();
  double reaction = 0;
  for (const Contact& c : world.contacts()) {
    if (c.b == 0 || c.a == 0) {
      const Vec2 f = contact_force_on_a(c);  // on block a
      reaction += c.a == 0 ? -f.y() : f.y();
    }
  }
  const double weight = count * rho * size * size * g;
  std::printf("[measured] stack: reaction %.3f N/m, weight %.3f N/m (rel %.2e); top settles %.3e m in steps 500-1000\n",
              reaction, weight, reaction / weight - 1, top_500 - top_1000);
  EXPECT_NEAR(reaction, weight, 1e-3 * weight);
  EXPECT_LT(std::abs(top_500 - top_1000), 1e-3 * world.settings().penetration_target * world.w0());
}

// 6. Two diamonds corner to corner under a vertical load: penetration within the bound, no
//    contact flips state back and forth, no lateral drift.
TEST(Verification, DiamondsCornerToCorner) {
  const double force = 1e6;
  World world(scenes::diamonds(force));
  int flips = 0;
  ContactState last = ContactState::Open;
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const StepReport r = world.step();
    worst = std::max(worst, r.max_penetration);
    ASSERT_EQ(world.contacts().size(), 1u) << "step " << k;
    const ContactState s = world.contacts()[0].state;
    if (k > 0 && s != last) ++flips;
    last = s;
  }
  const Vec2 drift = world.blocks().centroid[1] - world.blocks().initial_centroid[1];
  std::printf("[measured] diamonds: lateral drift %.2e m, settlement %.3e m, penetration %.3e m (limit %.3e), flips %d\n",
              drift.x(), drift.y(), worst, world.penetration_limit(), flips);
  EXPECT_EQ(world.contacts()[0].kind, ContactKind::VertexVertex);
  EXPECT_NEAR(std::abs(world.contacts()[0].normal.y()), 1.0, 1e-12);  // vertical
  EXPECT_LT(worst, world.penetration_limit());
  EXPECT_EQ(flips, 0);
  EXPECT_LT(std::abs(drift.x()), 1e-9);
  EXPECT_LT(std::abs(world.blocks().rotation_rad[1]), 1e-9);
}

// 7. Five deformable blocks stacked on a fixed base under gravity: after the column settles,
//    the total contact force across each interface equals the weight of the blocks above it,
//    rho x INITIAL area x g, to 1e-9. Mass is conserved while the blocks strain (a soft
//    material, so that the strained area differs from the initial one by about 1e-3).
TEST(Verification, DeformableColumnInterfaceForcesEqualWeightAbove) {
  const int count = 5;
  const double size = 1.0, g = 9.81, rho = 2000;
  Scene scene = scenes::stack(count, size, g, rho);
  scene.materials[0].youngs_modulus = 1e8;
  scene.settings.adaptive_penalty = false;  // a fixed pn, so that the column comes to rest
  for (int i = 1; i <= count; ++i) scene.blocks[i].model = BlockModel::Deformable;
  World world(scene);
  world.run(300);
  double worst = 0, strained = 0;
  for (int k = 0; k < count; ++k) {  // interface between block k (below) and k + 1
    double carried = 0;
    for (const Contact& c : world.contacts()) {
      if (!((c.a == k && c.b == k + 1) || (c.a == k + 1 && c.b == k))) continue;
      const Vec2 f = contact_force_on_a(c);  // on block a
      carried += c.a == k + 1 ? f.y() : -f.y();
    }
    const double above = (count - k) * rho * size * size * g;
    worst = std::max(worst, std::abs(carried / above - 1));
    strained = std::max(strained, std::abs(world.blocks().area[k + 1] / (size * size) - 1));
  }
  std::printf("[measured] deformable column: worst interface force / weight above - 1 = %.2e; largest |S/S0 - 1| %.2e\n",
              worst, strained);
  EXPECT_GT(strained, 1e-4);  // the blocks did strain: the test can tell current from initial area
  EXPECT_LT(worst, 1e-9);
  for (int i = 1; i <= count; ++i) EXPECT_EQ(world.blocks().initial_area[i], size * size);
}

// 8. A 1 m block placed exactly on the slope (30 deg, friction 20 deg, dynamic, the incline
//    scene's settings but the time step): its contacts start closed, as Shi's initial locks
//    have them, so it slides from the first step with friction and follows
//    s = g (sin a - cos a tan phi) t^2 / 2 within 0.1 % at t = 1 s, at zero gap and moved 1e-12 m
//    into or off the slope, at every dt. An open start let it fall freely for the first step and
//    land with a bounce (3.4 % at dt 1e-2). The scene's penalty is fixed: the adaptive rule's
//    first steps divide pn by 3 a step, and the block sinks, held locked, for about 30 steps.
TEST(Verification, InclineAtZeroGapSlidesFromTheFirstStep) {
  const double g = 9.81, a = deg_to_rad(30), phi = deg_to_rad(20);
  const double exact = 0.5 * g * (std::sin(a) - std::cos(a) * std::tan(phi));  // at t = 1 s
  EXPECT_NEAR(exact, 0.906407, 5e-7);
  for (bool level : {true, false}) {
    for (double gap : {0.0, 1e-12, -1e-12}) {
      for (double dt : {1e-2, 5e-3, 1e-3, 1e-4}) {
        // Level: the plank level and gravity tilted, an exact gap. Tilted: the plank rotated by
        // the slope, the block moved `gap` along the slope's normal (round-off adds 1e-16 m).
        Scene scene = level ? scenes::level_incline(30, 20, gap, 1.0, g)
                            : scenes::incline(30, 20, AnalysisMode::Dynamic, g, 1.0, 4.0, 2.5);
        if (!level)
          for (Vec2& v : scene.blocks[1].vertices) v += gap * Vec2(-std::sin(a), std::cos(a));
        scene.settings.time_step = scene.settings.max_time_step = dt;
        World world(scene);
        while (world.time() < 1.0 - 1e-9) world.step();
        const double t = world.time();
        const double d = level ? world.blocks().centroid[1].x() - world.blocks().initial_centroid[1].x()
                               : scenes::incline_displacement(world, 30);
        const double error = d / (exact * t * t) - 1;
        std::printf("[measured] %s incline at gap %+.0e m, dt %.0e s: s(%.4f s) = %.6f m, relative error %+.2e\n",
                    level ? "level" : "tilted", gap, dt, t, d, error);
        EXPECT_LT(std::abs(error), 1e-3) << (level ? "level" : "tilted") << ", gap " << gap << " m, dt " << dt << " s";
      }
    }
  }
}

// 8b. The same with ntdda's open-to-close tolerance s0 = 2e-4: an open contact closes only
//     2e-4 w0 deep, so a block starting open at zero gap sank, then was thrown off the slope
//     (3.5 m up at dt 1e-3). Contacts within s0 w0 at the start start closed, as in [N].
TEST(Verification, InclineAtZeroGapWithShisOpenCloseTolerance) {
  const double g = 9.81, a = deg_to_rad(30), phi = deg_to_rad(20);
  const double exact = 0.5 * g * (std::sin(a) - std::cos(a) * std::tan(phi));
  for (double dt : {1e-2, 1e-3}) {
    Scene scene = scenes::level_incline(30, 20, 0.0, 1.0, g);
    scene.settings.time_step = scene.settings.max_time_step = dt;
    scene.settings.open_to_close_tolerance = 2e-4;
    World world(scene);
    double lift = 0;
    while (world.time() < 1.0 - 1e-9) {
      world.step();
      lift = std::max(lift, world.blocks().centroid[1].y() - world.blocks().initial_centroid[1].y());
    }
    const double t = world.time();
    const double error = (world.blocks().centroid[1].x() - world.blocks().initial_centroid[1].x()) / (exact * t * t) - 1;
    std::printf("[measured] level incline, s0 = 2e-4, dt %.0e s: relative error %+.2e, largest lift %.2e m\n", dt, error, lift);
    EXPECT_LT(std::abs(error), 1e-3) << "dt " << dt << " s";
    EXPECT_LE(lift, 0);
  }
}

// 9. The friction of a sliding contact follows its normal force within the step. A rigid 1 m
//    block slides on a level fixed plank (friction 20 deg, dynamic, fixed dt and penalty),
//    pushed by a horizontal load H = m g at its centroid and pressed by a vertical one that
//    grows each step, V_k = m g t_k (t_k the step's start time), to t = 1 s. The friction, mu
//    (m g + V_k), changes every step; a constant force over a step moves a rigid block exactly
//    in DDA's time integration, so the velocity after the steps is
//    v = sum_k (H - mu (m g + V_k)) dt / m. With the friction lagged one iterate (Settings::
//    friction_settle_limit 0) each step's friction is the previous step's: v is off by
//    mu g dt (0.8 % at dt 1e-2). With the settling it is the step's own, to the tolerance.
TEST(Verification, SlidingFrictionFollowsAGrowingNormalLoad) {
  const double g = 9.81, mu = std::tan(deg_to_rad(20));
  for (const int limit : {0, Settings{}.friction_settle_limit}) {
    for (const double dt : {1e-2, 1e-3}) {
      Scene scene = scenes::level_incline(0, 20, 0.0, 1.0, g);
      scene.settings.time_step = scene.settings.max_time_step = dt;
      scene.settings.adapt_time_step = false;
      scene.settings.friction_settle_limit = limit;
      const double m = scene.materials[0].density * 1.0;  // the 1 m square
      PointLoad push;
      push.block = 1;
      push.point = Vec2(1.5, 0.5);  // the block's centroid
      scene.point_loads.push_back(push);
      World world(scene);
      double exact_v = 0;
      int steps = 0, solves = 0;
      while (world.time() < 1.0 - 1e-9) {
        const double v_load = m * g * world.time();
        world.set_point_load(0, Vec2(m * g, -v_load));
        exact_v += (m * g - mu * (m * g + v_load)) * dt / m;
        solves += world.step().friction_solves;
        ++steps;
      }
      const double v = world.blocks().velocity[1][0];
      const double error = v / exact_v - 1;
      std::printf("[measured] growing normal load, friction settle limit %d, dt %.0e s: v = %.8f m/s, exact %.8f, "
                  "relative error %+.2e, %.2f settling solves a step\n",
                  limit, dt, v, exact_v, error, static_cast<double>(solves) / steps);
      if (limit == 0) {
        EXPECT_NEAR(error, mu * g * dt / exact_v, 0.1 * mu * g * dt / exact_v) << "dt " << dt;  // the lag, as predicted
      } else {
        EXPECT_LT(std::abs(error), 1e-5) << "dt " << dt;
      }
    }
  }
}

// 11. The benchmarks' static grid (square_grid, 4 rows x 3 columns of deformable squares on a
//     fixed base): its layout, and at rest the base carries the grid's weight (to 1e-3) and
//     each row settles more than the row below it.
TEST(Verification, SquareGridBaseCarriesItsWeight) {
  const int rows = 4, columns = 3;
  const Scene scene = scenes::square_grid(rows, columns);
  ASSERT_EQ(scene.blocks.size(), 1u + rows * columns);
  EXPECT_EQ(scene.blocks[0].model, BlockModel::Fixed);
  World world(scene);
  const Vec2 centre = world.blocks().centroid[1 + 2 * columns + 1];  // row 2, column 1
  EXPECT_NEAR(centre.x(), 1.5, 1e-12);
  EXPECT_NEAR(centre.y(), 2.5, 1e-12);
  std::vector<double> y0(world.blocks().count());
  for (int b = 0; b < world.blocks().count(); ++b) y0[b] = world.blocks().centroid[b].y();
  world.run(300);
  double reaction = 0;
  for (const Contact& c : world.contacts()) {
    if (c.b == 0 || c.a == 0) {
      const Vec2 f = contact_force_on_a(c);  // on block a
      reaction += c.a == 0 ? -f.y() : f.y();
    }
  }
  const Material& m = scene.materials[0];
  const double weight = rows * columns * m.density * 9.81;  // unit squares
  std::vector<double> settlement(rows, 0.0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      const int b = 1 + r * columns + c;
      settlement[r] += (y0[b] - world.blocks().centroid[b].y()) / columns;
    }
  std::printf("[measured] square grid 4 x 3: base reaction %.3f N/m, weight %.3f N/m (rel %.2e); row settlement "
              "%.3e .. %.3e m\n", reaction, weight, reaction / weight - 1, settlement.front(), settlement.back());
  EXPECT_NEAR(reaction, weight, 1e-3 * weight);
  EXPECT_GT(settlement[0], 0);
  for (int r = 1; r < rows; ++r) EXPECT_GT(settlement[r], settlement[r - 1]) << "row " << r;
  EXPECT_THROW(scenes::square_grid(0, 3), InputError);
  EXPECT_THROW(scenes::square_grid(2, 3, -1.0), InputError);
}
