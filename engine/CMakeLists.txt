# h2vtol::engine -- studies and the field table, reports, the audit, distributions and samplers,
# TBB runs, HDF5 results (and later NLopt).
add_library(h2vtol_engine
  src/fields.cpp
  src/study.cpp
  src/report.cpp
  src/audit.cpp
  src/json.cpp
  src/statistics.cpp
  src/distributions.cpp
  src/sampling.cpp
  src/evaluate.cpp
  src/h5file.cpp
  src/run.cpp
  src/flight.cpp
  src/optimize_spec.cpp
  src/optimize.cpp
  src/optimize_report.cpp
)
add_library(h2vtol::engine ALIAS h2vtol_engine)
target_include_directories(h2vtol_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(h2vtol_engine PUBLIC cxx_std_20)
target_compile_definitions(h2vtol_engine PUBLIC H2VTOL_VERSION="${PROJECT_VERSION}")
target_link_libraries(h2vtol_engine
  PUBLIC h2vtol::models tomlplusplus::tomlplusplus TBB::tbb Boost::headers
  PRIVATE h2vtol_warnings HDF5::HDF5 ${H2VTOL_NLOPT})

add_executable(h2vtol cli/main.cpp cli/optimize_command.cpp)
target_link_libraries(h2vtol PRIVATE h2vtol::engine CLI11::CLI11 h2vtol_warnings)
