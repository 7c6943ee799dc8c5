# SPDX-License-Identifier: MIT
# One GoogleTest executable per file: <subsystem>_test.cpp. Files named analysis_*_test.cpp
# also link the analysis library (CGAL, GSL); they are skipped when it is not built.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB DDA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${DDA_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^analysis_" AND NOT TARGET dda::analysis)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dda::dda GTest::gtest_main)
  if(name MATCHES "^analysis_")
    target_link_libraries(${name} PRIVATE dda::analysis)
  endif()
  target_compile_definitions(${name} PRIVATE DDA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             DDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
# The supernodal kernel's test also calls the kernel directly, through the engine's private
# header (libdda/src/solver/supernodal_factor.h), which exists only in a build with CHOLMOD.
get_target_property(_dda_definitions dda COMPILE_DEFINITIONS)
if(TARGET supernodal_factor_test AND "DDA_HAVE_CHOLMOD" IN_LIST _dda_definitions)
  target_include_directories(supernodal_factor_test PRIVATE ${PROJECT_SOURCE_DIR}/libdda/src)
  target_compile_definitions(supernodal_factor_test PRIVATE DDA_HAVE_CHOLMOD)
endif()

# kill -9 at several moments, resume, compare with an uninterrupted run.
if(TARGET biaxial_sand)
  add_test(NAME KillAndResume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh $<TARGET_FILE:biaxial_sand>)
endif()
# Out-of-range settings refused with exit code 2 (they crashed or ran with meaningless values).
if(TARGET biaxial_sand)
  add_test(NAME BiaxialSandBadSettings COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_settings.sh $<TARGET_FILE:biaxial_sand>)
endif()
# bench_scaling --from-checkpoint on a short run's checkpoint.
if(TARGET biaxial_sand AND TARGET bench_scaling)
  add_test(NAME BenchFromCheckpoint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_from_checkpoint.sh
                                            $<TARGET_FILE:biaxial_sand> $<TARGET_FILE:bench_scaling>)
endif()
# Every example program's --help, and incline_slide's range checks.
if(TARGET incline_slide)
  add_test(NAME ExamplesHelp COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples_help.sh $<TARGET_FILE_DIR:incline_slide>)
endif()
# The dda command line: scenes written and run, resume, refusals, failure, a killed run; the run
# folder page documents every column and frame field it writes.
if(TARGET dda_cli)
  add_test(NAME CommandLineRun COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_run.sh $<TARGET_FILE:dda_cli>
                                       ${PROJECT_SOURCE_DIR}/docs/user_guide/run_folder.md)
endif()
# A run folder belongs to one run: refused reruns, --overwrite, the lock, a killed run's
# history, a foreign checkpoint, the ensemble's folder.
if(TARGET biaxial_sand)
  add_test(NAME RunFolderOwnership COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_folder.sh $<TARGET_FILE:biaxial_sand>)
endif()
# The installed package: cmake --install of this build into a fresh prefix, then a user's
# project (tests/consumer) found with find_package(dda), built and run.
add_test(NAME InstalledPackageConsumer COMMAND bash ${PROJECT_SOURCE_DIR}/tests/consumer/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(InstalledPackageConsumer PROPERTIES TIMEOUT 600)
