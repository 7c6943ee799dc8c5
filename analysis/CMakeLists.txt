# SPDX-License-Identifier: MIT
# Micro-mechanics analysis of DDA snapshots: CGAL (Delaunay, power diagrams) and GSL
# (statistics, histograms, fits) live here and only here. The library reads plain
# snapshots (dda/analysis/snapshot.h) and never depends on the engine.
find_package(CGAL REQUIRED)
find_package(GSL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

add_library(dda_analysis STATIC
  src/snapshot.cpp
  src/rotation.cpp
  src/neighbours.cpp
  src/packing.cpp
  src/voronoi_porosity.cpp
  src/local_strain.cpp
  src/shear_band.cpp
  src/shear_band_significance.cpp
  src/macro.cpp
  src/force_balance.cpp
  src/run_reader.cpp)
add_library(dda::analysis ALIAS dda_analysis)
target_compile_features(dda_analysis PUBLIC cxx_std_20)
# The same rounding as the engine (it does not link the engine, which passes the flag on).
target_compile_options(dda_analysis PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
target_include_directories(dda_analysis PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# CGAL stays private: public headers never include it (it compiles slowly).
target_link_libraries(dda_analysis
  PUBLIC Eigen3::Eigen  # the build contract; no analysis source needs Eigen yet
  PRIVATE CGAL::CGAL GSL::gsl nlohmann_json::nlohmann_json)
