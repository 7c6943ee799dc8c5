// SPDX-License-Identifier: MIT
// Replays the scene fuzz corpus (tests/fuzz/corpus/*.json) and every input the scene fuzzer
// ever crashed on (tests/fuzz/regressions/*; the other targets have subfolders there).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../fuzz/scene_fuzz_body.h"

namespace fs = std::filesystem;

TEST(SceneFuzzRegressions, EveryStoredInputIsRefusedOrRuns) {
  int replayed = 0;
  for (const char* dir : {"corpus", "regressions"}) {
    const fs::path d = fs::path(DDA_SOURCE_DIR) / "tests" / "fuzz" / dir;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (!e.is_regular_file()) continue;  // the other targets' folders
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      EXPECT_NO_THROW(fuzz_scene_input(ss.str())) << e.path();
      ++replayed;
    }
  }
  EXPECT_GE(replayed, 3);  // the seed corpus is there
}
