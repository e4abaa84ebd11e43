# ---- unit tests of the physics (no LAMMPS) ----------------------------------
find_package(GTest REQUIRED)
include(GoogleTest)
# one executable for each tests/unit/test_*.cpp
file(GLOB _unittests ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
foreach(_u ${_unittests})
  get_filename_component(_name ${_u} NAME_WE)
  add_executable(${_name} ${_u})
  target_include_directories(${_name} PRIVATE ${CMAKE_SOURCE_DIR}/src/PAIR_CAPILLARY)
  target_link_libraries(${_name} PRIVATE GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${_name} TEST_PREFIX "unit.")
endforeach()

# ---- deck tests: LAMMPS with the plugin loaded ------------------------------
if(EXISTS /usr/bin/python3)
  set(CAP_PYTHON /usr/bin/python3)    # Debian's, which has numpy and matplotlib
else()
  find_program(CAP_PYTHON python3 REQUIRED)
endif()
find_program(CAP_MPIRUN mpirun)
set(CAPILLARY_COMPILED_IN_LMP "" CACHE FILEPATH "lmp with CAPILLARY compiled in (tools/lammps/build-compiled-in.sh)")
if(NOT LAMMPS_BINARY)
  message(WARNING "LAMMPS_BINARY not set: the deck tests are not registered")
  return()
endif()
set(_env "CAPILLARY_LMP=${LAMMPS_BINARY}" "CAPILLARY_PLUGIN=$<TARGET_FILE:capillaryplugin>"
         "CAPILLARY_MPIRUN=${CAP_MPIRUN}"
         "CAPILLARY_LAWVALUES=$<TARGET_FILE:capillary_law_values>" "CAPILLARY_SOURCE=${CMAKE_SOURCE_DIR}"
         "CAPILLARY_LAMMPS_SRC=${LAMMPS_HEADER_DIR}" "CAPILLARY_BUILD_DIR=${CMAKE_BINARY_DIR}")
file(GLOB _decktests ${CMAKE_CURRENT_SOURCE_DIR}/decks/test_*.py)
foreach(_t ${_decktests})
  get_filename_component(_name ${_t} NAME_WE)
  string(REGEX REPLACE "^test_" "" _short ${_name})
  # run_module.py exits 77 when a test of the module skipped (ctest: "Skipped", not
  # "Passed"); with CAPILLARY_REQUIRE=1 an unlisted skip fails (tests/expected-skips.txt)
  add_test(NAME deck.${_short} COMMAND ${CAP_PYTHON} run_module.py ${_name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/decks)
  set_tests_properties(deck.${_short} PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 1200
                       SKIP_RETURN_CODE 77)
endforeach()
if(CAPILLARY_COMPILED_IN_LMP)
  set_tests_properties(deck.compiled_in PROPERTIES ENVIRONMENT
    "${_env};CAPILLARY_COMPILED_IN_LMP=${CAPILLARY_COMPILED_IN_LMP}")
endif()
