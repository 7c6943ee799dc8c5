// SPDX-License-Identifier: MIT
// The `dda` executable: one command line for any scene. `dda SUBCOMMAND --help` gives each
// subcommand's options with units and ranges.
#include <string>
#include <vector>

#include "commands.h"

int main(int argc, char** argv) {
  const dda::cli::Program program{"dda", {dda::cli::this_executable(argv[0])}};
  return dda::cli::dispatch(program, std::vector<std::string>(argv + 1, argv + argc));
}
