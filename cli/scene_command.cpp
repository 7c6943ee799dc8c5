// SPDX-License-Identifier: MIT
// `dda scene NAME --out FILE`: writes one of the library's scenes as a scene file, so that a
// user starts from a file that runs (`dda run FILE`) and edits it.
#include <boost/program_options.hpp>
#include <functional>
#include <iostream>
#include <map>

#include "commands.h"
#include "dda/biaxial.h"
#include "dda/errors.h"
#include "dda/scene_io.h"
#include "dda/verification_scenes.h"
#include "options.h"

namespace dda::cli {

namespace {
namespace po = boost::program_options;

struct Named {
  const char* what;
  std::function<Scene()> make;
};

const std::map<std::string, Named>& scenes() {
  static const std::map<std::string, Named> table = {
      {"incline", {"a 0.5 m block on a 30 deg plank, friction 20 deg, dynamic (it slides 0.906407 m in 1 s)",
                   [] { return scenes::incline(30, 20, AnalysisMode::Dynamic); }}},
      {"stack", {"10 blocks of 1 m stacked on a fixed base under gravity, static",
                 [] { return scenes::stack(10); }}},
      {"compressed_block", {"a deformable block pressed between rigid plates, plane strain",
                            [] { return scenes::compressed_block(1e5); }}},
      {"diamonds", {"two diamonds corner to corner under a load, static", [] { return scenes::diamonds(1e5); }}},
      {"granular_box", {"100 grains falling into a box of fixed walls, dynamic", [] { return scenes::granular_box(); }}},
      {"biaxial", {"the paper's specimen between its four plates (the biaxial test's scene, no servo or protocol: "
                   "`biaxial_sand` runs those)",
                   [] { return biaxial_scene(BiaxialConfig{}); }}},
  };
  return table;
}
}  // namespace

int scene_command(const std::vector<std::string>& args, const Program&) {
  std::string name, out;
  std::string names;
  for (const auto& [n, s] : scenes()) names += "\n  " + n + ": " + s.what;
  po::options_description opt("dda scene NAME --out FILE: writes a library scene as a scene file. Scenes:" + names +
                              "\nOptions");
  opt.add_options()("help,h", "show this help")("name", po::value(&name), "the scene (positional)")(
      "out,o", po::value(&out), "scene file to write (required)");
  po::positional_options_description positional;
  positional.add("name", 1);
  try {
    po::variables_map vm;
    if (!parse_options(args, opt, positional, vm)) return 0;  // --help
    const auto it = scenes().find(name);
    if (it == scenes().end()) throw InputError("no scene '" + name + "'; the scenes:" + names);
    if (out.empty()) throw InputError("--out FILE is required");
    save_scene(it->second.make(), out);
    std::cout << "dda scene: wrote " << out << " (" << name << ")\n";
    return 0;
  } catch (const po::error& e) {
    std::cerr << "dda scene: " << e.what() << " (see dda scene --help)\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "dda scene: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace dda::cli
