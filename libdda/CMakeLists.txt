# The engine: Eigen, Boost.Geometry (headers), and CHOLMOD (SuiteSparse) when found. No CGAL, no GSL, no Python here.
file(GLOB DDA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dda STATIC ${DDA_SOURCES})
add_library(dda::dda ALIAS dda)
target_include_directories(dda PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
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
if(DDA_WITH_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(CHOLMOD_LIBRARY cholmod)
  find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)
  if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
    message(STATUS "libdda: CHOLMOD ${CHOLMOD_LIBRARY} (headers ${CHOLMOD_INCLUDE_DIR})")
    target_include_directories(dda PRIVATE ${CHOLMOD_INCLUDE_DIR})
    target_link_libraries(dda PUBLIC ${CHOLMOD_LIBRARY})
    if(SUITESPARSECONFIG_LIBRARY)
      target_link_libraries(dda PUBLIC ${SUITESPARSECONFIG_LIBRARY})
    endif()
    # The BLAS and LAPACK under CHOLMOD, which the engine's own supernodal factorisation calls
    # too (src/supernodal_factor.cpp): libsuitesparse-dev depends on both.
    find_package(LAPACK REQUIRED)
    target_link_libraries(dda PUBLIC LAPACK::LAPACK)
    target_compile_definitions(dda PRIVATE DDA_HAVE_CHOLMOD)
  else()
    message(STATUS "libdda: CHOLMOD not found, linear solve uses Eigen SimplicialLDLT")
  endif()
endif()
if(DDA_DEFAULT_SOLVER_LDLT)
  target_compile_definitions(dda PRIVATE DDA_DEFAULT_SOLVER_LDLT)
endif()
