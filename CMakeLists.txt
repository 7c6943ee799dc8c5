# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(libdda VERSION 0.1.0 LANGUAGES CXX)

option(DDA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DDA_BUILD_EXAMPLES "Build the example executables" ON)
option(DDA_BUILD_CLI "Build the dda command line" ON)
option(DDA_BUILD_ANALYSIS "Build the micro-mechanics analysis library (CGAL, GSL)" ON)
option(DDA_BUILD_PYTHON "Build the pybind11 extension dda._core" OFF)
option(DDA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)  # before the targets: their install interfaces name these folders
# Warnings for the project's own code. The flag the bits rest on (-ffp-contract=off) is on the
# engine's target, which passes it to everything that links it (libdda/CMakeLists.txt).
add_compile_options(-Wall -Wextra -Wpedantic)
if(DDA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(libdda)
if(DDA_BUILD_ANALYSIS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
endif()
# cli/ before examples/: biaxial_sand is `dda biaxial` under its own name.
if(DDA_BUILD_CLI OR DDA_BUILD_EXAMPLES)
  add_subdirectory(cli)
endif()
if(DDA_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DDA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(DDA_BUILD_PYTHON AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/python/CMakeLists.txt)
  add_subdirectory(bindings/python)
endif()
