// The `dda` executable: one command line for any scene. `dda SUBCOMMAND --help` gives each
// subcommand's options with units and ranges.
#include <string>
#include <vector>

#include "commands.h"

int main(int argc, char** argv) { return dda::cli::dispatch("dda", std::vector<std::string>(argv + 1, argv + argc)); }
