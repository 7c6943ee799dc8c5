// SPDX-License-Identifier: MIT
// The scene reader survives any input (issue 25, "The scene reader"): nesting is bounded,
// every integer is range-checked as read, sizes are bounded by what the file describes, a bad
// value is quoted by a short excerpt only, and the polygon checks are O(n log n).
#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <random>
#include <string>

#include "dda/dda.h"
#include "dda/geometry.h"
#include "dda/scene_io.h"

#include "crossing_edges.h"

using namespace dda;

namespace {
// The InputError message of reading `text`, or "" when it was read.
std::string read_refusal(const std::string& text) {
  try {
    scene_from_json(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
void expect_mentions(const std::string& msg, std::initializer_list<const char*> words) {
  ASSERT_FALSE(msg.empty()) << "accepted";
  for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
}
const std::string kHead = R"({"format": "libdda-scene", "version": 1, )";
const std::string kSquare = R"("vertices": [[0, 0], [1, 0], [1, 1], [0, 1]])";
const std::string kSquare2 = R"("vertices": [[2, 0], [3, 0], [3, 1], [2, 1]])";
}  // namespace

// 80,000 nested brackets overflowed the stack (the refusal dumped the value recursively).
TEST(SceneReaderBounds, DeepNestingIsRefusedWithAShortMessage) {
  for (const char* open : {"[", "{\"a\":"}) {
    std::string text = kHead + R"("blocks": [{"vertices": )";
    std::string close;
    for (int k = 0; k < 80000; ++k) {
      text += open;
      close += open[0] == '[' ? "]" : "}";
    }
    text += close + "}]}";
    const std::string msg = read_refusal(text);
    expect_mentions(msg, {"nested", "deeper than"});
    EXPECT_LT(msg.size(), 300u) << msg.substr(0, 400);
  }
  // Brackets inside strings do not count.
  const std::string in_string(100000, '[');
  expect_mentions(read_refusal(kHead + R"("blocks": [{"vertices": ")" + in_string + R"("}]})"),
                  {"blocks[0].vertices", "an array"});
}

// Material 2^32 wrapped to material 0; version 2^32 + 1 read as 1.
TEST(SceneReaderBounds, IntegersAreRangeCheckedAsRead) {
  expect_mentions(read_refusal(kHead + R"("blocks": [{)" + kSquare + R"(, "material": 4294967296}]})"),
                  {"blocks[0].material", "4294967296", "0 to"});
  expect_mentions(read_refusal(R"({"format": "libdda-scene", "version": 4294967297, "blocks": []})"),
                  {"version", "4294967297"});
  expect_mentions(read_refusal(kHead + R"("blocks": [{)" + kSquare + R"(, "joint_group": -4294967296}]})"),
                  {"blocks[0].joint_group", "0 to"});
  expect_mentions(read_refusal(kHead + R"("blocks": [], "point_loads": [{"block": 18446744073709551615}]})"),
                  {"point_loads[0].block"});
  expect_mentions(read_refusal(kHead + R"("blocks": [], "joints": [{"group_a": 0, "group_b": 2147483648}]})"),
                  {"joints[0].group_b"});
  expect_mentions(read_refusal(kHead + R"("blocks": [], "settings": {"max_step_cuts": 4294967308}})"),
                  {"settings.max_step_cuts"});
  // In range, they still read.
  const Scene s = scene_from_json(kHead + R"("blocks": [{)" + kSquare + R"(, "material": 0, "joint_group": 7}]})");
  EXPECT_EQ(s.blocks[0].joint_group, 7);
}

// "joint_group": 100000 in a 2 KB file asked World for a 100000^2 table (40 GB).
TEST(SceneReaderBounds, JointTableIsSizedByTheGroupsInUse) {
  const std::string text = kHead + R"("blocks": [{)" + kSquare + R"(, "joint_group": 100000}, {)" + kSquare2 +
                           R"(, "joint_group": 2147483647}], "joints": [{"group_a": 100000, "group_b": 2147483647,
                           "joint": {"friction_deg": 12}}, {"group_a": 5, "group_b": 6, "joint": {"friction_deg": 3}}]})";
  ASSERT_LT(text.size(), 2048u);
  World w(scene_from_json(text));  // (a 40 GB table would not fit: bad_alloc)
  EXPECT_EQ(w.joint(0, 1).friction_deg, 12);
  EXPECT_EQ(w.joint(1, 0).friction_deg, 12);
  EXPECT_EQ(w.joint(0, 0).friction_deg, 0);  // no rule for (100000, 100000): the default joint
  w.step();
}

// A bad value is quoted by a short excerpt, whatever its size.
TEST(SceneReaderBounds, BadValuesAreQuotedByAShortExcerpt) {
  std::string big = "[";
  for (int k = 0; k < 20000; ++k) big += (k ? ", " : "") + std::string("\"item number ") + std::to_string(k) + "\"";
  big += "]";
  const std::string msg = read_refusal(kHead + R"("blocks": [], "settings": {"time_step": )" + big + "}}");
  expect_mentions(msg, {"settings.time_step", "[\"item number 0\"", "...", "a number"});
  EXPECT_LT(msg.size(), 200u) << msg;
  const std::string long_key(5000, 'k');
  const std::string msg2 = read_refusal(kHead + R"("blocks": [], ")" + long_key + R"(": 1})");
  EXPECT_LT(msg2.size(), 400u) << msg2.substr(0, 500);
}

namespace {
// The quadratic reference: any two non-adjacent closed edges sharing a point.
bool brute_force_self_intersecting(const std::vector<Vec2>& v) {
  const int n = static_cast<int>(v.size());
  auto orient = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    const double x = cross(b - a, c - a);
    return (x > 0) - (x < 0);
  };
  auto on = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
           c.y() <= std::max(a.y(), b.y());
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      const Vec2 &p0 = v[i], &p1 = v[(i + 1) % n], &q0 = v[j], &q1 = v[(j + 1) % n];
      const int o1 = orient(p0, p1, q0), o2 = orient(p0, p1, q1), o3 = orient(q0, q1, p0), o4 = orient(q0, q1, p1);
      if ((o1 != o2 && o3 != o4) || (o1 == 0 && on(p0, p1, q0)) || (o2 == 0 && on(p0, p1, q1)) ||
          (o3 == 0 && on(q0, q1, p0)) || (o4 == 0 && on(q0, q1, p1)))
        return true;
    }
  return false;
}
}  // namespace

// Random polygons on a small integer grid (many touching vertices, collinear edges, vertical
// edges): the sweep finds a crossing exactly when the quadratic reference does.
TEST(SceneReaderBounds, SweepAgreesWithTheQuadraticCheck) {
  std::mt19937 rng(25);
  int compared = 0, crossing = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 16), grid = 3 + static_cast<int>(rng() % 6);
    std::vector<Vec2> v;
    for (int k = 0; k < n; ++k) v.emplace_back(static_cast<double>(rng() % grid), static_cast<double>(rng() % grid));
    const std::string msg = validate_polygon(v);
    const bool earlier_refusal = msg.find("coincide") != std::string::npos || msg.find("collinear") != std::string::npos;
    if (earlier_refusal) continue;
    const bool sweep = msg.find("self-intersecting") != std::string::npos;
    ASSERT_EQ(sweep, brute_force_self_intersecting(v)) << "trial " << trial << ": " << msg;
    ++compared;
    crossing += sweep;
  }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(crossing, 500);
  EXPECT_GT(compared - crossing, 200);
}

// A 60,000-vertex polygon took 25 s (a quadratic all-pairs test, 1.8e9 segment tests); the sweep
// tests each edge against its status neighbours only (at most 2 per event, 4n in all) and the
// status orders by O(log n) comparisons per event. Counted, not timed.
TEST(SceneReaderBounds, LargePolygonsAreCheckedInNLogN) {
  const int n = 60000;
  std::vector<Vec2> v;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * k / n, r = k % 2 ? 1.0 : 1.001;
    v.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  SweepWork work;
  EXPECT_EQ(crossing_edges(v, &work), std::make_pair(-1, -1));
  EXPECT_EQ(validate_polygon(v), "");
  const double log2n = std::log2(n);
  std::printf("[measured] %d vertices: %ld segment tests, %ld status comparisons (%.1f per event)\n", n,
              work.segment_tests, work.order_comparisons, work.order_comparisons / (2.0 * n));
  EXPECT_LE(work.segment_tests, 4L * n);
  EXPECT_LE(work.order_comparisons, static_cast<long>(2 * n * (4 * log2n + 8)));
  EXPECT_GT(work.segment_tests, n / 2);  // the counters count
  std::swap(v[n / 2], v[n / 2 + 2]);  // two edges now cross
  work = SweepWork{};
  EXPECT_NE(crossing_edges(v, &work).first, -1);
  expect_mentions(validate_polygon(v), {"self-intersecting", "edge"});
  EXPECT_LE(work.segment_tests, 4L * n);
  EXPECT_LE(work.order_comparisons, static_cast<long>(2 * n * (4 * log2n + 8)));
}
