// SPDX-License-Identifier: MIT
// Replays the checkpoint and protocol fuzz targets' corpora (tests/fuzz/corpus/TARGET) and every
// input they ever crashed on (tests/fuzz/regressions/TARGET): each must be read or refused, never
// crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "../fuzz/checkpoint_fuzz_body.h"
#include "../fuzz/protocol_fuzz_body.h"

namespace fs = std::filesystem;

namespace {
// Feeds every stored input of `target` to `read`; returns how many there were.
int replay(const char* target, const std::function<void(const std::string&)>& read) {
  int replayed = 0;
  for (const char* dir : {"corpus", "regressions"}) {
    const fs::path d = fs::path(DDA_SOURCE_DIR) / "tests" / "fuzz" / dir / target;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (!e.is_regular_file()) continue;
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      EXPECT_NO_THROW(read(ss.str())) << e.path();
      ++replayed;
    }
  }
  return replayed;
}
}  // namespace

TEST(CheckpointFuzzRegressions, EveryStoredInputIsReadOrRefused) {
  EXPECT_GE(replay("checkpoint", [](const std::string& s) { fuzz_checkpoint_input(s); }), 3);  // the seed corpus is there
}

TEST(ProtocolFuzzRegressions, EveryStoredInputIsReadOrRefused) {
  EXPECT_GE(replay("protocol", [](const std::string& s) { fuzz_protocol_input(s); }), 3);  // the seed corpus is there
}
