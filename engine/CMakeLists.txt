# h2vtol::engine -- the engine in layers, one target per folder, each depending only on those
# below it (tests/tools/check_layers.py checks the includes):
#   uq (distributions, samplers, copula, statistics)
#   -> study (study files, the field table, [optimize], output names)
#   -> evaluation (sized designs, criteria, per-kind sample kernels, the 6-DOF analyses, audit)
#   -> exec (the sample loop, run, optimize)
#   -> io (HDF5 files, JSON writer) -> report (text, JSON and HTML reports) -> cli (the h2vtol tool).
# h2vtol::engine is all of them.

# h2vtol_engine_layer(name sources...): one layer's library, h2vtol::<name>.
function(h2vtol_engine_layer name)
  add_library(h2vtol_${name} ${ARGN})
  add_library(h2vtol::${name} ALIAS h2vtol_${name})
  set_target_properties(h2vtol_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME h2vtol_${name})
  target_include_directories(h2vtol_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${name}/include> $<INSTALL_INTERFACE:include>)
  target_compile_features(h2vtol_${name} PUBLIC cxx_std_20)
  target_link_libraries(h2vtol_${name} PRIVATE $<BUILD_INTERFACE:h2vtol_warnings>)
endfunction()

h2vtol_engine_layer(uq uq/src/distributions.cpp uq/src/statistics.cpp uq/src/sampler.cpp
                    uq/src/copula.cpp uq/src/iman_conover.cpp uq/src/sensitivity.cpp
                    uq/src/rare_event.cpp)
target_link_libraries(h2vtol_uq PUBLIC h2vtol::models h2vtol::numerics TBB::tbb Boost::headers
                      PRIVATE ${H2VTOL_NLOPT})

h2vtol_engine_layer(study study/src/study.cpp study/src/fields.cpp study/src/optimize_spec.cpp
                    study/src/outputs.cpp study/src/section_keys.cpp)
target_link_libraries(h2vtol_study PUBLIC h2vtol::uq PRIVATE $<BUILD_INTERFACE:tomlplusplus::tomlplusplus>)
target_compile_definitions(h2vtol_study PUBLIC H2VTOL_VERSION="${PROJECT_VERSION}")

h2vtol_engine_layer(evaluation evaluation/src/criteria.cpp evaluation/src/design.cpp
                    evaluation/src/sample.cpp evaluation/src/study_sampler.cpp
                    evaluation/src/kernels.cpp evaluation/src/reliability_batch.cpp evaluation/src/design_space_batch.cpp evaluation/src/analyses.cpp evaluation/src/audit.cpp
                    evaluation/src/hover_split.cpp evaluation/src/motor_failure_cases.cpp)
target_link_libraries(h2vtol_evaluation PUBLIC h2vtol::study)
set_source_files_properties(evaluation/src/reliability_batch.cpp evaluation/src/design_space_batch.cpp PROPERTIES COMPILE_OPTIONS "${H2VTOL_BATCH_FLAGS}")

h2vtol_engine_layer(exec exec/src/sample_loop.cpp exec/src/distribution.cpp exec/src/run.cpp exec/src/optimize.cpp
                    exec/src/sensitivity_run.cpp exec/src/rare_event_run.cpp exec/src/progress.cpp
                    exec/src/eval_points.cpp)
target_link_libraries(h2vtol_exec PUBLIC h2vtol::evaluation PRIVATE ${H2VTOL_NLOPT})

h2vtol_engine_layer(io io/src/output_path.cpp io/src/h5file.cpp io/src/json.cpp io/src/results_file.cpp
                    io/src/optimize_file.cpp io/src/history_file.cpp io/src/sensitivity_file.cpp io/src/inputs_file.cpp
                    io/src/run_analysis_file.cpp io/src/rare_event_file.cpp io/src/points_file.cpp
                    io/src/merge_file.cpp io/src/export_file.cpp
                    io/src/h5_reader.cpp io/src/file_kind.cpp)
target_link_libraries(h2vtol_io PUBLIC h2vtol::exec PRIVATE HDF5::HDF5)

h2vtol_engine_layer(report report/src/format.cpp report/src/sizing_report.cpp
                    report/src/flight_report.cpp report/src/landing_report.cpp report/src/run_report.cpp
                    report/src/optimize_report.cpp report/src/audit_report.cpp
                    report/src/analysis_report.cpp report/src/sensitivity_report.cpp report/src/run_analysis.cpp
                    report/src/rare_event_report.cpp report/src/svg_plot.cpp report/src/html_report.cpp
                    report/src/file_report.cpp report/src/file_report_run.cpp)
target_link_libraries(h2vtol_report PUBLIC h2vtol::io)

add_library(h2vtol_engine INTERFACE)
add_library(h2vtol::engine ALIAS h2vtol_engine)
set_target_properties(h2vtol_engine PROPERTIES EXPORT_NAME engine)
target_link_libraries(h2vtol_engine INTERFACE h2vtol::report)

add_executable(h2vtol cli/main.cpp cli/cli_common.cpp cli/optimize_command.cpp cli/analyze_run_command.cpp
               cli/rare_event_command.cpp cli/eval_command.cpp cli/merge_command.cpp cli/export_command.cpp
               cli/report_command.cpp)
target_link_libraries(h2vtol PRIVATE h2vtol::engine CLI11::CLI11 h2vtol_warnings)

# The MPI layer (H2VTOL_MPI): the ranks' side of a run, for the h2vtol tool only (the installed
# libraries stay MPI-free).
if(H2VTOL_MPI)
  h2vtol_engine_layer(mpi mpi/src/session.cpp)
  target_link_libraries(h2vtol_mpi PUBLIC h2vtol::exec MPI::MPI_CXX)
  target_link_libraries(h2vtol PRIVATE h2vtol_mpi)
  target_compile_definitions(h2vtol PRIVATE H2VTOL_WITH_MPI=1)
endif()

add_subdirectory(python)
