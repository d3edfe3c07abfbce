# h2vtol::numerics -- generic numerics with no physics in them: relaxed fixed-point iteration,
# safeguarded Newton, RK4 / Dormand-Prince integrators, linearisation by central differences,
# control allocation (pseudo-inverse and bounded least squares), random numbers and sample keys.
add_library(h2vtol_numerics
  src/allocation_4x5.cpp
  src/allocation_5x6.cpp
  src/allocation_4x6.cpp
  src/allocation_4x9.cpp
  src/allocation_5x9.cpp
  src/random.cpp
)
add_library(h2vtol::numerics ALIAS h2vtol_numerics)
# The allocator's three instantiations are the heaviest code of the project (~85 s of compiler
# time and 1.7 GB together): compiled to machine code once, not carried as LTO bytecode that
# every executable's link would optimise again. Results are the same bits (no fast-math, no FP
# contraction under -std=c++20); only inlining across this boundary is given up.
set_source_files_properties(src/allocation_4x5.cpp src/allocation_5x6.cpp src/allocation_4x6.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-lto")
# The nine-actuator sizes' stacked problem (13-14 x 9) takes Eigen's general matrix-vector
# kernel, where GCC 12 built for AVX-512 warns -Wuninitialized inside _mm512_extractf64x4_pd
# (the same false positive as GCC bug 105593, see the top-level CMakeLists.txt).
set(H2VTOL_ALLOCATION_9_OPTIONS -fno-lto)
if(H2VTOL_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND H2VTOL_ALLOCATION_9_OPTIONS -Wno-uninitialized)
endif()
set_source_files_properties(src/allocation_4x9.cpp src/allocation_5x9.cpp
                            PROPERTIES COMPILE_OPTIONS "${H2VTOL_ALLOCATION_9_OPTIONS}")
set_target_properties(h2vtol_numerics PROPERTIES EXPORT_NAME numerics)
target_include_directories(h2vtol_numerics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(h2vtol_numerics PUBLIC cxx_std_20)
target_link_libraries(h2vtol_numerics PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:h2vtol_warnings>)
