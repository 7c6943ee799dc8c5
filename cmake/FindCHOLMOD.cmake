# SPDX-License-Identifier: MIT
# FindCHOLMOD: CHOLMOD (SuiteSparse) as the imported target CHOLMOD::CHOLMOD, for SuiteSparse
# releases that install no CMake package of their own (Debian 12's 5.12). It carries the
# headers, libcholmod, libsuitesparseconfig and the BLAS and LAPACK under them, which the
# engine's own supernodal factorisation calls too.
#
# Sets CHOLMOD_FOUND, CHOLMOD_INCLUDE_DIR, CHOLMOD_LIBRARY, and CHOLMOD_VERSION (with
# CHOLMOD_VERSION_MAJOR, _MINOR, _PATCH) read from the header's CHOLMOD_MAIN_VERSION,
# CHOLMOD_SUB_VERSION and CHOLMOD_SUBSUB_VERSION (cholmod_core.h in CHOLMOD 3, cholmod.h later).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)
unset(CHOLMOD_VERSION)
if(CHOLMOD_INCLUDE_DIR)
  foreach(_cholmod_header cholmod_core.h cholmod.h)
    if(NOT DEFINED CHOLMOD_VERSION AND EXISTS "${CHOLMOD_INCLUDE_DIR}/${_cholmod_header}")
      file(STRINGS "${CHOLMOD_INCLUDE_DIR}/${_cholmod_header}" _cholmod_version_lines
           REGEX "^#[ \t]*define[ \t]+CHOLMOD_(MAIN|SUB|SUBSUB)_VERSION[ \t]+[0-9]+")
      foreach(_part MAIN SUB SUBSUB)
        string(REGEX MATCH "CHOLMOD_${_part}_VERSION[ \t]+([0-9]+)" _match "${_cholmod_version_lines}")
        set(_cholmod_${_part} "${CMAKE_MATCH_1}")
      endforeach()
      if(NOT _cholmod_MAIN STREQUAL "" AND NOT _cholmod_SUB STREQUAL "" AND NOT _cholmod_SUBSUB STREQUAL "")
        set(CHOLMOD_VERSION_MAJOR ${_cholmod_MAIN})
        set(CHOLMOD_VERSION_MINOR ${_cholmod_SUB})
        set(CHOLMOD_VERSION_PATCH ${_cholmod_SUBSUB})
        set(CHOLMOD_VERSION "${_cholmod_MAIN}.${_cholmod_SUB}.${_cholmod_SUBSUB}")
      endif()
    endif()
  endforeach()
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR CHOLMOD_VERSION
                                  VERSION_VAR CHOLMOD_VERSION)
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
