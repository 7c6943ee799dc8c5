// SPDX-License-Identifier: MIT
// The subcommands of the `dda` executable. Each takes its arguments after the subcommand's
// name and returns the process's exit code: 0 done, 2 a bad argument or input (nothing run),
// 3 a numerical failure (the last good state saved).
#pragma once
#include <string>
#include <vector>

namespace dda::cli {

// The program a subcommand runs in: the name its messages and usage give ("dda biaxial",
// "python -m dda biaxial", "biaxial_sand") and the words that start it again with other
// options (an ensemble's members: {"/usr/bin/python3", "-m", "dda", "biaxial"}).
struct Program {
  std::string name;
  std::vector<std::string> relaunch;
};

int run_command(const std::vector<std::string>& args, const Program& program);      // dda run
int scene_command(const std::vector<std::string>& args, const Program& program);    // dda scene
int biaxial_command(const std::vector<std::string>& args, const Program& program);  // dda biaxial
#ifdef DDA_HAVE_ANALYSIS_COMMAND
int analyze_command(const std::vector<std::string>& args, const Program& program);  // dda analyze
#endif
// `program` (name "dda" or "python -m dda"; relaunch the words that start it) and its
// arguments: the first names the subcommand.
int dispatch(const Program& program, const std::vector<std::string>& args);

// The absolute path of the running executable (/proc/self/exe), for relaunching it; `fallback`
// (argv[0]) where that cannot be read.
std::string this_executable(const std::string& fallback);

}  // namespace dda::cli
