// SPDX-License-Identifier: MIT
// Every setting is bounded (issue 25): one table (dda/settings_table.h) gives each setting's
// unit, range and default; the scene reader, World and the random specimen refuse a value
// outside it with an InputError naming the setting.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "dda/dda.h"
#include "dda/scene_io.h"
#include "dda/biaxial_settings.h"
#include "dda/settings_table.h"
#include "solver/linear_solve.h"
#include "dda/specimen.h"

using namespace dda;

namespace {
Scene two_blocks() {
  Scene s;
  BlockSpec base{{{-2, -1}, {2, -1}, {2, 0}, {-2, 0}}};
  base.model = BlockModel::Fixed;
  s.add_block(base);
  s.add_block(BlockSpec{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
  s.settings.gravity = Vec2(0, -9.81);
  return s;
}
std::string refusal(const Scene& s) {
  try {
    World w(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
std::string specimen_refusal(const RandomSpecimenSpec& r) {
  try {
    random_specimen(r);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SettingsTable, EverySettingIsInTheTableWithItsDefaultInRange) {
  std::set<std::string> names;
  SettingsTable all = settings_table();
  all.insert(all.end(), biaxial_settings_table().begin(), biaxial_settings_table().end());
  for (const SettingInfo& i : all) {
    EXPECT_TRUE(names.insert(i.group + "." + i.name).second) << i.name;
    EXPECT_FALSE(i.unit.empty()) << i.name;
    EXPECT_FALSE(i.doc.empty()) << i.name;
    if (i.type == SettingType::Real || i.type == SettingType::Integer) {
      EXPECT_TRUE(std::isfinite(i.min) && std::isfinite(i.max)) << i.name;
      EXPECT_TRUE(in_range(i, i.default_value)) << i.name << " default " << i.default_value;
    }
  }
  // The scene file writes exactly the table's settings (and nothing else).
  const std::string text = scene_to_json(two_blocks());
  for (const SettingInfo& i : settings_table())
    if (i.group == "settings") EXPECT_NE(text.find("\"" + i.name + "\""), std::string::npos) << i.name;
  EXPECT_NO_THROW(validate_settings(Settings{}));
  EXPECT_NO_THROW(validate_random_specimen(RandomSpecimenSpec{}));
}

// penetration_target 1e300 ran and accepted 2 m penetrations of 1 m blocks.
TEST(SettingsTable, PenetrationTargetIsBounded) {
  Scene s = two_blocks();
  s.settings.penetration_target = 1e300;
  const std::string msg = refusal(s);
  EXPECT_NE(msg.find("settings.penetration_target"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(0, 0.01]"), std::string::npos) << msg;
  const std::string text = R"({"format": "libdda-scene", "version": 1, "blocks": [],
                              "settings": {"penetration_target": 1e300}})";
  EXPECT_THROW(scene_from_json(text), InputError);
}

// A max_penalty_growth of 0 made the penalty zero after the first step.
TEST(SettingsTable, PenaltyGrowthOfZeroIsRefused) {
  Scene s = two_blocks();
  s.settings.max_penalty_growth = 0;
  EXPECT_NE(refusal(s).find("settings.max_penalty_growth"), std::string::npos) << refusal(s);
  s.settings.max_penalty_growth = 10;
  s.settings.min_penalty_factor = 0;
  EXPECT_NE(refusal(s).find("settings.min_penalty_factor"), std::string::npos) << refusal(s);
}

TEST(SettingsTable, NonFiniteAndHugeValuesAreRefusedEverywhere) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const SettingInfo& i : settings_table()) {
    if (i.group != "settings" || !(i.real || i.integer)) continue;
    for (double bad : {inf, -inf, std::nan(""), 1e300, -1e300}) {
      if (i.integer && !std::isfinite(bad)) continue;  // an int cannot hold them
      Scene s = two_blocks();
      if (i.real) s.settings.*i.real = bad;
      else s.settings.*i.integer = bad > 0 ? std::numeric_limits<int>::max() : std::numeric_limits<int>::min();
      EXPECT_NE(refusal(s).find("settings." + i.name), std::string::npos) << i.name << " = " << bad;
    }
  }
}

// --random-width 1e300 (and inf, 1e11) segfaulted biaxial_sand: width / d_max overflowed the
// int grid size.
TEST(SettingsTable, RandomSpecimenWidthIsBoundedAndTheGridNeverOverflows) {
  for (double w : {1e300, std::numeric_limits<double>::infinity(), 1e11, -1.0}) {
    RandomSpecimenSpec r;
    r.count = 20;
    r.width = w;
    EXPECT_NE(specimen_refusal(r).find("random_specimen.width"), std::string::npos) << w;
  }
  // The widest box in range with few grains: lower than a grain, refused (it indexed the grid
  // out of bounds); a wide flat box of many small grains builds with a grid bounded by the count.
  RandomSpecimenSpec r;
  r.count = 5;
  r.width = 1000;
  r.d_min = r.d_max = 1e-3;
  EXPECT_NE(specimen_refusal(r).find("high"), std::string::npos) << specimen_refusal(r);
  r.count = 2000;
  r.width = 0.5;
  r.d_min = r.d_max = 2e-4;
  r.loose_coverage = 0.1;
  r.order = 5;
  const Specimen s = random_specimen(r);
  EXPECT_EQ(s.count(), 2000);
}

// The solver's diagnosis switches are settings (Settings::diagnostics), never the environment:
// a scene file holds them only when one differs from its default, reads them back, refuses a
// bad one by name, and the World hands them to its solver.
TEST(SettingsTable, DiagnosticsAreSettingsOfTheSceneAndTheSolver) {
  Scene s = two_blocks();
  EXPECT_EQ(scene_to_json(s).find("diagnostics"), std::string::npos);  // defaults: not written
  s.settings.diagnostics.fill_ordering = FillOrdering::BlockAmd;
  s.settings.diagnostics.update_max_rank = 12;
  s.settings.diagnostics.analysis_ahead = false;
  s.settings.diagnostics.trace_solver = true;
  s.settings.diagnostics.factor_blas_threads = 2;
  const Scene back = scene_from_json(scene_to_json(s));
  EXPECT_TRUE(back.settings.diagnostics == s.settings.diagnostics);
  EXPECT_EQ(back.settings.diagnostics.fill_ordering, FillOrdering::BlockAmd);
  s.settings.diagnostics.trace_solver = false;
  World w(s);
  EXPECT_TRUE(w.solver_state().diagnostics == s.settings.diagnostics);
  EXPECT_EQ(w.solver_state().supernodal_switch, kSupernodalSwitch);
  s.settings.diagnostics.supernodal_switch = 7;
  EXPECT_EQ(World(s).solver_state().supernodal_switch, 7);
  // Between steps (World::set_diagnostics): the solver takes them; a bad one is refused and
  // nothing changes.
  SolverDiagnostics d;
  d.own_supernodal_factorization = false;
  w.set_diagnostics(d);
  EXPECT_TRUE(w.solver_state().diagnostics == d);
  EXPECT_TRUE(w.settings().diagnostics == d);
  SolverDiagnostics bad = d;
  bad.factor_blas_threads = kMaxThreads + 1;
  EXPECT_THROW(w.set_diagnostics(bad), InputError);
  EXPECT_TRUE(w.solver_state().diagnostics == d);
  EXPECT_TRUE(w.settings().diagnostics == d);

  auto read_error = [](const std::string& diagnostics) {
    try {
      scene_from_json(R"({"format": "libdda-scene", "version": 1, "blocks": [], "settings": {"diagnostics": )" +
                      diagnostics + "}}");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(read_error(R"({"fill_ordering": "colamd"})").find("settings.diagnostics.fill_ordering"), std::string::npos);
  EXPECT_NE(read_error(R"({"update_max_rank": -1})").find("settings.diagnostics.update_max_rank"), std::string::npos);
  EXPECT_NE(read_error(R"({"factor_blas_threads": 65})").find("settings.diagnostics.factor_blas_threads"), std::string::npos);
  EXPECT_NE(read_error(R"({"supernodal_switch": 1e300})").find("settings.diagnostics.supernodal_switch"), std::string::npos);
  EXPECT_NE(read_error(R"({"trace": true})").find("no such field"), std::string::npos);
  s.settings.diagnostics.supernodal_switch = -1;
  EXPECT_NE(refusal(s).find("diagnostics.supernodal_switch"), std::string::npos) << refusal(s);
}

// The table is the diagnostics' one description: each numeric entry, moved off its default
// through the table alone, is written to the scene file under its name and read back.
TEST(SettingsTable, EveryDiagnosticsEntryRoundTripsThroughTheSceneFile) {
  int entries = 0;
  for (const SettingInfo& i : settings_table()) {
    if (i.group != "diagnostics" || i.type == SettingType::Choice) continue;
    ++entries;
    Scene s;
    const double other = i.type == SettingType::Boolean ? 1 - i.default_value : i.default_value + 3;
    set_setting_number(i, s.settings, other);
    ASSERT_EQ(setting_number(i, s.settings).value(), other) << i.name;
    const std::string text = scene_to_json(s);
    EXPECT_NE(text.find("\"" + i.name + "\""), std::string::npos) << i.name;
    EXPECT_EQ(setting_number(i, scene_from_json(text).settings).value(), other) << i.name;
  }
  EXPECT_EQ(entries, 9);
}
