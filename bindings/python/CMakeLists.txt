# SPDX-License-Identifier: MIT
# pybind11 extension dda._core, installed into the pure-Python package `dda`
# (bindings/python/dda). Built through scikit-build-core (pyproject.toml) with
# DDA_BUILD_PYTHON=ON; owns no physics, only wraps dda::dda (and dda::analysis).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.12 CONFIG QUIET)
if(NOT pybind11_FOUND)
  # pybind11 from pip installs its CMake package inside the Python package.
  execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
  find_package(pybind11 2.12 CONFIG REQUIRED HINTS "${_pybind11_dir}")
endif()

# NO_EXTRAS: no LTO (the engine is not built with it; saves a slow link).
pybind11_add_module(_core MODULE NO_EXTRAS
  src/module.cpp
  src/scene.cpp
  src/world.cpp
  src/biaxial.cpp
  src/biaxial_summary.cpp
  src/io.cpp)
target_link_libraries(_core PRIVATE dda::dda dda::biaxial dda::scenes)
# The analysis submodule dda._core.analysis, when the analysis library is built
# (DDA_BUILD_ANALYSIS=ON: CGAL, GSL, nlohmann-json found by analysis/CMakeLists.txt).
if(TARGET dda::analysis)
  target_sources(_core PRIVATE src/analysis.cpp src/analysis_fields.cpp)
  target_link_libraries(_core PRIVATE dda::analysis)
  target_compile_definitions(_core PRIVATE DDA_HAVE_ANALYSIS=1)
endif()
# The command line's subcommands, for python -m dda (cli/, when built: DDA_BUILD_CLI=ON).
if(TARGET dda_commands)
  target_sources(_core PRIVATE src/cli.cpp)
  target_link_libraries(_core PRIVATE dda_commands)
  target_compile_definitions(_core PRIVATE DDA_HAVE_CLI=1)
endif()
target_compile_definitions(_core PRIVATE DDA_VERSION_STRING="${PROJECT_VERSION}")

install(TARGETS _core LIBRARY DESTINATION dda)
