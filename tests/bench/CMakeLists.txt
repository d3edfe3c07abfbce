find_package(benchmark REQUIRED)
add_executable(h2vtol_bench_sizing bench_sizing.cpp)
target_link_libraries(h2vtol_bench_sizing PRIVATE h2vtol::engine benchmark::benchmark h2vtol_warnings)
