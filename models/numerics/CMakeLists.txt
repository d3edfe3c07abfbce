# h2vtol::numerics -- generic numerics with no physics in them: relaxed fixed-point iteration,
# safeguarded Newton, RK4 / Dormand-Prince integrators, linearisation by central differences,
# control allocation (pseudo-inverse and bounded least squares), random numbers and sample keys.
add_library(h2vtol_numerics
  src/allocation_4x5.cpp
  src/allocation_5x6.cpp
  src/allocation_4x6.cpp
  src/random.cpp
)
add_library(h2vtol::numerics ALIAS h2vtol_numerics)
set_target_properties(h2vtol_numerics PROPERTIES EXPORT_NAME numerics)
target_include_directories(h2vtol_numerics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(h2vtol_numerics PUBLIC cxx_std_20)
target_link_libraries(h2vtol_numerics PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:h2vtol_warnings>)
