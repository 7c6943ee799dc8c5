// Replays the checkpoint fuzz target's corpus (tests/fuzz/corpus/checkpoint) and every input it ever
// crashed on (tests/fuzz/regressions/checkpoint): each must be read or refused, never crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../fuzz/checkpoint_fuzz_body.h"

namespace fs = std::filesystem;

TEST(CheckpointFuzzRegressions, EveryStoredInputIsReadOrRefused) {
  int replayed = 0;
  for (const char* dir : {"corpus", "regressions"}) {
    const fs::path d = fs::path(DDA_SOURCE_DIR) / "tests" / "fuzz" / dir / "checkpoint";
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (!e.is_regular_file()) continue;
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      EXPECT_NO_THROW(fuzz_checkpoint_input(ss.str())) << e.path();
      ++replayed;
    }
  }
  EXPECT_GE(replayed, 3);  // the seed corpus is there
}
