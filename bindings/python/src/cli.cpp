// SPDX-License-Identifier: MIT
// dda._core.cli_main: the dda command line's subcommands (cli/), for `python -m dda`.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "commands.h"
#include "vtk_output.h"

namespace dda_py {

void init_cli(py::module_& m) {
  m.def(
      "cli_main",
      [](const std::vector<std::string>& args) {
        // An ensemble's members start as `python -m dda biaxial ...` with this interpreter.
        const auto python = py::module_::import("sys").attr("executable").cast<std::string>();
        const dda::cli::Program program{"python -m dda", {python, "-m", "dda"}};
        py::gil_scoped_release free;  // a long run does not hold up other Python threads
        return dda::cli::dispatch(program, args);
      },
      py::arg("args"),
      "Runs the dda command line with `args` (the subcommand and its options, as after `dda`) and\n"
      "returns its exit code: 0 done, 2 a bad argument or input, 3 a numerical failure, 1 anything else.\n"
      "The same code as the `dda` executable, so `python -m dda run ...` and `dda run ...` give the same\n"
      "run folder bit for bit.");
  m.def(
      "export_scene_vtk",
      [](const std::string& run, const std::string& folder) {
        py::gil_scoped_release free;
        return dda::cli::export_scene_vtk(run, folder);
      },
      py::arg("run"), py::arg("folder") = "",
      "Writes every frame of a `dda run` run folder as ParaView files into `folder` (default RUN/vtk):\n"
      "blocks_NNNNNN.vtu, fixed_NNNNNN.vtu, contacts_NNNNNN.vtu and blocks.pvd, fixed.pvd, contacts.pvd,\n"
      "the code `dda run --vtk` writes them with. Returns the steps written; ValueError when the folder has\n"
      "no frame or a frame is not a `dda run` frame.");
}

}  // namespace dda_py
