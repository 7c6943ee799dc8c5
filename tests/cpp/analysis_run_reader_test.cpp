// SPDX-License-Identifier: MIT
// A frame written by the engine's run output reads back into an analysis Snapshot intact.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dda/analysis/packing.h"
#include "dda/analysis/run_reader.h"
#include "dda/analysis/voronoi_porosity.h"
#include "dda/biaxial.h"
#include "dda/run_output.h"

namespace fs = std::filesystem;

TEST(AnalysisRunReader, EngineFrameRoundTrip) {
  dda::BiaxialConfig c;
  dda::BiaxialTest t(c);
  for (int k = 0; k < 30; ++k) t.world().step();  // plates unloaded: a few steps of settling
  const dda::BiaxialSample s = t.sample(t.world().step());
  const fs::path dir = fs::temp_directory_path() / "dda_run_reader_test";
  fs::create_directories(dir / "frames");
  dda::write_file_atomic((dir / "frames" / "frame_000031.json").string(), dda::frame_json(t, s));
  std::ofstream(dir / "history.csv") << dda::history_csv_header() << dda::history_csv_row(s);

  const auto paths = dda::analysis::list_frames(dir.string());
  ASSERT_EQ(paths.size(), 1u);
  const dda::analysis::Frame f = dda::analysis::read_frame(paths[0]);
  EXPECT_EQ(f.step, s.step);
  const auto& snap = f.snapshot;
  ASSERT_EQ(snap.vertex_begin.size(), 51u);
  const dda::Blocks& b = t.world().blocks();
  for (int i = 0; i < 50; ++i) {
    EXPECT_DOUBLE_EQ(snap.centroid[2 * i], b.centroid[i].x());
    EXPECT_DOUBLE_EQ(snap.centroid[2 * i + 1], b.centroid[i].y());
  }
  EXPECT_DOUBLE_EQ(snap.box.xmax - snap.box.xmin, t.width());
  EXPECT_DOUBLE_EQ(snap.box.ymax - snap.box.ymin, t.height());
  // Every contact with a plate has the plate as b (negative id) and a particle as a.
  for (const auto& ct : snap.contacts) {
    EXPECT_GE(ct.a, 0);
    EXPECT_LT(ct.a, 50);
    EXPECT_GE(ct.b, -4);
  }
  EXPECT_EQ(snap.contacts.size(), t.world().contacts().size());
  // The box porosity from the Voronoi cells equals the history's (same areas, same box).
  const auto vp = dda::analysis::voronoi_porosity(snap);
  EXPECT_NEAR(vp.global_porosity, s.porosity, 1e-12);
  const auto h = dda::analysis::read_history((dir / "history.csv").string());
  EXPECT_EQ(h.rows(), 1u);
  EXPECT_NEAR(h.column("q_Pa")[0], s.q, 1e-6 * std::abs(s.q) + 1e-9);
  EXPECT_NEAR(h.column("porosity")[0], s.porosity, 1e-8);
  EXPECT_THROW(h.column("no_such_column"), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(AnalysisRunReader, RefusesAMalformedFrame) {
  const fs::path p = fs::temp_directory_path() / "dda_bad_frame.json";
  std::ofstream(p) << R"({"step": 1, "eps1": 0, "q": 0, "box": [0, 1, 0, 1], "particles": {}, "contacts": {}})";
  try {
    dda::analysis::read_frame(p.string());
    FAIL() << "accepted a frame without particle arrays";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertex_begin"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

// A frame of any scene (`dda run`'s format): the free blocks become the particles, the fixed
// and prescribed blocks the walls -1, -2, ...; a contact with a wall first is stored with the
// particle first and its normal flipped; a contact between two walls is left out; the box is
// the particles' bounding box.
TEST(AnalysisRunReader, ASceneFrameReadsFreeBlocksAsParticlesAndTheRestAsWalls) {
  // Block 0 fixed (the floor), 1 and 3 free unit squares, 2 prescribed (a pusher).
  const char* text = R"({"step": 7, "time_s": 0.25,
    "blocks": {"vertex_begin": [0, 4, 8, 12, 16],
               "xy": [-5, -1, 5, -1, 5, 0, -5, 0,   0, 0, 1, 0, 1, 1, 0, 1,
                      1, 0, 2, 0, 2, 1, 1, 1,   3, 0, 4, 0, 4, 1, 3, 1],
               "centroid": [0, -0.5, 0.5, 0.5, 1.5, 0.5, 3.5, 0.5], "rotation_rad": [0, 0.1, 0, -0.2],
               "stress": [0, 0, 0, 1, 2, 3, 0, 0, 0, 4, 5, 6], "model": [2, 0, 1, 1], "prescribed": [0, 0, 1, 0]},
    "contacts": {"a": [0, 1, 2, 3], "b": [1, 2, 0, 0], "state": [2, 1, 2, 0],
                 "normal_force": [10, 20, 30, 0], "shear_force": [1, 2, 3, 0],
                 "point": [0.5, 0, 1, 0.5, 1.5, 0, 3.5, 0], "normal": [0, -1, -1, 0, 0, 1, 0, 1]}})";
  const fs::path path = fs::temp_directory_path() / "dda_scene_frame_test.json";
  std::ofstream(path) << text;
  const dda::analysis::Frame f = dda::analysis::read_frame(path.string());
  fs::remove(path);
  EXPECT_FALSE(f.biaxial);
  EXPECT_EQ(f.step, 7);
  EXPECT_EQ(f.time, 0.25);
  EXPECT_EQ(f.particle_block, (std::vector<int>{1, 3}));
  EXPECT_EQ(f.wall_block, (std::vector<int>{0, 2}));
  const dda::analysis::Snapshot& s = f.snapshot;
  EXPECT_EQ(s.particle_count(), 2u);
  EXPECT_EQ(s.wall_count, 2);
  EXPECT_EQ(s.rotation_rad, (std::vector<double>{0.1, -0.2}));
  EXPECT_EQ(f.stress, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(s.vertex_begin, (std::vector<int>{0, 4, 8}));
  EXPECT_EQ(s.box.xmin, 0);
  EXPECT_EQ(s.box.xmax, 4);
  EXPECT_EQ(s.box.ymax, 1);
  ASSERT_EQ(s.contacts.size(), 3u);  // the fixed-prescribed pair is left out
  // floor (wall -1) first on particle 0: particle first, normal flipped to point from the floor up.
  EXPECT_EQ(s.contacts[0].a, 0);
  EXPECT_EQ(s.contacts[0].b, -1);
  EXPECT_EQ(s.contacts[0].ny, 1.0);
  EXPECT_EQ(s.contacts[0].normal_force, 10);
  // particle 0 on the pusher (wall -2): as written.
  EXPECT_EQ(s.contacts[1].a, 0);
  EXPECT_EQ(s.contacts[1].b, -2);
  EXPECT_EQ(s.contacts[1].nx, -1.0);
  // particle 1 (block 3) on the floor.
  EXPECT_EQ(s.contacts[2].a, 1);
  EXPECT_EQ(s.contacts[2].b, -1);
  EXPECT_EQ(s.contacts[2].state, 0);
}

// Run folders whose frames name the rotations `rotation` (no unit in the key) still load, in
// either format.
TEST(AnalysisRunReader, ReadsTheLegacyRotationKey) {
  const fs::path path = fs::temp_directory_path() / "dda_legacy_rotation_frame.json";
  const char* contacts = R"("contacts": {"a": [], "b": [], "state": [], "normal_force": [], "shear_force": [],
                                         "point": [], "normal": []})";
  std::ofstream(path) << R"({"step": 3, "eps1": 0, "q": 0, "box": [-1, 2, -1, 2],
    "particles": {"vertex_begin": [0, 4], "xy": [0, 0, 1, 0, 1, 1, 0, 1], "centroid": [0.5, 0.5],
                  "rotation": [0.25], "stress": [0, 0, 0]}, )" << contacts << "}";
  EXPECT_EQ(dda::analysis::read_frame(path.string()).snapshot.rotation_rad, (std::vector<double>{0.25}));
  std::ofstream(path) << R"({"step": 3, "time_s": 0.5,
    "blocks": {"vertex_begin": [0, 4], "xy": [0, 0, 1, 0, 1, 1, 0, 1], "centroid": [0.5, 0.5],
               "rotation": [-0.5], "stress": [0, 0, 0], "model": [0]}, )" << contacts << "}";
  EXPECT_EQ(dda::analysis::read_frame(path.string()).snapshot.rotation_rad, (std::vector<double>{-0.5}));
  fs::remove(path);
}
