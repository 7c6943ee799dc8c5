// SPDX-License-Identifier: MIT
// dda._core: scene files (dda/scene_io.h) and checkpoints (dda/checkpoint.h).
#include <fstream>
#include <sstream>

#include "bindings.h"
#include "dda/biaxial.h"
#include "dda/checkpoint.h"
#include "dda/errors.h"
#include "dda/run_output.h"
#include "dda/scene_io.h"


namespace {
std::string read_binary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw dda::InputError("cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

namespace dda_py {

void init_io(py::module_& m) {
  m.attr("SCENE_FORMAT_VERSION") = dda::kSceneFormatVersion;
  m.def("scene_to_json", &dda::scene_to_json, py::arg("scene"),
        "The scene as the versioned JSON scene-file text (format in dda/scene_io.h).");
  m.def("scene_from_json", &dda::scene_from_json, py::arg("text"),
        "A Scene from scene-file text; ValueError gives the field's path, its value and what was "
        "expected.");
  m.def("save_scene", &dda::save_scene, py::arg("scene"), py::arg("path"), "Writes a scene file.");
  m.def("load_scene", &dda::load_scene, py::arg("path"), "Reads a scene file (ValueError on a misfit).");
  m.def(
      "save_checkpoint",
      [](const dda::World& w, const std::string& path) {
        std::ostringstream blob;
        dda::save_checkpoint(w, blob);
        dda::write_file_atomic(path, blob.str());
      },
      py::arg("world"), py::arg("path"),
      "Writes the World's complete state to `path` (atomically); load_checkpoint resumes it "
      "bit-identically.");
  m.def(
      "load_checkpoint",
      [](const std::string& path) {
        std::istringstream in(read_binary(path));
        return dda::load_checkpoint(in);
      },
      py::arg("path"), "A World resumed from a checkpoint file (ValueError if it is not one).");
  m.def(
      "save_biaxial_checkpoint",
      [](const dda::BiaxialTest& t, const std::string& path, const std::string& extra) {
        std::ostringstream blob;
        t.save_checkpoint(blob, extra);
        dda::write_file_atomic(path, blob.str());
      },
      py::arg("test"), py::arg("path"), py::arg("extra") = "",
      "Writes a BiaxialTest's state (world, history, protocol position) to `path`; `extra` is "
      "any caller text kept alongside.");
  m.def(
      "load_biaxial_checkpoint",
      [](const std::string& path) {
        std::istringstream in(read_binary(path));
        std::string extra;
        dda::BiaxialTest t = dda::BiaxialTest::load_checkpoint(in, &extra);
        return py::make_tuple(std::move(t), extra);
      },
      py::arg("path"),
      "(BiaxialTest, extra) resumed from a biaxial checkpoint file (as biaxial_sand writes with "
      "--checkpoint-every); run_protocol() continues where it stopped.");
}

}  // namespace dda_py
