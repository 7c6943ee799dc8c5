# SPDX-License-Identifier: MIT
# FindCHOLMOD: CHOLMOD (SuiteSparse) as the imported target CHOLMOD::CHOLMOD, for SuiteSparse
# releases that install no CMake package of their own (Debian 12's 5.12). It carries the
# headers, libcholmod, libsuitesparseconfig and the BLAS and LAPACK under them, which the
# engine's own supernodal factorisation calls too.
#
# Sets CHOLMOD_FOUND, CHOLMOD_INCLUDE_DIR, CHOLMOD_LIBRARY.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR)
if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  find_package(LAPACK REQUIRED)
  add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
  set(_cholmod_links LAPACK::LAPACK)
  if(SUITESPARSECONFIG_LIBRARY)
    list(PREPEND _cholmod_links "${SUITESPARSECONFIG_LIBRARY}")
  endif()
  set_property(TARGET CHOLMOD::CHOLMOD PROPERTY INTERFACE_LINK_LIBRARIES "${_cholmod_links}")
endif()
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY SUITESPARSECONFIG_LIBRARY)
