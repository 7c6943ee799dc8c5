// The subcommands of the `dda` executable. Each takes its arguments after the subcommand's
// name and returns the process's exit code: 0 done, 2 a bad argument or input (nothing run),
// 3 a numerical failure (the last good state saved).
#pragma once
#include <string>
#include <vector>

namespace dda::cli {

int run_command(const std::vector<std::string>& args);    // dda run
int scene_command(const std::vector<std::string>& args);  // dda scene

}  // namespace dda::cli
