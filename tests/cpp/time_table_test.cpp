// SPDX-License-Identifier: MIT
// Scheduled loads and motions (TimeTable in dda/scene.h): the table's value and step mean, a
// block pushed by a ramped point load against Shi's scheme's own recurrence and the analytic
// F0 t^3 / (6 m T), a ramped prescribed motion moving exactly its integral, the scene file
// round trip, and bad tables refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "dda/dda.h"
#include "dda/scene_io.h"

using namespace dda;

namespace {
Scene free_square(BlockModel model) {
  Scene s;
  s.materials.push_back(Material{});
  BlockSpec b{{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}};
  b.model = model;
  s.blocks.push_back(b);
  s.settings.mode = AnalysisMode::Dynamic;
  s.settings.gravity = Vec2::Zero();
  s.settings.adapt_time_step = false;
  return s;
}
}  // namespace

TEST(TimeTable, ValueAndStepMeanOfThePieces) {
  const TimeTable ramp{{1.0, 3.0, 4.0}, {0.0, 1.0, -1.0}};
  EXPECT_EQ(ramp.at(0.5), 0.0);   // the first factor before the first time
  EXPECT_EQ(ramp.at(2.0), 0.5);
  EXPECT_EQ(ramp.at(3.5), 0.0);
  EXPECT_EQ(ramp.at(9.0), -1.0);  // the last after the last time
  EXPECT_EQ(TimeTable{}.at(5.0), 1.0);
  EXPECT_DOUBLE_EQ(ramp.mean(1.0, 3.0), 0.5);
  EXPECT_DOUBLE_EQ(ramp.mean(0.0, 2.0), 0.125);  // 1 s at 0, then 0 to 0.5 over 1 s
  EXPECT_DOUBLE_EQ(ramp.mean(2.5, 3.5), 0.5 * (0.5 * (0.75 + 1.0)) + 0.5 * (0.5 * (1.0 + 0.0)));
  EXPECT_DOUBLE_EQ(ramp.mean(5.0, 6.0), -1.0);
  EXPECT_EQ(time_table_problem(ramp), "");
  EXPECT_NE(time_table_problem(TimeTable{{0.0, 0.0}, {1.0, 2.0}}).find("point 1: time 0.000000 s does not follow"),
            std::string::npos);
  EXPECT_NE(time_table_problem(TimeTable{{0.0}, {1.0, 2.0}}).find("1 times but 2 factors"), std::string::npos);
  EXPECT_NE(time_table_problem(TimeTable{{0.0, NAN}, {1.0, 2.0}}).find("point 1 is not finite"), std::string::npos);
}

// A free rigid unit square (m = rho = 2650 kg/m) pushed at its centroid by F(t) = F0 t / T:
// x(t) = F0 t^3 / (6 m T). Shi's scheme (d = v dt + a dt^2 / 2 with the end-of-step load, v
// updated to 2 d / dt - v) is followed to rounding; it tends to the analytic answer as dt^1.
TEST(TimeTable, ARampedPointLoadPushesAsTheSchemeAndTheAnalyticAnswer) {
  const double F0 = 2650.0, T = 1.0, m = 2650.0;
  double errors[2];
  for (int k = 0; k < 2; ++k) {
    const double dt = k == 0 ? 1e-2 : 5e-3;
    Scene s = free_square(BlockModel::Rigid);
    s.settings.time_step = s.settings.max_time_step = dt;
    s.point_loads.push_back(PointLoad{0, Vec2(0.5, 0.5), Vec2(F0, 0), TimeTable{{0.0, T}, {0.0, 1.0}}});
    World w(s);
    double x = 0, v = 0;
    const int steps = static_cast<int>(std::lround(T / dt));
    for (int n = 1; n <= steps; ++n) {
      w.step();
      const double a = F0 * (n * dt / T) / m;  // the load at the step's end
      const double d = v * dt + 0.5 * a * dt * dt;
      x += d;
      v = 2 * d / dt - v;
    }
    const double got = w.blocks().centroid[0].x() - 0.5;
    EXPECT_NEAR(got, x, 1e-12 * x) << "dt " << dt;
    const double exact = F0 * T * T * T / (6 * m * T);
    errors[k] = got / exact - 1;
    std::printf("[measured] ramped load, dt %.0e: x(1 s) = %.9f m, analytic %.9f m, relative error %+.3e\n", dt, got,
                exact, errors[k]);
  }
  EXPECT_NEAR(errors[0] / errors[1], 2.0, 0.05);  // first order in dt
}

// A prescribed u0 rate of 1 m/s ramped in over 1 s moves the block by t^2 / 2 then t - 1/2:
// each step moves the rate's mean over the step, so the distance is exact for linear pieces.
TEST(TimeTable, ARampedPrescribedMotionMovesItsIntegral) {
  Scene s = free_square(BlockModel::Rigid);
  s.settings.time_step = s.settings.max_time_step = 0.03;
  s.blocks[0].prescribed_dofs = 0b111;  // u0, v0, r0
  s.blocks[0].prescribed_rate[0] = 1.0;
  s.blocks[0].rate_schedule = TimeTable{{0.0, 1.0}, {0.0, 1.0}};
  World w(s);
  for (int n = 0; n < 50; ++n) w.step();  // to t = 1.5 s
  const double t = w.time();
  EXPECT_NEAR(w.blocks().centroid[0].x() - 0.5, t - 0.5, 1e-12);
  EXPECT_NEAR(t, 1.5, 1e-12);
}

TEST(TimeTable, SceneFilesCarrySchedulesAndRefuseBadOnes) {
  Scene s = free_square(BlockModel::Rigid);
  s.point_loads.push_back(PointLoad{0, Vec2(0.5, 0.5), Vec2(1, 0), TimeTable{{0.0, 2.0}, {0.0, 1.0}}});
  s.anchored_points.push_back(AnchoredPoint{0, Vec2(0, 0), Vec2(0, 0.1), TimeTable{{1.0}, {3.0}}});
  s.blocks[0].rate_schedule = TimeTable{{0.0, 0.5, 1.0}, {1.0, 0.0, 1.0}};
  const std::string text = scene_to_json(s);
  const Scene back = scene_from_json(text);
  EXPECT_EQ(back.point_loads[0].schedule.time, (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(back.anchored_points[0].schedule.factor, (std::vector<double>{3.0}));
  EXPECT_EQ(back.blocks[0].rate_schedule.factor, (std::vector<double>{1.0, 0.0, 1.0}));
  EXPECT_EQ(scene_to_json(back), text);
  // A scene without schedules writes none (its files and checkpoints are as before).
  EXPECT_EQ(scene_to_json(free_square(BlockModel::Rigid)).find("schedule"), std::string::npos);
  auto refused = [&](const char* schedule, const std::string& words) {
    nlohmann::json j = nlohmann::json::parse(text);
    j["point_loads"][0]["schedule"] = nlohmann::json::parse(schedule);
    try {
      scene_from_json(j.dump());
      ADD_FAILURE() << "accepted " << schedule;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused("[[0, 0], [0, 1]]", "point_loads[0].schedule[1] = [0, 1]: expected a time after the previous point's");
  refused("[]", "point_loads[0].schedule = []: expected an array of [time (s), factor] pairs");
  refused("[[0, \"x\"]]", "point_loads[0].schedule[0][1]");
  refused("[[0, 1, 2]]", "point_loads[0].schedule[0] = [0, 1, 2]: expected an array of 2 numbers");
  // Tables built through the API are checked by the World.
  Scene api = free_square(BlockModel::Rigid);
  api.point_loads.push_back(PointLoad{0, Vec2(0.5, 0.5), Vec2(1, 0), TimeTable{{1.0, 0.5}, {0.0, 1.0}}});
  try {
    World w(api);
    ADD_FAILURE() << "a decreasing schedule was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point load 0 schedule point 1"), std::string::npos) << e.what();
  }
}
