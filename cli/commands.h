// The subcommands of the `dda` executable. Each takes its arguments after the subcommand's
// name and returns the process's exit code: 0 done, 2 a bad argument or input (nothing run),
// 3 a numerical failure (the last good state saved).
#pragma once
#include <string>
#include <vector>

namespace dda::cli {

int run_command(const std::vector<std::string>& args);    // dda run
int scene_command(const std::vector<std::string>& args);  // dda scene
// `prog` (the name usage and errors give: "dda", "python -m dda") and its arguments: the first
// names the subcommand.
int dispatch(const std::string& prog, const std::vector<std::string>& args);

}  // namespace dda::cli
