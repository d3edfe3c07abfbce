# Google Benchmark is optional: without it the benchmark targets are skipped, not an error.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found (libbenchmark-dev): skipping h2vtol_bench_sizing, "
                 "h2vtol_bench_transition and h2vtol_bench_sampler")
  return()
endif()
add_executable(h2vtol_bench_sizing bench_sizing.cpp)
target_link_libraries(h2vtol_bench_sizing PRIVATE h2vtol::engine benchmark::benchmark h2vtol_warnings)
add_executable(h2vtol_bench_transition bench_transition.cpp)
target_link_libraries(h2vtol_bench_transition PRIVATE h2vtol::engine benchmark::benchmark h2vtol_warnings)
add_executable(h2vtol_bench_sampler bench_sampler.cpp)
target_link_libraries(h2vtol_bench_sampler PRIVATE h2vtol::engine benchmark::benchmark h2vtol_warnings)
