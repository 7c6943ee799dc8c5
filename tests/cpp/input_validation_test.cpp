// SPDX-License-Identifier: MIT
// Bad input is refused at the boundary with a message that names the culprit (issue 7).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dda/dda.h"
#include "dda/scene_io.h"
#include "dda/verification_scenes.h"

using namespace dda;

namespace {
// The InputError message of building a World from `scene`, or "" if it was accepted.
std::string refusal(const Scene& scene) {
  try {
    World w(scene);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
Scene one_block(std::vector<Vec2> v) {
  Scene s;
  BlockSpec base{{{-5, -1}, {5, -1}, {5, -0.5}, {-5, -0.5}}};
  base.model = BlockModel::Fixed;
  s.add_block(base);
  s.add_block(BlockSpec{std::move(v)});
  return s;
}
void expect_mentions(const std::string& msg, std::initializer_list<const char*> words) {
  ASSERT_FALSE(msg.empty()) << "accepted";
  for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
}
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST(InputValidation, PolygonsAreChecked) {
  expect_mentions(refusal(one_block({{0, 0}, {1, 1}, {1, 0}, {0, 1}})), {"block 1", "self-intersecting"});
  expect_mentions(refusal(one_block({{0, 0}, {0, 1}, {1, 1}, {1, 0}})), {"block 1", "clockwise", "refused"} );
  expect_mentions(refusal(one_block({{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}})), {"block 1", "coincide"});
  expect_mentions(refusal(one_block({{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}})), {"block 1", "vertex 1", "collinear"});
  expect_mentions(refusal(one_block({{0, 0}, {1, 0}, {2, 0}})), {"block 1", "collinear"});  // zero area
  expect_mentions(refusal(one_block({{0, 0}, {1, 0}})), {"block 1", "at least 3"});
  expect_mentions(refusal(one_block({{0, 0}, {1, kNaN}, {1, 1}})), {"block 1", "vertex 1", "not finite"});
  expect_mentions(refusal(one_block({{0, 0}, {INFINITY, 0}, {1, 1}})), {"block 1", "not finite"});
}

TEST(InputValidation, OverlappingBlocksNamePairAndDepth) {
  Scene s;
  s.add_block(BlockSpec{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
  s.add_block(BlockSpec{{{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}}});
  expect_mentions(refusal(s), {"blocks 0 and 1 overlap", "0.5 m inside"});
  // touching (shared face) is not an overlap
  Scene t;
  t.add_block(BlockSpec{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
  t.add_block(BlockSpec{{{0, 1}, {1, 1}, {1, 2}, {0, 2}}});
  EXPECT_EQ(refusal(t), "");
}

// Overlaps no vertex of either block reveals: the blocks' true intersection is checked. Two
// crossing bars (no vertex inside the other), two identical blocks and two squares overlapping
// by half (vertices on the other's boundary) are refused, naming both blocks and the overlap
// area; blocks touching along a face, at a corner, or 1e-12 m into each other are accepted.
TEST(InputValidation, OverlapsWithoutAVertexInsideAreRefused) {
  auto two = [](std::vector<Vec2> a, std::vector<Vec2> b) {
    Scene s;
    s.add_block(BlockSpec{std::move(a)});
    s.add_block(BlockSpec{std::move(b)});
    return s;
  };
  const std::vector<Vec2> square = rectangle(0, 0, 1, 1);
  expect_mentions(refusal(two(rectangle(-1, -0.05, 1, 0.05), rectangle(-0.05, -1, 0.05, 1))),
                  {"blocks 0 and 1 overlap", "0.01 m^2"});
  expect_mentions(refusal(two(square, square)), {"blocks 0 and 1 overlap", "area 1 m^2"});
  expect_mentions(refusal(two(square, rectangle(0.5, 0, 1.5, 1))), {"blocks 0 and 1 overlap", "area 0.5 m^2"});
  // A concave block (a U) around a bar through its notch: no vertex inside, still an overlap.
  expect_mentions(refusal(two({{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}},
                              rectangle(-1, 1.5, 4, 1.8))),
                  {"blocks 0 and 1 overlap"});
  // Touching: along a face, corner to corner, and a bar in the U's notch touching its walls.
  EXPECT_EQ(refusal(two(square, rectangle(1, 0, 2, 1))), "");
  EXPECT_EQ(refusal(two(square, rectangle(1, 1, 2, 2))), "");
  EXPECT_EQ(refusal(two({{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, rectangle(1, 1, 2, 3))), "");
  // Within the accepted penetration: a contact the penalty can carry.
  EXPECT_EQ(refusal(two(square, rectangle(0, 1 - 1e-12, 1, 2))), "");
  // Blocks resting on a plane rotated by 35 deg, their vertices on its edge up to rounding:
  // touching, not overlapping (Boost.Geometry's overlay read the whole block, 1 m^2, as common).
  const double c = std::cos(35 * kPi / 180), sn = std::sin(35 * kPi / 180);
  auto turn = [&](std::vector<Vec2> v) {
    for (Vec2& x : v) x = Vec2(c * x.x() + sn * x.y(), -sn * x.x() + c * x.y());
    return v;
  };
  for (double x0 : {0.0, 1.0, 2.0, 3.7})
    EXPECT_EQ(refusal(two(turn(rectangle(-1, -1, 6, 0)), turn(rectangle(x0, 0, x0 + 1, 1)))), "") << "x0 " << x0;
  expect_mentions(refusal(two(turn(rectangle(-1, -1, 6, 0)), turn(rectangle(1, -0.5, 2, 0.5)))),
                  {"blocks 0 and 1 overlap", "area 0.5 m^2"});
  // Pairs that never interact (two fixed blocks) are not checked.
  Scene fixed = two(square, square);
  fixed.blocks[0].model = fixed.blocks[1].model = BlockModel::Fixed;
  EXPECT_EQ(refusal(fixed), "");
}

TEST(InputValidation, MaterialsJointsAndSettings) {
  Scene s = scenes::stack(2);
  s.materials[0].youngs_modulus = 0;
  expect_mentions(refusal(s), {"material 0", "youngs_modulus", "positive"});
  s = scenes::stack(2);
  s.materials[0].youngs_modulus = -1e9;
  expect_mentions(refusal(s), {"youngs_modulus"});
  for (double nu : {0.5, -1.0, 0.7, kNaN}) {
    s = scenes::stack(2);
    s.materials[0].poisson_ratio = nu;
    expect_mentions(refusal(s), {"material 0", "poisson_ratio", "(-1, 0.5)"});
  }
  s = scenes::stack(2);
  s.materials[0].density = 0;
  expect_mentions(refusal(s), {"density"});
  for (double phi : {-1.0, 90.0, 120.0, kNaN}) {
    s = scenes::stack(2);
    s.default_joint.friction_deg = phi;
    expect_mentions(refusal(s), {"default_joint", "friction_deg", "[0, 90)"});
  }
  s = scenes::stack(2);
  s.settings.gravity = Vec2(0, kNaN);
  expect_mentions(refusal(s), {"gravity", "finite"});
  s = scenes::stack(2);
  s.settings.time_step = -1;
  expect_mentions(refusal(s), {"settings.time_step"});
  for (double beta : {-0.1, 1.5, kNaN}) {
    s = scenes::stack(2);
    s.settings.velocity_ratio = beta;
    expect_mentions(refusal(s), {"settings.velocity_ratio", "[0, 1]"});
  }
  s = scenes::stack(2);
  s.blocks[1].material = 7;
  expect_mentions(refusal(s), {"block 1", "material 7"});
  s = scenes::compressed_block(1e5);
  s.point_loads[0].force = Vec2(kNaN, 0);
  expect_mentions(refusal(s), {"point load 0", "non-finite"});
  s = scenes::compressed_block(1e5);
  s.point_loads[0].block = 9;
  expect_mentions(refusal(s), {"point load 0", "block 9"});
  expect_mentions(refusal(Scene{}), {"no blocks"});
}

TEST(SceneFile, RoundTripIsExact) {
  Scene a = scenes::compressed_block(1.2345678901234567e5);
  a.settings.velocity_ratio = 0.123456789;
  const Scene b = scene_from_json(scene_to_json(a));
  World wa(a), wb(b);
  EXPECT_EQ(wa.state_hash(), wb.state_hash());
  wa.run(20);
  wb.run(20);
  EXPECT_EQ(wa.state_hash(), wb.state_hash());
  EXPECT_EQ(b.point_loads[0].force.y(), a.point_loads[0].force.y());
  EXPECT_EQ(b.blocks[2].prescribed_dofs, a.blocks[2].prescribed_dofs);
  EXPECT_EQ(b.settings.mode, a.settings.mode);
  EXPECT_EQ(b.settings.velocity_ratio, a.settings.velocity_ratio);
}

TEST(SceneFile, RefusalsGiveThePathValueAndExpectation) {
  auto msg = [](const std::string& text) {
    try {
      scene_from_json(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string head = R"({"format": "libdda-scene", "version": 1, )";
  expect_mentions(msg(head + R"("blocks": [{"vertices": [[0, 0], [1, 0], [1, "x"]]}]})"),
                  {"blocks[0].vertices[2][1]", "\"x\"", "a number"});
  expect_mentions(msg(head + R"("blocks": [{"vertices": [[0,0],[1,0],[1,1]], "model": "soft"}]})"),
                  {"blocks[0].model", "\"soft\"", "\"deformable\""});
  expect_mentions(msg(head + R"("blocks": [], "settings": {"time_stepp": 1}})"), {"settings.time_stepp", "no such setting"});
  expect_mentions(msg(head + R"("blocks": [], "colour": 3})"), {"scene.colour", "no such field"});
  expect_mentions(msg(R"({"format": "libdda-scene", "version": 2, "blocks": []})"), {"version", "version 1"});
  expect_mentions(msg(R"({"version": 1, "blocks": []})"), {"format"});
  expect_mentions(msg("{"), {"not valid JSON"});
}

// Found by the fuzzer: a number too large for a double threw out_of_range past the reader.
TEST(SceneFile, OverflowingNumberIsAnInputError) {
  EXPECT_THROW(scene_from_json(R"({"format": "libdda-scene", "version": 1, "blocks": [{"vertices": [[1e999, 0]]}]})"), InputError);
}
