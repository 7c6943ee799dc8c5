# SPDX-License-Identifier: MIT
# The `dda` command line: the subcommands as a library (dda_commands, also linked into the Python
# extension for `python -m dda`, and into examples/biaxial_sand) and the executable (target
# dda_cli, file name dda; DDA_BUILD_CLI=ON).
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
add_library(dda_commands STATIC dispatch.cpp run_command.cpp scene_command.cpp biaxial_command.cpp generic_output.cpp
            vtk_output.cpp)
target_include_directories(dda_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dda_commands PUBLIC dda::dda dda::biaxial dda::scenes PRIVATE Boost::program_options nlohmann_json::nlohmann_json)
# dda analyze, when the analysis library is built (CGAL, GSL).
if(TARGET dda::analysis)
  target_sources(dda_commands PRIVATE analyze_command.cpp)
  target_link_libraries(dda_commands PUBLIC dda::analysis)
  target_compile_definitions(dda_commands PUBLIC DDA_HAVE_ANALYSIS_COMMAND=1)
endif()
if(NOT DDA_BUILD_CLI)
  return()
endif()
add_executable(dda_cli main.cpp)
set_target_properties(dda_cli PROPERTIES OUTPUT_NAME dda)
target_link_libraries(dda_cli PRIVATE dda_commands)
# pip install . (scikit-build-core) puts dda on the PATH beside python; cmake --install into bin/.
if(DEFINED SKBUILD_SCRIPTS_DIR)
  install(TARGETS dda_cli RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  install(TARGETS dda_cli RUNTIME DESTINATION bin)
endif()
