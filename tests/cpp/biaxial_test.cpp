// SPDX-License-Identifier: MIT
// The biaxial test: specimen geometry, consolidation, loading, an unload-reload loop.
#include <gtest/gtest.h>

#include <sstream>

#include <cmath>
#include <cstdio>

#include "dda/biaxial.h"
#include "dda/errors.h"
#include "dda/geometry.h"
#include "solver/linear_solve.h"
#include "dda/specimen.h"

using namespace dda;

TEST(Specimen, ClosedLatticeFitsThePapersBox) {
  // The default: the touching spacing d cos(pi/22) and a lower pitch, inside the paper's box.
  const Specimen s = paper_specimen();
  ASSERT_EQ(s.count(), 50);
  EXPECT_LT(s.width, 0.100);
  EXPECT_GT(s.width, 0.099);
  EXPECT_LT(s.height, 0.1932);
  EXPECT_GT(s.height, 0.189);
}

// The layout of the circles (closed_lattice false): the paper's box to the bit.
TEST(Specimen, PaperLayoutGeometry) {
  SpecimenLayout circles;
  circles.closed_lattice = false;
  const Specimen s = paper_specimen(circles);
  ASSERT_EQ(s.count(), 50);  // 11 rows, alternately 5 and 4
  EXPECT_NEAR(s.width, 0.100, 1e-15);
  EXPECT_NEAR(s.height, 0.02 + 10 * 0.02 * std::sin(kPi / 3), 1e-15);
  EXPECT_NEAR(s.height, 0.1932, 1e-4);
  int row_counts[11] = {};
  for (const auto& p : s.particles) {
    ASSERT_EQ(p.size(), 11u);
    Vec2 c = Vec2::Zero();
    for (const Vec2& v : p) c += v / 11.0;
    // first vertex straight up from the centroid, at the circumscribed radius
    EXPECT_NEAR(p[0].x(), c.x(), 1e-15);
    EXPECT_NEAR(p[0].y() - c.y(), 0.01, 1e-15);
    const int row = static_cast<int>(std::lround((c.y() - 0.01) / (0.02 * std::sin(kPi / 3))));
    ASSERT_GE(row, 0);
    ASSERT_LT(row, 11);
    ++row_counts[row];
    EXPECT_GE(c.x() - 0.01, -1e-15);
    EXPECT_LE(c.x() + 0.01, 0.1 + 1e-15);
  }
  for (int r = 0; r < 11; ++r) EXPECT_EQ(row_counts[r], r % 2 == 0 ? 5 : 4) << "row " << r;
}

TEST(Specimen, TwoMillimetreReadingFillsThePaperBox) {
  const SpecimenLayout l = layout_filling(0.100, 0.193, 0.002);
  EXPECT_EQ(l.long_row, 50);
  EXPECT_EQ(l.rows, 111);
  const Specimen s = paper_specimen(l);
  EXPECT_EQ(s.count(), 56 * 50 + 55 * 49);  // 5,495 particles
  EXPECT_LE(s.height, 0.193);
}

TEST(Protocol, ParsesAndRefusesWithTheFieldNamed) {
  const auto p = parse_protocol(R"({"segments": [{"load_to_strain": 0.01}, {"unload_to_deviator": 5e4}]})");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].kind, ProtocolSegment::Kind::Unload);
  EXPECT_DOUBLE_EQ(p[1].target, 5e4);
  try {
    parse_protocol(R"({"segments": [{"load_to_strain": 0.01}, {"load_to": 0.02}]})");
    FAIL() << "accepted an unknown field";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("segments[1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_protocol(R"({"segments": [{"load_to_strain": 2}]})"), InputError);
  BiaxialConfig c;
  c.protocol = {{ProtocolSegment::Kind::Unload, -300e3}};  // would need the plate to pull
  EXPECT_THROW(BiaxialTest{c}, InputError);
}

namespace {
BiaxialConfig short_config() {
  BiaxialConfig c;
  c.strain_per_step = 5e-5;
  c.protocol = {{ProtocolSegment::Kind::Load, 0.002}, {ProtocolSegment::Kind::Unload, 20e3},
                {ProtocolSegment::Kind::Load, 0.004}};
  return c;
}
}  // namespace

TEST(Biaxial, ConsolidationReachesTargetWithinOnePercent) {
  BiaxialTest t(short_config());
  const int steps = t.consolidate();
  const BiaxialSample& s = t.history().back();
  std::printf("[measured] consolidation: %d steps, sigma1 %.1f Pa, sigma3 %.1f Pa, porosity %.4f\n", steps, s.sigma1,
              s.sigma3, s.porosity);
  EXPECT_NEAR(s.sigma1, 200e3, 2e3);
  EXPECT_NEAR(s.sigma3, 200e3, 2e3);
  EXPECT_TRUE(t.consolidated());
  EXPECT_GT(s.porosity, 0.14);  // cannot be denser than the triangular lattice of 11-gons
}

// A damped dynamic consolidation (consolidation_velocity_ratio): the steps run in dynamic mode,
// the criterion is the same, and the protocol starts from rest in static mode.
TEST(Biaxial, DampedDynamicConsolidationEndsAtRestInStaticMode) {
  BiaxialConfig c = short_config();
  c.consolidation_velocity_ratio = 0.9;
  BiaxialTest t(c);
  int dynamic_steps = 0;
  bool moving = false;
  const int steps = t.consolidate([&](const BiaxialSample&) {
    dynamic_steps += t.world().settings().mode == AnalysisMode::Dynamic;
    for (const Vec6& v : t.world().blocks().velocity) moving = moving || v.squaredNorm() > 0;
  });
  const BiaxialSample& s = t.history().back();
  BiaxialTest plain(short_config());
  const int static_steps = plain.consolidate();
  std::printf("[measured] damped dynamic consolidation (ratio 0.9): %d steps (static: %d), sigma1 %.1f Pa, sigma3 %.1f Pa, "
              "porosity %.4f (static %.4f)\n", steps, static_steps, s.sigma1, s.sigma3, s.porosity,
              plain.history().back().porosity);
  EXPECT_EQ(dynamic_steps, steps);
  EXPECT_TRUE(moving);  // velocities were carried
  EXPECT_NEAR(s.sigma1, 200e3, 2e3);
  EXPECT_NEAR(s.sigma3, 200e3, 2e3);
  EXPECT_TRUE(t.consolidated());
  EXPECT_EQ(t.world().settings().mode, AnalysisMode::Static);
  for (const Vec6& v : t.world().blocks().velocity) EXPECT_EQ(v, Vec6::Zero());
  // A dynamic protocol after it starts from rest too.
  c.loading_velocity_ratio = 0.5;
  BiaxialTest both(c);
  both.consolidate();
  EXPECT_EQ(both.world().settings().mode, AnalysisMode::Dynamic);
  EXPECT_EQ(both.world().settings().velocity_ratio, 0.5);
  for (const Vec6& v : both.world().blocks().velocity) EXPECT_EQ(v, Vec6::Zero());
  c.consolidation_velocity_ratio = 1.5;
  EXPECT_THROW(BiaxialTest{c}, InputError);
}

// The protocol in dynamic mode: loading_velocity_ratio takes effect at the end of a static
// consolidation, set_loading_velocity_ratio while the protocol runs (at once; back to static mode
// from rest); checkpoints keep it and config() stays what was given (a test made from it runs the
// same way); the bottom plate's sigma1 is recorded either way.
TEST(Biaxial, LoadingVelocityRatioRunsTheProtocolInDynamicMode) {
  BiaxialConfig c = short_config();
  c.loading_velocity_ratio = 0.9;
  BiaxialTest t(c);
  EXPECT_EQ(t.world().settings().mode, AnalysisMode::Static);  // consolidation as before
  EXPECT_EQ(t.config().settings.mode, AnalysisMode::Static);
  EXPECT_EQ(t.config().loading_velocity_ratio, 0.9);
  t.consolidate();
  EXPECT_EQ(t.world().settings().mode, AnalysisMode::Dynamic);  // at the end of consolidation
  EXPECT_EQ(t.world().settings().velocity_ratio, 0.9);
  t.run_protocol();
  bool moving = false;
  for (const Vec6& v : t.world().blocks().velocity) moving = moving || v.squaredNorm() > 0;
  EXPECT_TRUE(moving);  // velocities carried in the protocol
  for (const BiaxialSample& s : t.history()) {
    if (s.segment >= 0) {
      EXPECT_GT(s.sigma1_bottom, 0) << "step " << s.step;
    }
  }
  std::stringstream ck;
  t.save_checkpoint(ck);
  const BiaxialTest back = BiaxialTest::load_checkpoint(ck);
  EXPECT_EQ(back.config().loading_velocity_ratio, 0.9);
  EXPECT_EQ(back.config().settings.mode, AnalysisMode::Static);
  EXPECT_EQ(back.world().settings().mode, AnalysisMode::Dynamic);
  // Switched mid-protocol: dynamic steps carry velocities, back to static mode zeroes them.
  BiaxialTest u(short_config());
  u.consolidate();
  u.set_loading_velocity_ratio(0.5);
  EXPECT_EQ(u.world().settings().mode, AnalysisMode::Dynamic);
  EXPECT_EQ(u.world().settings().velocity_ratio, 0.5);
  for (int k = 0; k < 3; ++k) {
    u.set_servo_loads(u.config().consolidation_stress);
    u.world().step();
  }
  moving = false;
  for (const Vec6& v : u.world().blocks().velocity) moving = moving || v.squaredNorm() > 0;
  EXPECT_TRUE(moving);
  u.set_loading_velocity_ratio(0);
  EXPECT_EQ(u.world().settings().mode, AnalysisMode::Static);
  for (const Vec6& v : u.world().blocks().velocity) EXPECT_EQ(v, Vec6::Zero());
  EXPECT_THROW(u.set_loading_velocity_ratio(1.5), InputError);
  c.loading_velocity_ratio = -0.1;
  EXPECT_THROW(BiaxialTest{c}, InputError);
  u.set_time_step_hold(4);
  EXPECT_EQ(u.config().settings.time_step_hold_iterations, 4);
  EXPECT_EQ(u.world().settings().time_step_hold_iterations, 4);
}

// A loading changed once shear steps exist (a run resumed with another velocity ratio or with
// rigid grains) is a warning, kept in checkpoints: the summary's peak is taken over the whole
// shear history, which then mixes two loadings (a d = 2 mm run resumed at ratio 0.99 reported
// its static-mode steps' 2,050 kPa as its peak). Before the shear, or to the same value: none.
TEST(Biaxial, ALoadingChangedMidProtocolIsAWarning) {
  BiaxialConfig c = short_config();
  c.protocol = {{ProtocolSegment::Kind::Load, 0.0005}};
  BiaxialTest t(c);
  t.set_loading_velocity_ratio(0.5);
  t.set_loading_velocity_ratio(0);
  t.consolidate();
  t.set_particle_model(BlockModel::Rigid);
  t.set_particle_model(BlockModel::Deformable);
  EXPECT_TRUE(t.warnings().empty());
  t.run_protocol();
  const size_t before = t.warnings().size();
  t.set_loading_velocity_ratio(0);
  t.set_particle_model(BlockModel::Deformable);
  EXPECT_EQ(t.warnings().size(), before);
  const std::string at = "step " + std::to_string(t.world().step_count()) + ": ";
  t.set_loading_velocity_ratio(0.9);
  t.set_particle_model(BlockModel::Rigid);
  ASSERT_EQ(t.warnings().size(), before + 2);
  EXPECT_EQ(t.warnings()[before].rfind(at + "loading velocity ratio 0 -> 0.9 from here on; figures over the whole shear history", 0), 0u)
      << t.warnings()[before];
  EXPECT_EQ(t.warnings()[before + 1].rfind(at + "particles deformable -> rigid from here on", 0), 0u) << t.warnings()[before + 1];
  std::stringstream ck;
  t.save_checkpoint(ck);
  EXPECT_EQ(BiaxialTest::load_checkpoint(ck).warnings(), t.warnings());
}

// Particles switched to rigid before the first step (BiaxialTest::set_particle_model) run
// bit for bit as a test built with rigid particles: the switch leaves nothing of the
// deformable model behind (unknowns, factor, pattern).
TEST(Biaxial, RigidParticlesSwitchedBeforeTheFirstStepRunAsBuiltRigid) {
  BiaxialTest switched(short_config());
  switched.set_particle_model(BlockModel::Rigid);
  BiaxialConfig c = short_config();
  c.particle_model = BlockModel::Rigid;
  BiaxialTest built(c);
  const int a = switched.consolidate(), b = built.consolidate();
  std::printf("[measured] rigid consolidation: %d steps switched, %d built rigid; hashes %016llx / %016llx\n", a, b,
              static_cast<unsigned long long>(switched.world().state_hash()),
              static_cast<unsigned long long>(built.world().state_hash()));
  EXPECT_EQ(a, b);
  EXPECT_EQ(switched.world().state_hash(), built.world().state_hash());
  EXPECT_EQ(switched.config().particle_model, BlockModel::Rigid);
}

// Particles made rigid mid-run (a consolidated specimen loaded with half the unknowns): three
// unknowns each from the next step, no strain rate left, the stress kept and no longer updated;
// a checkpoint rebuilds the rigid model and continues bit-identically; fixed blocks and the
// Fixed model are refused by name. On the CHOLMOD path when linked (the large specimens' path,
// whose factor, analysis and pattern of closed pairs are kept between steps).
TEST(Biaxial, ParticlesMadeRigidMidRunKeepTheirStressAndCheckpoint) {
  BiaxialConfig c = short_config();
  c.loading_velocity_ratio = 0.9;  // velocities carried, so that zeroing the strain rates shows
  if (cholmod_available()) c.settings.linear_solver = LinearSolverKind::CholmodSupernodal;
  BiaxialTest t(c);
  t.consolidate();
  for (int k = 0; k < 5; ++k) {
    t.prescribe_shear_step();
    t.world().step();
  }
  const int n = t.particles();
  const std::vector<Vec3> stress = t.world().blocks().stress;
  bool straining = false;
  for (int i = 0; i < n; ++i) straining = straining || t.world().blocks().velocity[i].tail<3>().squaredNorm() > 0;
  EXPECT_TRUE(straining);  // deformable grains in dynamic mode carry strain rates
  const StepReport before = t.world().step();
  t.set_particle_model(BlockModel::Rigid);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(t.world().blocks().model[i], BlockModel::Rigid);
    EXPECT_EQ(t.world().blocks().free_dofs[i], 0b000111);
    EXPECT_EQ(t.world().blocks().velocity[i].tail<3>(), Vec3::Zero()) << "particle " << i;
  }
  const std::vector<Vec3> stress_at_switch = t.world().blocks().stress;
  t.prescribe_shear_step();
  const StepReport after = t.world().step();
  EXPECT_EQ(before.unknowns - after.unknowns, 3 * n);
  EXPECT_EQ(t.world().blocks().stress, stress_at_switch);  // a rigid block does not update it
  EXPECT_NE(stress_at_switch, stress);                     // (it moved while deformable)
  for (int i = 0; i < n; ++i) EXPECT_EQ(t.world().blocks().velocity[i].tail<3>(), Vec3::Zero());
  std::stringstream ck;
  t.save_checkpoint(ck);
  BiaxialTest back = BiaxialTest::load_checkpoint(ck);
  EXPECT_EQ(back.config().particle_model, BlockModel::Rigid);
  for (int k = 0; k < 5; ++k) {
    t.prescribe_shear_step();
    back.prescribe_shear_step();
    EXPECT_EQ(t.world().step().unknowns, back.world().step().unknowns);
  }
  EXPECT_EQ(t.world().state_hash(), back.world().state_hash());
  // Back to deformable: six unknowns again.
  t.set_particle_model(BlockModel::Deformable);
  t.prescribe_shear_step();
  EXPECT_EQ(t.world().step().unknowns, before.unknowns);
  auto message = [&](int block, BlockModel m) {
    try {
      t.world().set_block_model(block, m);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string fixed_plate = message(t.bottom_plate(), BlockModel::Rigid);
  EXPECT_NE(fixed_plate.find("block " + std::to_string(t.bottom_plate())), std::string::npos) << fixed_plate;
  EXPECT_NE(fixed_plate.find("fixed"), std::string::npos) << fixed_plate;
  EXPECT_NE(message(0, BlockModel::Fixed).find("block 0"), std::string::npos);
  EXPECT_THROW(t.world().set_block_model(n + 4, BlockModel::Rigid), std::out_of_range);
}

// The default test over its whole protocol (collapses of the lattice included): the
// consolidated specimen is the closed lattice that docs/specimen.md states (every lattice bond
// closed, no open contact, coordination 4.76 / 5.69 inside, box porosity 0.2045), and the side
// plates' servo holds sigma3 within 2 % at every shear step, 0.5 % in RMS (docs/biaxial_test.md).
TEST(Biaxial, DefaultProtocolHoldsSigma3OnTheClosedLattice) {
  BiaxialTest t{BiaxialConfig{}};
  t.consolidate();
  ASSERT_TRUE(t.consolidated_packing().has_value());
  const PackingState& p = *t.consolidated_packing();
  std::printf("[measured] consolidated: %d contacts, %d open, %d sliding, %d locked; coordination %.4f, interior %.4f; "
              "bonds %d / %d; box porosity %.5f, lattice %.5f\n",
              p.contacts, p.open, p.sliding, p.locked, p.coordination_all, p.coordination_interior, p.lattice_bonds_closed,
              p.lattice_bonds, p.box_porosity, p.lattice_porosity);
  EXPECT_EQ(p.lattice_bonds, 119);
  EXPECT_EQ(p.lattice_bonds_closed, 119);
  EXPECT_EQ(p.open, 0);
  EXPECT_NEAR(p.coordination_all, 238.0 / 50, 1e-12);      // 119 bonds, each counted at both grains
  EXPECT_NEAR(p.coordination_interior, 182.0 / 32, 1e-12);  // the most a 5/4 x 11 stack allows inside
  EXPECT_NEAR(p.box_porosity, 0.2045, 5e-4);
  EXPECT_NEAR(p.lattice_porosity, 0.1129, 5e-4);
  t.run_protocol();
  const BiaxialSummary s = summarize(t.history(), t.config().sigma3);
  std::printf("[measured] sigma3 over %ld shear steps: largest deviation %.3f %%, rms %.4f %%; %d collapses\n",
              s.steps, 100 * s.sigma3_largest_deviation, 100 * s.sigma3_rms_deviation, s.collapses);
  EXPECT_GE(t.history().back().eps1, 0.13);  // the whole protocol ran
  EXPECT_LT(s.sigma3_largest_deviation, 0.02);
  EXPECT_LT(s.sigma3_rms_deviation, 0.005);
  // The default run's final state, pinned (the README's and the results pages' default run): a
  // change of the physics, a default or the arithmetic's order changes it, and says so here.
  EXPECT_EQ(t.world().state_hash(), 0x9baaa3f45f2a52b0ULL);
}

// Light plates (plate_density): a side plate that moves delta in a static step carries
// 2 m delta / dt^2 on top of its servo force, so heavy plates let sigma3 drift while the
// specimen dilates; the default plates, a hundredth of the grains' density, hold it within 1 %.
TEST(Biaxial, LightPlatesHoldSigma3DuringLoading) {
  auto sigma3_range = [](double plate_density) {
    BiaxialConfig c;
    c.strain_per_step = 5e-5;
    c.protocol = {{ProtocolSegment::Kind::Load, 0.01}};
    c.plate_density = plate_density;
    BiaxialTest t(c);
    t.consolidate();
    t.run_protocol();
    double lo = 1e300, hi = -1e300;
    for (const BiaxialSample& s : t.history())
      if (s.segment >= 0) {
        lo = std::min(lo, s.sigma3);
        hi = std::max(hi, s.sigma3);
      }
    EXPECT_DOUBLE_EQ(t.world().scene().materials[1].density, plate_density > 0 ? plate_density : 2650.0);
    return std::make_pair(lo, hi);
  };
  EXPECT_EQ(BiaxialConfig{}.plate_density, 26.5);
  const auto [lo_light, hi_light] = sigma3_range(26.5);
  const auto [lo_heavy, hi_heavy] = sigma3_range(0);
  std::printf("[measured] sigma3 while loading to 1 %%: plates of 26.5 kg/m^3 %.1f-%.1f kPa, of the grains' 2650 %.1f-%.1f kPa\n",
              lo_light / 1e3, hi_light / 1e3, lo_heavy / 1e3, hi_heavy / 1e3);
  EXPECT_GT(lo_light, 198e3);
  EXPECT_LT(hi_light, 202e3);
  BiaxialConfig bad;
  bad.plate_density = -1;
  EXPECT_THROW(BiaxialTest{bad}, InputError);
}

TEST(Biaxial, LoadingRaisesQThenUnloadReloadReturnsToTheCurve) {
  BiaxialTest t(short_config());
  t.consolidate();
  t.run_protocol();
  std::vector<BiaxialSample> shear;
  for (const auto& s : t.history()) if (s.segment >= 0) shear.push_back(s);
  ASSERT_GT(shear.size(), 40u);
  // q rises at first: over the first 5 loading steps each sample is above the one before, and
  // the 10th is above every earlier one. Between them the 50 grains may rearrange, and q dip
  // for a step or two (steps 5 and 6 here, by 4 %).
  for (int k = 1; k < 5; ++k) EXPECT_GT(shear[k].q, shear[k - 1].q) << "loading step " << k;
  for (int k = 0; k < 9; ++k) EXPECT_GT(shear[9].q, shear[k].q) << "loading step " << k;
  EXPECT_GT(shear[0].q, 0);
  // The servo applies exactly sigma3 x current height to each side plate; the plates'
  // measured contact stress follows it, lagging by the static regulariser while they move.
  const Vec2 left = t.world().scene().point_loads[1].force, right = t.world().scene().point_loads[2].force;
  const double h_before_last = shear[shear.size() - 2].height;
  EXPECT_NEAR(left.x(), 200e3 * h_before_last, 1e-9 * 200e3 * h_before_last);
  EXPECT_NEAR(right.x(), -200e3 * h_before_last, 1e-9 * 200e3 * h_before_last);
  double mean = 0, worst = 0;
  for (const auto& s : shear) {
    mean += s.sigma3 / shear.size();
    worst = std::max(worst, std::abs(s.sigma3 / 200e3 - 1));
  }
  std::printf("[measured] sigma3 over the run: mean %.1f Pa, largest deviation %.2f %%\n", mean, 100 * worst);
  EXPECT_NEAR(mean, 200e3, 0.01 * 200e3);
  EXPECT_LT(worst, 0.05);  // a transient lag, not a drift
  // Unloading reached its target; reloading came back to the strain where unloading started
  // with q back at (at least 90 % of) the q it had there.
  double q_unload_start = 0, eps_unload_start = 0, q_return = -1, q_min = 1e300;
  for (size_t k = 1; k < shear.size(); ++k) {
    if (shear[k].segment == 1 && shear[k - 1].segment == 0) {
      q_unload_start = shear[k - 1].q;
      eps_unload_start = shear[k - 1].eps1;
    }
    if (shear[k].segment == 1) q_min = std::min(q_min, shear[k].q);
    if (shear[k].segment == 2 && q_return < 0 && shear[k].eps1 >= eps_unload_start) q_return = shear[k].q;
  }
  std::printf("[measured] loop: q at unload start %.1f kPa (eps1 %.4f %%), lowest %.1f kPa, back at that strain %.1f kPa\n",
              q_unload_start / 1e3, 100 * eps_unload_start, q_min / 1e3, q_return / 1e3);
  EXPECT_LE(q_min, 20e3);
  ASSERT_GT(q_return, 0);
  EXPECT_GT(q_return, 0.9 * q_unload_start);
  EXPECT_GE(shear.back().eps1, 0.004);
}

TEST(RandomSpecimen, NoOverlapDeterministicAndInTheBox) {
  RandomSpecimenSpec r;
  r.count = 150;
  r.width = 0.1;
  r.d_min = 0.004;
  r.d_max = 0.01;
  r.seed = 3;
  const Specimen a = random_specimen(r), b = random_specimen(r);
  ASSERT_EQ(a.count(), 150);
  ASSERT_EQ(b.count(), 150);
  for (int i = 0; i < a.count(); ++i) ASSERT_EQ(a.particles[i], b.particles[i]) << "particle " << i;  // same seed, same bits
  r.seed = 4;
  EXPECT_NE(random_specimen(r).particles[0], a.particles[0]);
  // circumscribed circles never overlap, so the polygons cannot; all inside the box
  std::vector<Vec2> c;
  std::vector<double> rad;
  for (const auto& p : a.particles) {
    Vec2 m = Vec2::Zero();
    for (const Vec2& v : p) m += v / static_cast<double>(p.size());
    c.push_back(m);
    rad.push_back((p[0] - m).norm());
    for (const Vec2& v : p) {
      EXPECT_GE(v.x(), -1e-12);
      EXPECT_LE(v.x(), a.width + 1e-12);
      EXPECT_GE(v.y(), -1e-12);
      EXPECT_LE(v.y(), a.height + 1e-12);
    }
  }
  double dmin = 1, dmax = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    dmin = std::min(dmin, 2 * rad[i]);
    dmax = std::max(dmax, 2 * rad[i]);
    for (size_t j = i + 1; j < c.size(); ++j) EXPECT_GE((c[i] - c[j]).norm(), rad[i] + rad[j] - 1e-12) << i << " " << j;
  }
  EXPECT_GE(dmin, 0.004 - 1e-12);
  EXPECT_LE(dmax, 0.01 + 1e-12);
  r.loose_coverage = 0.6;
  EXPECT_THROW(random_specimen(r), InputError);
}

TEST(RandomSpecimen, CompactionReachesTargetPorosityThenConsolidates) {
  RandomSpecimenSpec r;
  r.count = 60;
  r.width = 0.06;
  r.d_min = 0.006;
  r.d_max = 0.012;
  const Specimen loose = random_specimen(r);
  BiaxialConfig c;
  c.consolidation_max_steps = 3000;
  const CompactionResult res = compact_specimen(loose, c, 0.24);
  std::printf("[measured] compaction: %d steps, porosity %.4f, box %.4f x %.4f m\n", res.steps, res.porosity,
              res.specimen.width, res.specimen.height);
  EXPECT_TRUE(res.reached_target);
  EXPECT_EQ(res.stop_reason, "target porosity");
  // Equal cells: their mean porosity is the box's, of the grains' present (compressed) area;
  // the history's box porosity takes their undeformed area, 1.8e-4 less here.
  ASSERT_GE(res.cells.nx * res.cells.ny, 1);
  double mean = 0, solid = 0;
  for (double p : res.cells.porosity) mean += p / static_cast<double>(res.cells.porosity.size());
  for (const std::vector<Vec2>& p : res.specimen.particles) solid += signed_area(p);
  std::printf("[measured] cells %d x %d, porosity %.3f-%.3f, mean %.6f\n", res.cells.nx, res.cells.ny, res.cells.min(),
              res.cells.max(), mean);
  EXPECT_NEAR(mean, 1 - solid / (res.specimen.width * res.specimen.height), 1e-12);
  EXPECT_NEAR(mean, res.porosity, 1e-3);
  EXPECT_LE(res.porosity, 0.24);
  EXPECT_GT(res.porosity, 0.05);
  c.specimen = res.specimen;
  BiaxialTest t(c);
  t.consolidate();
  const BiaxialSample& s = t.history().back();
  EXPECT_NEAR(s.sigma1, 200e3, 2e3);
  EXPECT_NEAR(s.sigma3, 200e3, 2e3);
  for (const Contact& ct : t.world().contacts()) EXPECT_LT(-ct.gap, t.world().penetration_limit());
}

// 20 grains of d = 6-12 mm in a 40 mm wide loose box: the small specimen of the compaction tests.
static RandomSpecimenSpec twenty_grains() {
  RandomSpecimenSpec r;
  r.count = 20;
  r.width = 0.04;
  r.d_min = 0.006;
  r.d_max = 0.012;
  return r;
}

// cell_porosity: a unit square filling the left cell of a 2 x 1 box leaves that cell solid and
// the right one empty; a centroid on the far edge counts in the last cell; bad input is named.
TEST(RandomSpecimen, CellPorosityCountsEachParticleInItsCentroidsCell) {
  Specimen s;
  s.width = 2;
  s.height = 1;
  s.particles.push_back(regular_polygon(4, std::sqrt(0.5), Vec2(0.5, 0.5), kPi / 4));
  CellPorosity c = cell_porosity(s, 1.0);
  ASSERT_EQ(c.nx, 2);
  ASSERT_EQ(c.ny, 1);
  EXPECT_NEAR(c.porosity[0], 0, 1e-12);
  EXPECT_EQ(c.porosity[1], 1);
  EXPECT_EQ(c.max(), 1);
  s.particles.push_back(regular_polygon(4, 0.1, Vec2(2.0, 1.0), 0));  // centroid on the far corner
  c = cell_porosity(s, 1.0);
  EXPECT_NEAR(c.porosity[1], 1 - 0.02, 1e-12);
  EXPECT_EQ(cell_porosity(s, 10.0).nx, 1);  // at least one cell
  EXPECT_THROW(cell_porosity(s, 0.0), InputError);
  s.particles.push_back(regular_polygon(4, 0.1, Vec2(2.5, 0.5), 0));
  try {
    cell_porosity(s, 1.0);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 2's centroid"), std::string::npos) << e.what();
  }
}

// A compaction whose very first step fails has no state to return: the SolverError reaches
// the caller (before, history().back() read an empty history). Here a pseudo time step of 10 s
// leaves the static regulariser 2M/dt^2 too weak to hold a free grain: the first solve stops
// on a singular system.
TEST(RandomSpecimen, CompactionPassesOnAFirstStepFailure) {
  const RandomSpecimenSpec r = twenty_grains();
  BiaxialConfig c;
  c.settings.adapt_time_step = false;
  c.settings.time_step = c.settings.max_time_step = 1.0;  // x10 in compact_specimen
  try {
    compact_specimen(random_specimen(r), c, 0.2);
    ADD_FAILURE() << "no SolverError";
  } catch (const SolverError& e) {
    std::printf("[measured] %s\n", e.what());
    EXPECT_EQ(e.step(), 0);
  }
}

// A compaction that fails mid-way (not at its step limit) is an error of the compaction, not a
// specimen: before, the SolverError was taken for the step limit and the state it left (grains
// of d = 1.5-2.5 mm overlapping by up to 4 % of d) went to the test, whose first step diverged.
// Here the smallest time step is held at 2e-4 s (the pseudo dt is 1e-2 s), which these small
// grains cannot take some 100 steps in.
TEST(RandomSpecimen, CompactionThatFailsMidwayIsTheCompactionsError) {
  RandomSpecimenSpec r;
  r.count = 40;
  r.width = 0.1 * std::sqrt(40.0 / 5500.0);
  r.d_min = 0.0015;
  r.d_max = 0.0025;
  BiaxialConfig c;
  c.settings.min_time_step = 2e-4;
  c.consolidation_max_steps = 300;
  try {
    compact_specimen(random_specimen(r), c, 0.2);
    ADD_FAILURE() << "no SolverError";
  } catch (const SolverError& e) {
    std::printf("[measured] %s\n", e.what());
    const std::string what = e.what();
    EXPECT_NE(what.find("compact_specimen: the compaction failed after"), std::string::npos);
    EXPECT_NE(what.find("of at most 300 steps"), std::string::npos);
    EXPECT_NE(what.find("the time step is at its floor, dt = "), std::string::npos);  // and what to change
    EXPECT_NE(what.find("a smaller Settings::min_time_step lets it cut further"), std::string::npos);
    EXPECT_GT(e.step(), 0);
    EXPECT_LT(e.step(), 300);
  }
}

// The step limit is the one SolverError a compaction ends on normally: frictionless grains may
// jostle for ever, and the state there is the densest this preparation gives.
TEST(RandomSpecimen, CompactionStopsAtItsStepLimitAndSaysSo) {
  BiaxialConfig c;
  c.consolidation_max_steps = 5;
  const CompactionResult res = compact_specimen(random_specimen(twenty_grains()), c, 0.2);
  EXPECT_EQ(res.steps, 5);
  EXPECT_EQ(res.stop_reason, "step limit");
  EXPECT_FALSE(res.reached_target);
  EXPECT_EQ(res.specimen.count(), 20);
}

// Compacted to equilibrium (target porosity 0), frictionless grains jostle on at their jammed
// density and never meet the strict equilibrium test: the compaction ends at the first step where
// the box porosity fell by less than kCompactionPlateauPorosity over kCompactionPlateauSteps steps.
TEST(RandomSpecimen, CompactionToEquilibriumEndsWhenThePorosityStopsFalling) {
  RandomSpecimenSpec fifty = twenty_grains();  // (twenty grains meet the strict test, at step 199)
  fifty.count = 50;
  fifty.width = 0.06;
  BiaxialConfig c;
  c.consolidation_max_steps = 3000;
  std::vector<double> porosity;
  const CompactionResult res = compact_specimen(random_specimen(fifty), c, 0, 0,
                                                [&](const BiaxialSample& s) { porosity.push_back(s.porosity); });
  std::printf("[measured] plateau after %d steps at porosity %.4f\n", res.steps, res.porosity);
  EXPECT_EQ(res.stop_reason, "porosity plateau");
  EXPECT_FALSE(res.reached_target);
  ASSERT_EQ(static_cast<int>(porosity.size()), res.steps);
  ASSERT_GT(res.steps, kCompactionPlateauSteps);
  EXPECT_LT(res.steps, c.consolidation_max_steps);
  EXPECT_EQ(res.porosity, porosity.back());
  const int w = kCompactionPlateauSteps;
  for (int k = w; k < res.steps; ++k) {
    const bool flat = porosity[k - w] - porosity[k] < kCompactionPlateauPorosity;
    EXPECT_EQ(flat, k == res.steps - 1) << "step " << k + 1;
  }
  // Without the plateau stop the same compaction runs on to its step limit.
  c.consolidation_max_steps = res.steps + 50;
  const CompactionResult longer = compact_specimen(random_specimen(fifty), c, 0, 0, {}, 0);
  EXPECT_EQ(longer.stop_reason, "step limit");
  EXPECT_EQ(longer.steps, res.steps + 50);
  EXPECT_THROW(compact_specimen(random_specimen(fifty), c, 0, 0, {}, -1), InputError);
}

// The first consolidation step of a freshly compacted random specimen sets friction and the
// 200 kPa servo on at once, and a wave of state changes runs through it. At the smallest time
// step the open-close loop goes on while it is still settling instead of stopping at
// open_close_limit (World::step); stopped there, such a step fails with a SolverError
// (open-close not settled in 8 iterations at dt = 1e-5 s). Of these 16 specimens, seed 14's
// first step needs the longer loop.
TEST(RandomSpecimen, FirstConsolidationStepSettlesAtTheSmallestTimeStep) {
  int extended = 0;
  for (unsigned seed = 1; seed <= 16; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomSpecimenSpec r;
    r.count = 40;
    r.seed = seed;
    r.d_min = 0.006;
    r.d_max = 0.012;
    BiaxialConfig c;
    r.order = c.layout.order;
    const CompactionResult res = compact_specimen(random_specimen(r), c, 0.24);
    ASSERT_TRUE(res.reached_target);
    c.specimen = res.specimen;
    BiaxialTest t(c);
    ASSERT_TRUE(t.world().settings().fail_on_unconverged);  // an unsettled step would throw
    ASSERT_NO_THROW(t.consolidate());
    const BiaxialSample& first = t.history().front();
    EXPECT_TRUE(first.converged);
    if (first.open_close_iterations > t.world().settings().open_close_limit) ++extended;
    std::printf("[measured] seed %u: first step %d open-close iterations in the last of %d attempts; consolidated in %zu steps\n",
                seed, first.open_close_iterations, first.attempts, t.history().size());
  }
  EXPECT_GT(extended, 0);  // the longer loop at the smallest step ran
}
