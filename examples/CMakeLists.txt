# SPDX-License-Identifier: MIT
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
# Listed, not globbed (tests/python/test_house.py checks that every example program is here).
set(DDA_EXAMPLES
  analyze_run
  bench_scaling
  bench_supernodal
  biaxial_sand
  incline_slide
  layout_study
  speed_vs_error)
if(NOT TARGET dda::analysis)
  list(FILTER DDA_EXAMPLES EXCLUDE REGEX "^analyze_")
endif()
foreach(name ${DDA_EXAMPLES})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE dda::dda dda::biaxial dda::scenes Boost::program_options nlohmann_json::nlohmann_json)
  if(name STREQUAL "biaxial_sand" OR name STREQUAL "analyze_run")
    target_link_libraries(${name} PRIVATE dda_commands)
  endif()
  if(name MATCHES "^analyze_")
    target_link_libraries(${name} PRIVATE dda::analysis)
  endif()
endforeach()

# speed_vs_error: the rocking block's reference is integrated with SUNDIALS CVODE when it is
# found (Debian libsundials-dev); without it the example falls back to a fine RK4 reference.
if(TARGET speed_vs_error)
  find_path(SUNDIALS_CVODE_INCLUDE_DIR cvode/cvode.h)
  find_library(SUNDIALS_CVODE_LIBRARY sundials_cvode)
  find_library(SUNDIALS_NVECSERIAL_LIBRARY sundials_nvecserial)
  find_library(SUNDIALS_CORE_LIBRARY sundials_core)  # SUNDIALS >= 7 only
  if(SUNDIALS_CVODE_INCLUDE_DIR AND SUNDIALS_CVODE_LIBRARY AND SUNDIALS_NVECSERIAL_LIBRARY)
    target_include_directories(speed_vs_error PRIVATE ${SUNDIALS_CVODE_INCLUDE_DIR})
    target_link_libraries(speed_vs_error PRIVATE ${SUNDIALS_CVODE_LIBRARY} ${SUNDIALS_NVECSERIAL_LIBRARY})
    if(SUNDIALS_CORE_LIBRARY)
      target_link_libraries(speed_vs_error PRIVATE ${SUNDIALS_CORE_LIBRARY})
    endif()
    target_compile_definitions(speed_vs_error PRIVATE DDA_HAVE_SUNDIALS)
    message(STATUS "speed_vs_error: SUNDIALS CVODE ${SUNDIALS_CVODE_LIBRARY}")
  else()
    message(STATUS "speed_vs_error: SUNDIALS CVODE not found, the rocking reference uses RK4")
  endif()
endif()
