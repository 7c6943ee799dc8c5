// SPDX-License-Identifier: MIT
// Checkpoint and restart: a resumed run is bit-identical to an uninterrupted one.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <new>
#include <random>
#include <sstream>

#include "dda/biaxial.h"
#include "dda/checkpoint.h"
#include "dda/errors.h"
#include "solver/linear_solve.h"
#include "dda/verification_scenes.h"

using namespace dda;

// The largest single allocation through operator new since the last reset (bytes): a corrupted
// size must be refused against the file's length before anything is allocated for it.
static std::atomic<std::size_t> largest_allocation{0};
void* operator new(std::size_t n) {
  std::size_t seen = largest_allocation.load(std::memory_order_relaxed);
  while (n > seen && !largest_allocation.compare_exchange_weak(seen, n)) {
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// The replaced operator new allocates with malloc, so free is its match; GCC 12 sees the
// library's inlined `new` beside this `free` and warns all the same (-Wmismatched-new-delete).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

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

// On the CHOLMOD path (here 2,889 unknowns) a step reuses the last step's matrix pattern and its
// symbolic analysis when every closed and closing pair lies in it; the analysis fixes the fill
// ordering, hence the factor's round-off. A checkpoint keeps that pattern, so a resumed run reuses
// it as the uninterrupted run does (before, it analysed afresh, and from the first step after the
// resume its last bits differed).
TEST(Checkpoint, CholmodRunResumesBitIdentically) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  BiaxialConfig c;
  c.layout.rows = 31;
  c.layout.long_row = 16;
  c.layout.diameter = 0.006;
  c.layout.closed_lattice = false;  // the circles' layout: its consolidation runs past step 200
  struct Stop {};
  auto consolidate_to = [](BiaxialTest& t, long last, std::ostream* save) {
    try {
      t.consolidate([&](const BiaxialSample& s) {
        if (s.step < last) return;
        if (save) t.save_checkpoint(*save);
        throw Stop{};
      });
    } catch (const Stop&) {
    }
  };
  BiaxialTest straight(c);
  long kept = 0, analyses = 0;  // steps after the checkpoint's without an analysis of their own
  try {
    straight.consolidate([&](const BiaxialSample& s) {
      const long now = straight.world().solver_state().analyses;
      if (s.step > 150 && now == analyses) ++kept;
      analyses = now;
      if (s.step >= 200) throw Stop{};
    });
  } catch (const Stop&) {
  }
  ASSERT_EQ(straight.world().solver_state().active, LinearSolverKind::CholmodSupernodal);
  EXPECT_GT(kept, 0) << "no step reused the pattern: the test does not reach the case it is for";

  BiaxialTest first(c);
  std::stringstream blob;
  consolidate_to(first, 150, &blob);
  // A supernodal factor at the checkpoint: the rebuilt one is factorize_supernodal's, whose bits
  // the resumed run must get again.
  EXPECT_TRUE(first.world().solver_state().supernodal);
  std::printf("[measured] the checkpoint's factor: %ld supernodes\n", first.world().solver_state().supernodes);
  BiaxialTest resumed = BiaxialTest::load_checkpoint(blob);
  // The first resumed step predicts its states from the factor the checkpoint rebuilt
  // (format 3), as the straight run did from its own.
  long first_step_predictions = -1;
  try {
    resumed.consolidate([&](const BiaxialSample& s) {
      if (first_step_predictions < 0) first_step_predictions = resumed.world().solver_state().predictions;
      if (s.step >= 200) throw Stop{};
    });
  } catch (const Stop&) {
  }
  EXPECT_GE(first_step_predictions, 1);
  EXPECT_EQ(resumed.world().step_count(), straight.world().step_count());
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

// A checkpoint of format version 2 (before BiaxialSample::sigma1_bottom): written by
// `biaxial_sand --diameter 0.02 --protocol {load_to_strain 0.002} --strain-per-step 5e-5
// --checkpoint-every 20` at 977bdac, after 120 steps of that run (the last sample is step 119). Its history reads with
// sigma1_bottom NaN and the other fields as the run's history.csv printed them; the test goes
// on from it, and new samples carry the bottom plate's sigma1.
TEST(Checkpoint, VersionTwoReadsWithoutTheBottomPlatesSigma1) {
  std::ifstream in(DDA_TEST_DATA_DIR "/biaxial_checkpoint_v2.bin", std::ios::binary);
  ASSERT_TRUE(in) << "missing fixture " << DDA_TEST_DATA_DIR "/biaxial_checkpoint_v2.bin";
  BiaxialTest t = BiaxialTest::load_checkpoint(in);
  ASSERT_FALSE(t.history().empty());
  const BiaxialSample& last = t.history().back();
  EXPECT_EQ(last.step, 119);
  EXPECT_NEAR(last.sigma1, 495271.999, 1e-3);  // history.csv, row of step 119 (9 digits)
  EXPECT_NEAR(last.q, 295162.353, 1e-3);
  EXPECT_NEAR(last.eps1, 0.00123, 1e-9);
  EXPECT_EQ(last.contacts, 146);
  EXPECT_EQ(last.open, 20);
  EXPECT_EQ(last.locked, 80);
  for (const BiaxialSample& s : t.history()) EXPECT_TRUE(std::isnan(s.sigma1_bottom)) << "step " << s.step;
  const size_t old_rows = t.history().size();
  t.run_protocol();
  ASSERT_GT(t.history().size(), old_rows);
  for (size_t k = old_rows; k < t.history().size(); ++k) {
    const BiaxialSample& s = t.history()[k];
    EXPECT_GT(s.sigma1_bottom, 0) << "step " << s.step;
    EXPECT_LT(s.sigma1_bottom, s.sigma1 * 1.01) << "step " << s.step;  // friction and inertia take their share
  }
  // Written again (version 3), the bottom plate's sigma1 comes back bit for bit.
  std::stringstream again;
  t.save_checkpoint(again);
  const BiaxialTest back = BiaxialTest::load_checkpoint(again);
  EXPECT_EQ(back.history().back().sigma1_bottom, t.history().back().sigma1_bottom);
  EXPECT_EQ(back.world().state_hash(), t.world().state_hash());
}

// A World checkpoint of format 5 as format 4 wrote it: the same fields without the payload's
// length after the first line and the checksum at the end.
std::string as_version_four(const std::string& v5) {
  const std::string magic = "libdda-checkpoint 5\n";
  EXPECT_EQ(v5.compare(0, magic.size(), magic), 0);
  std::string bytes = magic.substr(0, magic.size() - 2) + "4\n";
  bytes += v5.substr(magic.size() + 8, v5.size() - magic.size() - 16);
  return bytes;
}

// The bytes of format 4 without what it added, each block's initial area and the set time
// step: those of format 3 and before.
void remove_version_four_sections(std::string& bytes, const World& w) {
  auto erase = [&](const std::string& found, size_t from, size_t count) {
    const size_t at = bytes.find(found);
    ASSERT_NE(at, std::string::npos);
    bytes.erase(at + from, count);
  };
  const std::vector<double>& s0 = w.blocks().initial_area;
  std::string section(8 + 8 * s0.size(), '\0');
  const std::uint64_t n = s0.size();
  std::memcpy(section.data(), &n, 8);
  std::memcpy(section.data() + 8, s0.data(), 8 * s0.size());
  erase(section, 0, section.size());
  const double tail[8] = {w.time(), w.time_step(), w.penalty(), w.w0(), w.search_distance(), w.penetration_limit(),
                          w.max_youngs_modulus(), w.set_time_step_value()};
  erase(std::string(reinterpret_cast<const char*>(tail), sizeof tail), 7 * 8, 8);
}

// Format 3 (before the initial areas and the set time step) still reads: each block's initial
// area comes from the scene, the shapes the run started from, and so does the set time step;
// the rest of the state is as it was saved.
TEST(Checkpoint, VersionThreeReadsWithTheScenesInitialAreas) {
  Scene s = scenes::stack(3);
  s.materials[0].youngs_modulus = 1e7;  // soft, so that the current areas differ from the initial ones
  for (size_t i = 1; i < s.blocks.size(); ++i) s.blocks[i].model = BlockModel::Deformable;
  World w(s);
  w.run(20);
  ASSERT_NE(w.blocks().area[1], w.blocks().initial_area[1]);
  std::stringstream blob;
  save_checkpoint(w, blob);
  std::string bytes = as_version_four(blob.str());
  const std::string v4 = "libdda-checkpoint 4\n";
  ASSERT_EQ(bytes.compare(0, v4.size(), v4), 0);
  const std::string v4_bytes = bytes;
  bytes[v4.size() - 2] = '3';
  remove_version_four_sections(bytes, w);
  std::stringstream v3(bytes);
  World back = load_checkpoint(v3);
  EXPECT_EQ(back.blocks().initial_area, w.blocks().initial_area);
  EXPECT_EQ(back.state_hash(), w.state_hash());
  back.step();
  w.step();
  EXPECT_EQ(back.state_hash(), w.state_hash());
  // A version 4 blob carries them: a corrupted initial area is refused by name (in version 5
  // the checksum refuses it first).
  std::string bad = v4_bytes;
  const std::vector<double>& s0 = w.blocks().initial_area;
  const size_t at = bad.find(std::string(reinterpret_cast<const char*>(s0.data()), 8 * s0.size()));
  ASSERT_NE(at, std::string::npos);
  const double negative = -1;
  std::memcpy(bad.data() + at + 8, &negative, 8);  // block 1
  std::stringstream corrupt(bad);
  try {
    load_checkpoint(corrupt);
    ADD_FAILURE() << "a negative initial area was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("block 1"), std::string::npos) << e.what();
  }
}

// Format 2 (before the state prediction) still reads: the same bytes without the last full
// factorisation at the end. The resumed run has no factor to predict its first step from, so
// it predicts from its second step on, and it runs.
TEST(Checkpoint, VersionTwoReadsWithoutTheLastFactor) {
  if (!cholmod_available()) GTEST_SKIP() << "built without CHOLMOD";
  Scene s = scenes::stack(10);  // jammed: the prediction runs (kPredictionMinCoordination)
  s.settings.linear_solver = LinearSolverKind::CholmodSupernodal;
  World w(s);
  w.run(40);
  const SolverMemory m = solver_memory(w.solver_state());
  ASSERT_FALSE(m.factor_values.empty()) << "no factor to leave out: the test does not reach its case";
  std::stringstream blob;
  save_checkpoint(w, blob);
  std::string bytes = as_version_four(blob.str());
  const std::string v4 = "libdda-checkpoint 4\n";
  ASSERT_EQ(bytes.compare(0, v4.size(), v4), 0);
  bytes[v4.size() - 2] = '2';
  bytes.resize(bytes.size() - (8 + 8 * m.factor_pairs.size()) - (8 + 8 * m.factor_values.size()));
  remove_version_four_sections(bytes, w);
  std::stringstream v2(bytes);
  World back = load_checkpoint(v2);
  EXPECT_EQ(back.state_hash(), w.state_hash());
  EXPECT_EQ(back.solver_state().predictions, 0);
  back.step();
  EXPECT_EQ(back.solver_state().predictions, 0);  // no factor yet
  back.step();
  EXPECT_GE(back.solver_state().predictions, 1);
}

namespace {
// A short biaxial test (the paper's specimen) and its checkpoints.
BiaxialConfig short_test() {
  BiaxialConfig c;
  c.strain_per_step = 5e-5;
  c.protocol = {{ProtocolSegment::Kind::Load, 0.002}, {ProtocolSegment::Kind::Unload, 20e3},
                {ProtocolSegment::Kind::Load, 0.003}};
  return c;
}

// Loads `bytes` as a biaxial checkpoint: "ok" when it loads, "input" on InputError; any other
// exception fails the test (a crash fails it by itself).
std::string try_load(const std::string& bytes) {
  std::istringstream in(bytes);
  try {
    BiaxialTest t = BiaxialTest::load_checkpoint(in);
    return "ok";
  } catch (const InputError&) {
    return "input";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return "other";
  }
}
}  // namespace

// One flipped byte anywhere in a checkpoint is refused with an InputError (the checksums see
// every byte), never a crash or a huge allocation: 300 seeded random flips and every byte of
// both sections' heads. Run under AddressSanitizer by tests/sanitize.sh.
TEST(Checkpoint, FlippedBytesAreRefused) {
  BiaxialConfig c = short_test();
  BiaxialTest t(c);
  t.consolidate();
  struct Stop {};
  try {
    t.run_protocol([&](const BiaxialSample& s) {
      if (s.segment == 1) throw Stop{};
    });
  } catch (const Stop&) {
  }
  std::ostringstream blob;
  t.save_checkpoint(blob, "run 0123456789abcdef");
  const std::string good = blob.str();
  ASSERT_EQ(try_load(good), "ok");
  std::ostringstream world_only;
  save_checkpoint(t.world(), world_only);
  const size_t biaxial_head = world_only.str().size();  // where the biaxial section starts
  std::vector<size_t> at;
  for (size_t k = 0; k < 96; ++k) at.push_back(k);                                  // the World's head and scene text
  for (size_t k = biaxial_head; k < biaxial_head + 96 && k < good.size(); ++k) at.push_back(k);  // the biaxial head
  for (size_t k = good.size() - 16; k < good.size(); ++k) at.push_back(k);           // the last checksum
  std::mt19937_64 rng(20240925);
  for (int k = 0; k < 300; ++k) at.push_back(rng() % good.size());
  int refused = 0;
  largest_allocation = 0;
  for (size_t k : at) {
    std::string bad = good;
    bad[k] = static_cast<char>(bad[k] ^ static_cast<char>(1 + rng() % 255));
    const std::string got = try_load(bad);
    EXPECT_EQ(got, "input") << "a flip of byte " << k << " of " << good.size() << " was accepted";
    refused += got == "input";
  }
  // Truncations and stray bytes after the end.
  for (int k = 0; k < 100; ++k) EXPECT_EQ(try_load(good.substr(0, rng() % good.size())), "input");
  EXPECT_EQ(try_load(good + "x"), "input");
  std::printf("[measured] %d of %zu flipped checkpoints refused; largest allocation %zu bytes (file %zu bytes)\n", refused,
              at.size(), largest_allocation.load(), good.size());
  EXPECT_LT(largest_allocation.load(), 64 * good.size() + (64u << 20)) << "an allocation out of proportion to the file";
}

// Format 2 has no checksum: a flipped byte there is refused where a field check sees it and may
// otherwise load, but it never crashes and never allocates beyond the file's size.
TEST(Checkpoint, FlippedBytesOfAnOldFormatNeverCrash) {
  std::ifstream in(DDA_TEST_DATA_DIR "/biaxial_checkpoint_v2.bin", std::ios::binary);
  ASSERT_TRUE(in);
  const std::string good{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  ASSERT_EQ(try_load(good), "ok");
  std::mt19937_64 rng(7);
  int refused = 0, loaded = 0;
  largest_allocation = 0;
  for (int k = 0; k < 300; ++k) {
    std::string bad = good;
    const size_t at = k < 64 ? static_cast<size_t>(k) : rng() % good.size();
    bad[at] = static_cast<char>(bad[at] ^ static_cast<char>(1 + rng() % 255));
    const std::string got = try_load(bad);
    refused += got == "input";
    loaded += got == "ok";
  }
  std::printf("[measured] format 2: %d of 300 flips refused, %d loaded (no checksum to see them)\n", refused, loaded);
  EXPECT_LT(largest_allocation.load(), 64 * good.size() + (64u << 20));
}

// Field checks on a well-formed frame: a corrupted index refused by name even when the checksum
// is made to match (as a writer with a bug would).
TEST(Checkpoint, OutOfRangeIndicesAreRefusedByName) {
  World w(scenes::stack(3));
  w.run(3);
  ASSERT_FALSE(w.contacts().empty());
  std::ostringstream blob;
  save_checkpoint(w, blob);
  const std::string v4 = as_version_four(blob.str());
  // The first contact's ints follow the contact count; find them by their values.
  const Contact& c0 = w.contacts()[0];
  const std::int64_t ints[7] = {static_cast<int>(c0.kind), c0.a, c0.va, c0.b, c0.vb, static_cast<int>(c0.state), c0.slip_sign};
  const size_t at = v4.find(std::string(reinterpret_cast<const char*>(ints), sizeof ints));
  ASSERT_NE(at, std::string::npos);
  for (int field : {1, 2, 3, 4}) {
    std::string bad = v4;
    const std::int64_t big = 1000000;
    std::memcpy(bad.data() + at + 8 * field, &big, 8);
    std::istringstream in(bad);
    try {
      load_checkpoint(in);
      ADD_FAILURE() << "contact field " << field << " = 1e6 accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("contact 0"), std::string::npos) << e.what();
    }
  }
}

// A resume is bit-identical wherever the observer wrote the checkpoint: at each of the last 22
// steps of consolidation (the calm-step count decides its end there), at the step that ends a
// protocol segment, at the first step of the next one and inside the unloading.
TEST(Checkpoint, BiaxialResumesBitIdenticallyFromEveryKindOfStep) {
  const BiaxialConfig c = short_test();
  BiaxialTest straight(c);
  std::deque<std::pair<long, std::string>> consolidation;  // the last 22 steps' checkpoints
  std::vector<std::pair<std::string, std::string>> shear;   // (where, checkpoint)
  auto save = [&]() {
    std::ostringstream blob;
    straight.save_checkpoint(blob);
    return blob.str();
  };
  straight.consolidate([&](const BiaxialSample& s) {
    consolidation.emplace_back(s.step, save());
    if (consolidation.size() > 22) consolidation.pop_front();
  });
  int unload_steps = 0;
  bool first_reload = true;
  straight.run_protocol([&](const BiaxialSample& s) {
    if (s.segment == 0 && s.eps1 >= 0.002) shear.emplace_back("the last step of segment 0", save());
    if (s.segment == 1 && ++unload_steps <= 3) shear.emplace_back("unload step " + std::to_string(unload_steps), save());
    if (s.segment == 1 && s.q <= 20e3) shear.emplace_back("the last step of the unloading", save());
    if (s.segment == 2 && first_reload) shear.emplace_back("the first step of the reloading", save()), first_reload = false;
  });
  ASSERT_EQ(consolidation.size(), 22u);
  ASSERT_EQ(shear.size(), 6u);
  const std::uint64_t expected = straight.world().state_hash();
  auto resume = [&](const std::string& blob, const std::string& where) {
    std::istringstream in(blob);
    BiaxialTest t = BiaxialTest::load_checkpoint(in);
    if (!t.consolidated()) t.consolidate();
    t.run_protocol();
    EXPECT_EQ(t.world().state_hash(), expected) << "resumed from " << where;
    EXPECT_EQ(t.history().size(), straight.history().size()) << "resumed from " << where;
    EXPECT_EQ(t.initial_height(), straight.initial_height()) << "resumed from " << where;
  };
  for (const auto& [step, blob] : consolidation) resume(blob, "consolidation step " + std::to_string(step));
  for (const auto& [where, blob] : shear) resume(blob, where);
}

// `biaxial_sand --diameter 0.02 --protocol {load_to_strain 0.002} --strain-per-step 5e-5
// --checkpoint-every 20`, written by the build before the friction settling (format 5), after 60
// steps of that run (the last sample is step 59). Its
// history reads with no settling solves and every step settled (those runs lagged the friction
// by design), the other fields as the run's history.csv printed them; the test goes on from it
// with the settling of its scene's settings, which format 5 did not hold: the default.
TEST(Checkpoint, VersionFiveReadsWithoutTheFrictionSettling) {
  std::ifstream in(DDA_TEST_DATA_DIR "/biaxial_checkpoint_v5.bin", std::ios::binary);
  ASSERT_TRUE(in) << "missing fixture " << DDA_TEST_DATA_DIR "/biaxial_checkpoint_v5.bin";
  BiaxialTest t = BiaxialTest::load_checkpoint(in);
  ASSERT_FALSE(t.history().empty());
  const BiaxialSample& last = t.history().back();
  std::printf("[measured] format 5 fixture: %zu history rows, last step %ld, sigma1 %.3f Pa, q %.3f Pa\n",
              t.history().size(), last.step, last.sigma1, last.q);
  EXPECT_EQ(last.step, 59);  // the last checkpoint of the run (every 20 steps)
  EXPECT_NEAR(last.sigma1, 714721.531, 1e-3);  // history.csv, row of step 59 (9 digits)
  EXPECT_NEAR(last.sigma1_bottom, 687221.573, 1e-3);
  EXPECT_EQ(last.contacts, 146);
  EXPECT_EQ(last.locked, 114);
  for (const BiaxialSample& s : t.history()) {
    EXPECT_EQ(s.friction_solves, 0) << "step " << s.step;
    EXPECT_TRUE(s.friction_settled) << "step " << s.step;
  }
  EXPECT_EQ(t.world().settings().friction_settle_limit, Settings{}.friction_settle_limit);
  // Written again (format 6), the history comes back bit for bit.
  std::stringstream again;
  t.save_checkpoint(again);
  const BiaxialTest back = BiaxialTest::load_checkpoint(again);
  ASSERT_EQ(back.history().size(), t.history().size());
  EXPECT_EQ(std::memcmp(back.history().data(), t.history().data(), t.history().size() * sizeof(BiaxialSample)), 0);
  EXPECT_EQ(back.world().state_hash(), t.world().state_hash());
}
