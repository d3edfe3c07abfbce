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
