# Issue 13: the numpy port of the baseline and design-space studies (numpy_port.py) agrees with
# h2vtol: P(success), each failure mode's share and every output's mean within 4.5 combined
# standard errors on 200 000 samples each (a constant column to 1e-12), the nominal design's
# hydrogen to 1e-12. Needs no Google Benchmark: registered before the return below.
if(H2VTOL_BUILD_TESTS)
  add_test(NAME numpy_port_agrees_with_h2vtol
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_numpy_port.py $<TARGET_FILE:h2vtol>
            --samples 200000 --study baseline --study design_space)
  set_tests_properties(numpy_port_agrees_with_h2vtol PROPERTIES TIMEOUT 600)
endif()

# Google Benchmark is optional: without it the benchmark targets are skipped, not an error.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found (libbenchmark-dev): skipping h2vtol_bench_sizing, "
                 "h2vtol_bench_transition, h2vtol_bench_distributions and h2vtol_bench_sampler")
  return()
endif()
add_executable(h2vtol_bench_sizing bench_sizing.cpp)
target_link_libraries(h2vtol_bench_sizing PRIVATE h2vtol::engine benchmark::benchmark h2vtol_warnings)
add_executable(h2vtol_bench_transition bench_transition.cpp)
target_link_libraries(h2vtol_bench_transition PRIVATE h2vtol::engine benchmark::benchmark h2vtol_warnings)
add_executable(h2vtol_bench_distributions bench_distributions.cpp)
target_link_libraries(h2vtol_bench_distributions PRIVATE h2vtol::engine benchmark::benchmark h2vtol_warnings)
add_executable(h2vtol_bench_sampler bench_sampler.cpp)
target_link_libraries(h2vtol_bench_sampler PRIVATE h2vtol::engine benchmark::benchmark h2vtol_warnings)
add_executable(h2vtol_bench_statistics bench_statistics.cpp)
target_link_libraries(h2vtol_bench_statistics PRIVATE h2vtol::engine benchmark::benchmark h2vtol_warnings)
