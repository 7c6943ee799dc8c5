// SPDX-License-Identifier: MIT
// The subcommand dispatch of `dda` and `python -m dda` (one table, so the two never drift).
#include <cstdio>
#include <exception>
#include <filesystem>

#include "commands.h"

namespace dda::cli {

namespace {
struct Subcommand {
  const char* name;
  const char* what;
  int (*run)(const std::vector<std::string>&, const Program&);
};
const Subcommand kSubcommands[] = {
    {"run", "run a scene file into a run folder (run SCENE.json --out RUN --steps N)", run_command},
    {"scene", "write one of the library's scenes as a scene file (scene NAME --out FILE)", scene_command},
    {"biaxial", "the paper's biaxial test of a sand model, or an ensemble of it (biaxial --out RUN)", biaxial_command},
#ifdef DDA_HAVE_ANALYSIS_COMMAND
    {"analyze", "the micro-mechanics of a run folder, written into another (analyze RUN --out DIR)", analyze_command},
#endif
};

void usage(const std::string& prog, std::FILE* to) {
  std::fprintf(to, "usage: %s SUBCOMMAND [options]\n", prog.c_str());
  for (const Subcommand& s : kSubcommands) std::fprintf(to, "  %-7s %s\n", s.name, s.what);
  std::fprintf(to, "%s SUBCOMMAND --help lists its options.\n", prog.c_str());
}
}  // namespace

std::string this_executable(const std::string& fallback) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? fallback : self.string();
}

int dispatch(const Program& program, const std::vector<std::string>& args) {
  const std::string& prog = program.name;
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    usage(prog, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const Subcommand& s : kSubcommands) {
    if (args[0] != s.name) continue;
    try {
      Program sub{prog + " " + s.name, program.relaunch};
      sub.relaunch.push_back(s.name);
      return s.run(rest, sub);
    } catch (const std::exception& e) {  // a failed write or anything unforeseen: said, not aborted
      std::fprintf(stderr, "%s %s: %s\n", prog.c_str(), s.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "%s: no subcommand '%s'\n", prog.c_str(), args[0].c_str());
  usage(prog, stderr);
  return 2;
}

}  // namespace dda::cli
