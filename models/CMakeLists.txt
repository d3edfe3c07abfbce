# h2vtol::models -- pure physics of the seed document. No I/O, no threads, no TOML.
add_subdirectory(numerics)

add_library(h2vtol_models
  src/atmosphere.cpp
  src/rotor.cpp
  src/wing.cpp
  src/fuel_cell.cpp
  src/storage.cpp
  src/mass.cpp
  src/components.cpp
  src/mission.cpp
  src/mission_batch.cpp
  src/sizing.cpp
  src/sizing_batch.cpp
  src/analysis.cpp
  src/metrics.cpp
  src/validate.cpp
  src/rigid_body.cpp
  src/effectiveness.cpp
  src/trim.cpp
  src/authority.cpp
  src/controls.cpp
  src/aircraft_dynamics.cpp
  src/transition.cpp
  src/back_transition.cpp
  src/transition_criteria.cpp
  src/motor_failure.cpp
  src/failure_flight.cpp
  src/thrust_capacity.cpp
  src/wind.cpp
)
add_library(h2vtol::models ALIAS h2vtol_models)
set_source_files_properties(src/mission_batch.cpp src/sizing_batch.cpp PROPERTIES COMPILE_OPTIONS "${H2VTOL_BATCH_FLAGS}")
set_target_properties(h2vtol_models PROPERTIES EXPORT_NAME models)
target_include_directories(h2vtol_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(h2vtol_models PUBLIC cxx_std_20)
target_link_libraries(h2vtol_models PUBLIC h2vtol::numerics Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:h2vtol_warnings>)
