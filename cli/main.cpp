// The `dda` executable: one command line for any scene. `dda SUBCOMMAND --help` gives each
// subcommand's options with units and ranges.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"

namespace {
const char* kUsage =
    "usage: dda SUBCOMMAND [options]\n"
    "  run     run a scene file into a run folder (dda run SCENE.json --out RUN --steps N)\n"
    "  scene   write one of the library's scenes as a scene file (dda scene NAME --out FILE)\n"
    "dda SUBCOMMAND --help lists its options. The paper's biaxial test is examples/biaxial_sand.\n";
}

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string sub = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (sub == "run") return dda::cli::run_command(args);
    if (sub == "scene") return dda::cli::scene_command(args);
  } catch (const std::exception& e) {  // a failed write or anything unforeseen: said, not aborted
    std::fprintf(stderr, "dda %s: %s\n", sub.c_str(), e.what());
    return 1;
  }
  std::fprintf(stderr, "dda: no subcommand '%s'\n%s", sub.c_str(), kUsage);
  return 2;
}
