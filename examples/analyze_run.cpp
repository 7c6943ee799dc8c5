// SPDX-License-Identifier: MIT
// The micro-mechanics of a run folder: the same program as `dda analyze`
// (cli/analyze_command.cpp), under its own name. `analyze_run --help` lists its options.
#include <string>
#include <vector>

#include "commands.h"

int main(int argc, char** argv) {
  const dda::cli::Program program{"analyze_run", {dda::cli::this_executable(argv[0])}};
  return dda::cli::analyze_command(std::vector<std::string>(argv + 1, argv + argc), program);
}
