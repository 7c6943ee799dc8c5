// Checkpoint and restart: a resumed run is bit-identical to an uninterrupted one.
#include <gtest/gtest.h>

#include <sstream>

#include "dda/biaxial.h"
#include "dda/checkpoint.h"
#include "dda/errors.h"
#include "dda/verification_scenes.h"

using namespace dda;

TEST(Checkpoint, WorldResumesBitIdentically) {
  World straight(scenes::granular_box(6, 6));
  straight.run(120);
  World first(scenes::granular_box(6, 6));
  first.run(50);
  std::stringstream blob;
  save_checkpoint(first, blob);
  World resumed = load_checkpoint(blob);
  EXPECT_EQ(resumed.state_hash(), first.state_hash());
  resumed.run(70);
  EXPECT_EQ(resumed.step_count(), 120);
  EXPECT_EQ(resumed.state_hash(), straight.state_hash());
}

TEST(Checkpoint, BiaxialResumesMidSegmentBitIdentically) {
  BiaxialConfig c;
  c.strain_per_step = 5e-5;
  c.protocol = {{ProtocolSegment::Kind::Load, 0.002}, {ProtocolSegment::Kind::Unload, 20e3},
                {ProtocolSegment::Kind::Load, 0.003}};
  BiaxialTest straight(c);
  straight.consolidate();
  straight.run_protocol();

  BiaxialTest first(c);
  first.consolidate();
  std::stringstream blob;
  long written_at = -1;
  struct Stop {};
  try {
    first.run_protocol([&](const BiaxialSample& s) {
      if (s.segment == 1 && written_at < 0) {  // in the middle of the unloading
        first.save_checkpoint(blob, "extra text");
        written_at = s.step;
        throw Stop{};  // as if the run had been killed here
      }
    });
  } catch (const Stop&) {
  }
  ASSERT_GE(written_at, 0);
  std::string extra;
  BiaxialTest resumed = BiaxialTest::load_checkpoint(blob, &extra);
  EXPECT_EQ(extra, "extra text");
  EXPECT_EQ(resumed.segment(), 1);
  resumed.run_protocol();
  EXPECT_EQ(resumed.world().state_hash(), straight.world().state_hash());
  ASSERT_EQ(resumed.history().size(), straight.history().size());
  EXPECT_EQ(resumed.history().back().q, straight.history().back().q);
  EXPECT_EQ(resumed.history().back().eps1, straight.history().back().eps1);
}

// A checkpoint in the middle of a damped dynamic consolidation: the world is in dynamic mode
// then, and the resumed test must still return to the protocol's static mode at its end.
TEST(Checkpoint, BiaxialResumesMidDynamicConsolidationBitIdentically) {
  BiaxialConfig c;
  c.consolidation_velocity_ratio = 0.9;
  c.protocol = {{ProtocolSegment::Kind::Load, 0.001}};
  BiaxialTest straight(c);
  const int steps = straight.consolidate();
  straight.run_protocol();

  BiaxialTest first(c);
  std::stringstream blob;
  struct Stop {};
  try {
    first.consolidate([&](const BiaxialSample& s) {
      if (s.step == 20) {
        first.save_checkpoint(blob);
        throw Stop{};
      }
    });
  } catch (const Stop&) {
  }
  ASSERT_EQ(first.world().settings().mode, AnalysisMode::Dynamic);
  BiaxialTest resumed = BiaxialTest::load_checkpoint(blob);
  EXPECT_EQ(resumed.config().consolidation_velocity_ratio, 0.9);
  EXPECT_EQ(resumed.config().settings.mode, AnalysisMode::Static);
  EXPECT_EQ(resumed.world().settings().mode, AnalysisMode::Dynamic);
  EXPECT_EQ(resumed.consolidate(), steps);
  EXPECT_EQ(resumed.world().settings().mode, AnalysisMode::Static);
  resumed.run_protocol();
  EXPECT_EQ(resumed.world().state_hash(), straight.world().state_hash());
}

TEST(Checkpoint, RefusesForeignOrTruncatedData) {
  std::stringstream junk("not a checkpoint at all");
  EXPECT_THROW(load_checkpoint(junk), InputError);
  World w(scenes::stack(3));
  w.run(3);
  std::stringstream blob;
  save_checkpoint(w, blob);
  const std::string full = blob.str();
  std::stringstream cut(full.substr(0, full.size() / 2));
  EXPECT_THROW(load_checkpoint(cut), InputError);
}
