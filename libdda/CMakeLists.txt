# SPDX-License-Identifier: MIT
# The engine: Eigen, Boost.Geometry (headers), and CHOLMOD (SuiteSparse) when found. No CGAL, no GSL, no Python here.
add_library(dda STATIC
  src/assemble_block.cpp
  src/assemble_contact.cpp
  src/broad_phase.cpp
  src/checkpoint.cpp
  src/contact_detect.cpp
  src/friction_settle.cpp
  src/geometry.cpp
  src/initial_overlaps.cpp
  src/open_close.cpp
  src/open_close_loop.cpp
  src/scene_io.cpp
  src/settings_table.cpp
  src/solver/analysis_ahead.cpp
  src/solver/assembly.cpp
  src/solver/blas_threads.cpp
  src/solver/block_cholesky.cpp
  src/solver/cholmod_analysis.cpp
  src/solver/cholmod_factor.cpp
  src/solver/cholmod_workspace.cpp
  src/solver/eigen_ldlt.cpp
  src/solver/elimination_tree.cpp
  src/solver/linear_solve.cpp
  src/solver/low_rank_update.cpp
  src/solver/no_cholmod.cpp
  src/solver/pattern.cpp
  src/solver/pattern_selection.cpp
  src/solver/pivots.cpp
  src/solver/prediction.cpp
  src/solver/solver_kind.cpp
  src/solver/solver_memory.cpp
  src/solver/supernodal_cholmod.cpp
  src/solver/supernodal_factor.cpp
  src/state_hash.cpp
  src/step_context.cpp
  src/step_cuts.cpp
  src/tasks.cpp
  src/time_step.cpp
  src/time_table.cpp
  src/types.cpp
  src/update.cpp
  src/world.cpp)
add_library(dda::dda ALIAS dda)
set_target_properties(dda PROPERTIES EXPORT_NAME dda)
target_compile_features(dda PUBLIC cxx_std_20)
target_include_directories(dda PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The engine's private headers (the stages' internals, the solver's parts) are found from src/.
target_include_directories(dda PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Determinism: no fused multiply-add contraction, so the same scene gives the same bits whatever
# the optimiser decides. PUBLIC: the engine's inline header code compiled into a user's program
# (and the analysis, the CLI, the tests) must round the same way.
target_compile_options(dda PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
find_package(nlohmann_json 3 REQUIRED)
# Boost.Geometry (headers only, Debian libboost-dev): the polygon intersection of the scene's
# overlap check (geometry.h: polygon_overlap).
find_package(Boost 1.70 REQUIRED)
target_link_libraries(dda PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json Boost::headers)

# CHOLMOD (SuiteSparse, Debian libsuitesparse-dev) for the supernodal factorisation of the
# global system; without it the engine falls back to Eigen's SimplicialLDLT (linear_solve.h).
# DDA_DEFAULT_SOLVER_LDLT=ON keeps CHOLMOD linked but makes Eigen's LDLT the default.
option(DDA_WITH_CHOLMOD "Use CHOLMOD (SuiteSparse) for the linear solve when found" ON)
option(DDA_DEFAULT_SOLVER_LDLT "Default to Eigen SimplicialLDLT even when CHOLMOD is linked" OFF)
set(DDA_CHOLMOD_LINKED OFF)
if(DDA_WITH_CHOLMOD)
  find_package(CHOLMOD)  # cmake/FindCHOLMOD.cmake: CHOLMOD::CHOLMOD, with its BLAS and LAPACK
  if(CHOLMOD_FOUND)
    message(STATUS "libdda: CHOLMOD ${CHOLMOD_VERSION} ${CHOLMOD_LIBRARY} (headers ${CHOLMOD_INCLUDE_DIR})")
    # The engine's supernodal factorisation reads and writes cholmod_factor's supernodal fields
    # (through src/solver/supernodal_cholmod.cpp) as CHOLMOD 3 lays them out; a CHOLMOD of another major
    # version is refused here rather than half supported (the kernel is the default factor
    # path, and a build without it would be a configuration nothing tests).
    if(NOT CHOLMOD_VERSION_MAJOR EQUAL 3)
      message(FATAL_ERROR "libdda: CHOLMOD ${CHOLMOD_VERSION} found (${CHOLMOD_INCLUDE_DIR}), but the engine's "
        "supernodal factorisation (libdda/src/solver/supernodal_cholmod.cpp) is written against CHOLMOD 3's factor "
        "layout (SuiteSparse 5). Point CMAKE_PREFIX_PATH at a CHOLMOD 3.x, or configure with -DDDA_WITH_CHOLMOD=OFF "
        "(Eigen's SimplicialLDLT).")
    endif()
    # The kernel's own BLAS and LAPACK calls are declared by the libraries' headers: CBLAS
    # (cblas.h: dsyrk, dgemm, dtrsm) and LAPACK's C header of its Fortran routines (lapack.h:
    # dpotrf; Debian liblapacke-dev). Checked to compile and link against the LAPACK and BLAS
    # under CHOLMOD, which are the libraries the kernel calls.
    find_path(DDA_CBLAS_INCLUDE_DIR cblas.h PATH_SUFFIXES openblas)
    find_path(DDA_LAPACK_INCLUDE_DIR lapack.h)
    if(NOT DDA_CBLAS_INCLUDE_DIR OR NOT DDA_LAPACK_INCLUDE_DIR)
      message(FATAL_ERROR "libdda: the supernodal factorisation needs cblas.h (found: ${DDA_CBLAS_INCLUDE_DIR}) and "
        "lapack.h (found: ${DDA_LAPACK_INCLUDE_DIR}); on Debian: apt-get install libopenblas-dev liblapacke-dev "
        "(scripts/setup.sh), or configure with -DDDA_WITH_CHOLMOD=OFF")
    endif()
    include(CheckCXXSourceCompiles)
    set(CMAKE_REQUIRED_INCLUDES ${DDA_CBLAS_INCLUDE_DIR} ${DDA_LAPACK_INCLUDE_DIR})
    set(CMAKE_REQUIRED_LIBRARIES LAPACK::LAPACK BLAS::BLAS)
    check_cxx_source_compiles([=[
#include <cblas.h>
#include <lapack.h>
int main() {
  double a[1] = {4}, c[1] = {0};
  const lapack_int n = 1;
  lapack_int info = 0;
  cblas_dsyrk(CblasColMajor, CblasLower, CblasNoTrans, 1, 1, 1.0, a, 1, 0.0, c, 1);
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, 1, 1, 1, 1.0, a, 1, a, 1, 0.0, c, 1);
  cblas_dtrsm(CblasColMajor, CblasRight, CblasLower, CblasTrans, CblasNonUnit, 1, 1, 1.0, a, 1, c, 1);
  LAPACK_dpotrf("L", &n, a, &n, &info);
  return info;
}]=] DDA_CBLAS_LAPACK_LINK)
    unset(CMAKE_REQUIRED_INCLUDES)
    unset(CMAKE_REQUIRED_LIBRARIES)
    if(NOT DDA_CBLAS_LAPACK_LINK)
      message(FATAL_ERROR "libdda: cblas.h (${DDA_CBLAS_INCLUDE_DIR}) and lapack.h (${DDA_LAPACK_INCLUDE_DIR}) do not "
        "compile and link against CHOLMOD's LAPACK and BLAS (see CMakeFiles/CMakeError.log)")
    endif()
    target_include_directories(dda PRIVATE ${DDA_CBLAS_INCLUDE_DIR} ${DDA_LAPACK_INCLUDE_DIR})
    target_link_libraries(dda PRIVATE LAPACK::LAPACK BLAS::BLAS)
    # PUBLIC: a static engine's users link CHOLMOD, and with it the BLAS and LAPACK under it.
    target_link_libraries(dda PUBLIC CHOLMOD::CHOLMOD)
    target_compile_definitions(dda PRIVATE DDA_HAVE_CHOLMOD)
    set(DDA_CHOLMOD_LINKED ON)
  else()
    message(STATUS "libdda: CHOLMOD not found, linear solve uses Eigen SimplicialLDLT")
  endif()
endif()
if(DDA_DEFAULT_SOLVER_LDLT)
  target_compile_definitions(dda PRIVATE DDA_DEFAULT_SOLVER_LDLT)
endif()

# The paper's biaxial test beside the engine: specimens, the test and its run folders, their
# table of settings. It drives a World through its public API only.
add_library(dda_biaxial STATIC
  src/biaxial.cpp
  src/biaxial_checkpoint.cpp
  src/biaxial_settings.cpp
  src/biaxial_summary.cpp
  src/ensemble_summary.cpp
  src/packing_state.cpp
  src/run_folder.cpp
  src/run_output.cpp
  src/run_summary.cpp
  src/specimen.cpp
  src/specimen_perturbation.cpp)
add_library(dda::biaxial ALIAS dda_biaxial)
set_target_properties(dda_biaxial PROPERTIES EXPORT_NAME biaxial)
target_include_directories(dda_biaxial PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # the hashes' and the RNG's headers
target_link_libraries(dda_biaxial PUBLIC dda PRIVATE nlohmann_json::nlohmann_json)

# The verification and hard-case scenes (analytic answers, stiff and degenerate set-ups), for
# the tests, the examples, the benchmarks, the CLI and Python.
add_library(dda_scenes STATIC
  src/hard_case_scenes.cpp
  src/verification_scenes.cpp)
add_library(dda::scenes ALIAS dda_scenes)
set_target_properties(dda_scenes PROPERTIES EXPORT_NAME scenes)
target_link_libraries(dda_scenes PUBLIC dda)

# cmake --install: the engine's library (and the biaxial test's and the scenes'), their headers
# and a dda:: package, so that another project finds it with find_package(dda) and links
# dda::dda, dda::biaxial, dda::scenes (tests/consumer builds one).
include(CMakePackageConfigHelpers)
install(TARGETS dda dda_biaxial dda_scenes EXPORT ddaTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/dda DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
set(DDA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dda)
install(EXPORT ddaTargets NAMESPACE dda:: DESTINATION ${DDA_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ddaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ddaConfig.cmake INSTALL_DESTINATION ${DDA_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ddaConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ddaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ddaConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake DESTINATION ${DDA_CMAKE_DIR})
