// SPDX-License-Identifier: MIT
// The paper's plane-strain biaxial test of a DDA sand model (defaults = the paper): the same
// program as `dda biaxial` (cli/biaxial_command.cpp), under the name the scripts and the
// documentation's runs use. `biaxial_sand --help` lists its options.
#include <string>
#include <vector>

#include "commands.h"

int main(int argc, char** argv) {
  const dda::cli::Program program{"biaxial_sand", {dda::cli::this_executable(argv[0])}};
  return dda::cli::biaxial_command(std::vector<std::string>(argv + 1, argv + argc), program);
}
