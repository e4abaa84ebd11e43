# CAPILLARY: wet granular contacts for LAMMPS, built as a plugin.
#
#   cmake -S . -B build [-DLAMMPS_SOURCE_DIR=/path/to/lammps] && cmake --build build
#
# Without LAMMPS_SOURCE_DIR, LAMMPS 4 Jul 2026 (Debian unstable's source package;
# -D CAPILLARY_LAMMPS_VERSION=2025|2021 for the others) is fetched and built once by
# tools/lammps/setup-lammps.sh and cached outside this tree (~/.cache/capillary, or
# $CAPILLARY_CACHE).
#
#   cmake --install build --prefix DIR   installs DIR/lib/lammps/plugins/capillaryplugin.so
#   and DIR/share/lammps/potentials/liquids.capillary (see doc/versions.md)
cmake_minimum_required(VERSION 3.16)
project(capillary VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "Use a separate build directory: cmake -S . -B build")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# LAMMPS requires C++17 since 2023 (lmptype.h); older trees build with it too
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# ---- the LAMMPS tree -------------------------------------------------------
set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS source tree (top level or its src/)")
set(LAMMPS_BINARY "" CACHE FILEPATH "lmp executable of that tree, for the tests")
set(CAPILLARY_LAMMPS_VERSION "2026" CACHE STRING
    "LAMMPS fetched when LAMMPS_SOURCE_DIR is not given: 2026, 2025 or 2021")
if(NOT LAMMPS_SOURCE_DIR)
  if(DEFINED ENV{CAPILLARY_CACHE})
    set(_cache "$ENV{CAPILLARY_CACHE}")
  else()
    set(_cache "$ENV{HOME}/.cache/capillary")
  endif()
  message(STATUS "No LAMMPS_SOURCE_DIR: using LAMMPS ${CAPILLARY_LAMMPS_VERSION} "
                 "from Debian's source package (tools/lammps/setup-lammps.sh)")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env LAMMPS_VERSION=${CAPILLARY_LAMMPS_VERSION}
                  bash ${CMAKE_SOURCE_DIR}/tools/lammps/setup-lammps.sh RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "tools/lammps/setup-lammps.sh failed")
  endif()
  file(STRINGS "${_cache}/lammps-${CAPILLARY_LAMMPS_VERSION}.env" _env)
  foreach(_line ${_env})
    if(_line MATCHES "^LAMMPS_SOURCE_DIR=(.*)$")
      set(LAMMPS_SOURCE_DIR "${CMAKE_MATCH_1}" CACHE PATH "" FORCE)
    elseif(_line MATCHES "^LMP=(.*)$")
      set(LAMMPS_BINARY "${CMAKE_MATCH_1}" CACHE FILEPATH "" FORCE)
    endif()
  endforeach()
endif()
if(EXISTS "${LAMMPS_SOURCE_DIR}/src/lammps.h")
  set(LAMMPS_HEADER_DIR "${LAMMPS_SOURCE_DIR}/src")
elseif(EXISTS "${LAMMPS_SOURCE_DIR}/lammps.h")
  set(LAMMPS_HEADER_DIR "${LAMMPS_SOURCE_DIR}")
else()
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} holds no src/lammps.h")
endif()
if(NOT EXISTS "${LAMMPS_HEADER_DIR}/GRANULAR/pair_granular.h"
   AND NOT EXISTS "${LAMMPS_HEADER_DIR}/pair_granular.h")
  message(FATAL_ERROR "LAMMPS tree has no GRANULAR package sources (pair_granular.h)")
endif()
file(STRINGS "${LAMMPS_HEADER_DIR}/version.h" _ver REGEX "LAMMPS_VERSION ")
message(STATUS "LAMMPS headers: ${LAMMPS_HEADER_DIR} (${_ver})")

# MPI, OpenMP and integer sizes must match the host LAMMPS: reuse the settings
# logic that LAMMPS ships for plugins (examples/plugins/LAMMPSInterfaceCXX.cmake)
get_filename_component(_top "${LAMMPS_HEADER_DIR}/.." ABSOLUTE)
if(EXISTS "${_top}/examples/plugins/LAMMPSInterfaceCXX.cmake")
  list(APPEND CMAKE_MODULE_PATH "${_top}/examples/plugins")
  include(CheckIncludeFileCXX)
  include(LAMMPSInterfaceCXX)
else()
  message(FATAL_ERROR "${_top}/examples/plugins/LAMMPSInterfaceCXX.cmake not found")
endif()

# ---- the plugin ---------------------------------------------------------------
file(GLOB CAPILLARY_SOURCES ${CMAKE_SOURCE_DIR}/src/PAIR_CAPILLARY/*.cpp)
add_library(capillaryplugin MODULE ${CAPILLARY_SOURCES})
target_include_directories(capillaryplugin PRIVATE ${CMAKE_SOURCE_DIR}/src/PAIR_CAPILLARY
                           ${LAMMPS_HEADER_DIR}/GRANULAR)
target_link_libraries(capillaryplugin PRIVATE lammps)
# differences between LAMMPS versions are detected in the code itself
# (src/PAIR_CAPILLARY/capillary_lammps_compat.h), so that the compiled-in build
# needs no definitions from here
set_target_properties(capillaryplugin PROPERTIES PREFIX "" LINK_FLAGS "-rdynamic")
target_compile_options(capillaryplugin PRIVATE -Wall -Wextra -Wno-unused-parameter)

# ---- install, as LAMMPS's own plugins are: LAMMPS_PLUGIN_PATH=<prefix>/lib/lammps/plugins
# makes LAMMPS (since 2022) load it at start-up; LAMMPS_POTENTIALS=<prefix>/share/lammps/potentials
# finds the liquids file
install(TARGETS capillaryplugin LIBRARY DESTINATION lib/lammps/plugins)
install(FILES ${CMAKE_SOURCE_DIR}/potentials/liquids.capillary DESTINATION share/lammps/potentials)

# ---- pure-physics tools (no LAMMPS) -------------------------------------------
add_executable(capillary_law_values tools/checks/capillary_law_values.cpp)
target_include_directories(capillary_law_values PRIVATE ${CMAKE_SOURCE_DIR}/src/PAIR_CAPILLARY)
option(CAPILLARY_BENCH "Build bench/laws_error_cost" ON)
if(CAPILLARY_BENCH)
  add_executable(laws_error_cost bench/laws_error_cost.cpp)
  target_include_directories(laws_error_cost PRIVATE ${CMAKE_SOURCE_DIR}/src/PAIR_CAPILLARY)
endif()

# ---- tests -------------------------------------------------------------------
option(CAPILLARY_TESTS "Build and register the tests" ON)
if(CAPILLARY_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
