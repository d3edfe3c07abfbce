# h2vtol::engine -- studies, field table, reports, audit (and later sampling, TBB runs, HDF5, NLopt).
add_library(h2vtol_engine
  src/fields.cpp
  src/study.cpp
  src/report.cpp
  src/audit.cpp
  src/json.cpp
)
add_library(h2vtol::engine ALIAS h2vtol_engine)
target_include_directories(h2vtol_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(h2vtol_engine PUBLIC cxx_std_20)
target_compile_definitions(h2vtol_engine PUBLIC H2VTOL_VERSION="${PROJECT_VERSION}")
target_link_libraries(h2vtol_engine
  PUBLIC h2vtol::models tomlplusplus::tomlplusplus
  PRIVATE h2vtol_warnings TBB::tbb HDF5::HDF5 Boost::headers ${H2VTOL_NLOPT})

add_executable(h2vtol cli/main.cpp)
target_link_libraries(h2vtol PRIVATE h2vtol::engine CLI11::CLI11 h2vtol_warnings)
