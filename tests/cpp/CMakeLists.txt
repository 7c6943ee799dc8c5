# SPDX-License-Identifier: MIT
# One GoogleTest executable per file: <subsystem>_test.cpp. Files named analysis_*_test.cpp
# also link the analysis library (CGAL, GSL); they are skipped when it is not built.
find_package(GTest REQUIRED)
include(GoogleTest)
# Listed, not globbed (tests/python/test_house.py checks that every *_test.cpp is here).
set(DDA_TESTS
  analysis_force_balance_test
  analysis_local_strain_test
  analysis_macro_test
  analysis_packing_test
  analysis_rotation_test
  analysis_run_reader_test
  analysis_shear_band_test
  analysis_snapshot_test
  analysis_voronoi_porosity_test
  biaxial_summary_test
  block_cholesky_test
  biaxial_test
  checkpoint_test
  contact_detect_test
  contact_springs_test
  determinism_test
  ensemble_summary_test
  hard_cases_test
  input_validation_test
  linear_solve_test
  open_close_test
  packing_state_test
  reader_fuzz_regressions_test
  run_folder_test
  scene_fuzz_regressions_test
  scene_reader_bounds_test
  settings_table_test
  specimen_layout_test
  specimen_perturbation_test
  step_allocation_test
  supernodal_factor_test
  supernodal_kernel_test
  tasks_test
  time_step_test
  time_table_test
  update_test
  verification_test)
foreach(name ${DDA_TESTS})
  if(name MATCHES "^analysis_" AND NOT TARGET dda::analysis)
    continue()
  endif()
  # The allocation count replaces the C allocator, which the sanitizers' runtime owns.
  if(name STREQUAL "step_allocation_test" AND DDA_SANITIZE)
    continue()
  endif()
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE dda::dda dda::biaxial dda::scenes GTest::gtest_main)
  if(name MATCHES "^analysis_")
    target_link_libraries(${name} PRIVATE dda::analysis)
  endif()
  # The tests reach the engine's stages through its private headers.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/libdda/src)
  target_compile_definitions(${name} PRIVATE DDA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             DDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
# The supernodal kernel's tests call the kernel directly (libdda/src/solver/
# supernodal_factor.h), which exists only in a build with CHOLMOD.
get_target_property(_dda_definitions dda COMPILE_DEFINITIONS)
if("DDA_HAVE_CHOLMOD" IN_LIST _dda_definitions)
  foreach(name supernodal_factor_test supernodal_kernel_test)
    target_compile_definitions(${name} PRIVATE DDA_HAVE_CHOLMOD)
  endforeach()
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
# bench_scaling --scenes: the named small scenes.
if(TARGET bench_scaling)
  add_test(NAME BenchNamedScenes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_named_scenes.sh $<TARGET_FILE:bench_scaling>)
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
