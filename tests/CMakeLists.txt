find_package(GTest REQUIRED)
include(GoogleTest)

# h2vtol_test(name): one gtest file tests/<name>.cpp.
function(h2vtol_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE h2vtol::engine GTest::gtest_main h2vtol_warnings)
  target_compile_definitions(${name} PRIVATE
    H2VTOL_EXE="$<TARGET_FILE:h2vtol>"
    H2VTOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} h2vtol)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

h2vtol_test(test_study)
h2vtol_test(test_cli)
h2vtol_test(test_audit)
h2vtol_test(test_atmosphere_rotor)
h2vtol_test(test_wing_fuel_cell)
h2vtol_test(test_mission_sizing)
h2vtol_test(test_statistics)
h2vtol_test(test_distributions)
h2vtol_test(test_run)
h2vtol_test(test_dynamics)
h2vtol_test(test_allocation)
h2vtol_test(test_trim)
h2vtol_test(test_linearize)
h2vtol_test(test_aircraft_dynamics)
target_link_libraries(test_run PRIVATE HDF5::HDF5)

# The results file read by h5py, pandas and h5dump alone (Debian's /usr/bin/python3).
add_test(NAME hdf5_readback_h5py_pandas_h5dump
  COMMAND sh -c "rm -f \"$1\" && \"$0\" run \"$2\" --samples 5000 --out \"$1\" > /dev/null && /usr/bin/python3 \"$3\" \"$1\""
          $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/readback.h5
          ${PROJECT_SOURCE_DIR}/studies/baseline.toml ${CMAKE_CURRENT_SOURCE_DIR}/read_results.py)

# Designs kept under version control are tests: each study's [expect] must hold (exit 5 if not).
add_test(NAME study_expectations_baseline
  COMMAND $<TARGET_FILE:h2vtol> run ${PROJECT_SOURCE_DIR}/studies/baseline.toml --no-write)
