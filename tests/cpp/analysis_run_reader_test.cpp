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
