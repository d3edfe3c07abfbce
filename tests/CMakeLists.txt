find_package(GTest REQUIRED)
include(GoogleTest)

# The tests mirror the layers: tests/models (linked to h2vtol::models only: the physics and the
# numerics stand alone), tests/engine (the engine's libraries), tests/cli (the h2vtol executable,
# run as a user would). Shared helpers are in tests/support.
# h2vtol_test_suite(layer files...): one gtest executable per layer, h2vtol_tests_<layer>, of
# the files tests/<layer>/<file>.cpp (one executable rather than one per file: each link of the
# Release build runs GCC's LTO over everything it links, so 23 links cost more than the tests'
# own compilation).
function(h2vtol_test_suite layer)
  set(sources)
  foreach(f ${ARGN})
    list(APPEND sources ${layer}/${f}.cpp)
  endforeach()
  set(name h2vtol_tests_${layer})
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE GTest::gtest_main h2vtol_warnings)
  if(layer STREQUAL "models")
    target_link_libraries(${name} PRIVATE h2vtol::models)
  else()
    target_link_libraries(${name} PRIVATE h2vtol::engine HDF5::HDF5)
    target_compile_definitions(${name} PRIVATE H2VTOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  if(layer STREQUAL "cli")
    target_compile_definitions(${name} PRIVATE H2VTOL_EXE="$<TARGET_FILE:h2vtol>")
    add_dependencies(${name} h2vtol)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

h2vtol_test_suite(models test_atmosphere_rotor test_wing_fuel_cell test_mission_sizing test_components
                  test_analysis
                  test_dynamics test_allocation test_trim test_linearize test_aircraft_dynamics
                  test_wind test_transition test_controls test_transition_criteria test_thrust_capacity
                  test_motor_failure
                  test_back_transition)
h2vtol_test_suite(engine test_study test_defaults test_audit test_statistics test_distributions test_inverse_cdf
                  test_run test_distribution test_reliability_batch test_design_space_batch test_sampler test_counter_rng test_flight test_optimize
                  test_criteria test_readme_numbers test_sensitivity test_rare_event test_sensitivity_run
                  test_rare_event_run test_progress test_svg_plot test_hover_split)
h2vtol_test_suite(cli test_cli test_cli_flight test_cli_optimize test_cli_faults test_cli_analyze
                  test_cli_rare_event)

# The results file read by h5py, pandas and h5dump alone (Debian's /usr/bin/python3).
add_test(NAME hdf5_readback_h5py_pandas_h5dump
  COMMAND sh -c "rm -f \"$1\" && \"$0\" run \"$2\" --samples 5000 --out \"$1\" > /dev/null && /usr/bin/python3 \"$3\" \"$1\""
          $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/readback.h5
          ${PROJECT_SOURCE_DIR}/studies/baseline.toml ${CMAKE_CURRENT_SOURCE_DIR}/cli/read_results.py)

# The same for a file of run --no-inputs --float32 (constant columns as fill values).
add_test(NAME hdf5_readback_no_inputs_float32
  COMMAND sh -c "rm -f \"$1\" && \"$0\" run \"$2\" --samples 5000 --no-inputs --float32 --out \"$1\" > /dev/null && /usr/bin/python3 \"$3\" \"$1\""
          $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/readback_no_inputs_float32.h5
          ${PROJECT_SOURCE_DIR}/studies/baseline.toml ${CMAKE_CURRENT_SOURCE_DIR}/cli/read_results.py)

# Issue 13: run --no-inputs with `h2vtol inputs` (every kind with inputs, bit for bit), --float32
# (the double run rounded), constant columns read back whole, resume with both, the refusals.
add_test(NAME run_storage_options
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/storage_options.py $<TARGET_FILE:h2vtol>)
set_tests_properties(run_storage_options PROPERTIES TIMEOUT 900)

# Issue 14: the analysis file of `h2vtol analyze-run` read by h5py alone (shapes, names, finite).
add_test(NAME analyze_run_h5py_readback
  COMMAND sh -c "rm -f \"$1\" \"$2\" && \"$0\" run \"$3\" --samples 5000 --out \"$1\" > /dev/null && \"$0\" analyze-run \"$1\" --out \"$2\" > /dev/null && /usr/bin/python3 \"$4\" \"$2\""
          $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/analyze_readback.h5
          ${CMAKE_CURRENT_BINARY_DIR}/analyze_readback.analysis.h5
          ${PROJECT_SOURCE_DIR}/studies/baseline.toml ${CMAKE_CURRENT_SOURCE_DIR}/cli/read_analysis.py)

# Issue 15: `run --json` (the summary as one JSON object on stdout, every other line on stderr)
# carries the numbers of the file's /summary, for a Monte Carlo and a Sobol (replicates) run.
foreach(sampler monte_carlo sobol)
  add_test(NAME run_json_matches_the_file_${sampler}
    COMMAND sh -c "rm -f \"$1\" \"$1.json\" && \"$0\" run \"$2\" --samples 8192 --set study.sampler=$4 --out \"$1\" --json > \"$1.json\" && /usr/bin/python3 \"$3\" \"$1.json\" \"$1\""
            $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/run_json_${sampler}.h5
            ${PROJECT_SOURCE_DIR}/studies/baseline.toml ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run_json.py ${sampler})
endforeach()

# Issue 14: a sensitivity study's file (Sobol indices) read by h5py alone, and its --json.
add_test(NAME sensitivity_h5py_and_json
  COMMAND sh -c "rm -f \"$1\" && \"$0\" run \"$2\" --set study.samples=1024 --set sensitivity.bootstrap=100 --out \"$1\" > /dev/null && /usr/bin/python3 \"$3\" \"$1\" && \"$0\" run \"$2\" --set study.samples=256 --set sensitivity.bootstrap=100 --no-write --json | /usr/bin/python3 -c \"import json, sys; j = json.load(sys.stdin); assert j['kind'] == 'sensitivity' and 'limit_state' in j['outputs'], j\" && ! \"$0\" run \"$2\" --chunk 8 --no-write 2> /dev/null"
          $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/sensitivity.h5
          ${PROJECT_SOURCE_DIR}/studies/baseline_sensitivity.toml ${CMAKE_CURRENT_SOURCE_DIR}/cli/read_sensitivity.py)

# Issue 14: the rare-event results file (h2vtol run, study.estimator form / subset) read by h5py.
foreach(estimator form subset)
  add_test(NAME rare_event_h5py_readback_${estimator}
    COMMAND sh -c "rm -f \"$1\" && \"$0\" run \"$2\" --set study.estimator=$4 --out \"$1\" > /dev/null && /usr/bin/python3 \"$3\" \"$1\" $4"
            $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/rare_event_${estimator}.h5
            ${PROJECT_SOURCE_DIR}/studies/baseline_rare.toml ${CMAKE_CURRENT_SOURCE_DIR}/cli/read_rare_event.py
            ${estimator})
endforeach()

# The transition time history read by h5py, numpy and h5dump alone.
add_test(NAME hdf5_simulate_h5py_h5dump
  COMMAND sh -c "rm -f \"$1\" && \"$0\" simulate \"$2\" --out \"$1\" --set transition.step_s=0.005 > /dev/null && /usr/bin/python3 \"$3\" \"$1\""
          $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/simulate.h5
          ${PROJECT_SOURCE_DIR}/studies/seed_example.toml ${CMAKE_CURRENT_SOURCE_DIR}/cli/read_simulation.py)

# Issue 15: `h2vtol eval` on the points of a finished run reproduces its rows bit for bit (the
# batch path of reliability, design_space; the 6-DOF transition with its per-sample turbulence;
# 6 transition samples cannot demonstrate its [expect], so that run exits 5 and the file counts).
# (kind, study, samples, --set): the run's exit code is not checked (6 transition samples exit 5),
# the script fails on a missing file.
foreach(case "reliability;baseline.toml;3000;study.seed=20261214"
             "design_space;design_space.toml;2000;study.seed=20261214"
             "transition;transition.toml;6;transition.step_s=0.01")
  list(GET case 0 kind)
  list(GET case 1 study)
  list(GET case 2 samples)
  list(GET case 3 set)
  add_test(NAME eval_reproduces_a_run_${kind}
    COMMAND sh -c "rm -f \"$1\"; \"$0\" run \"$2\" --samples $5 --set $6 --out \"$1\" > /dev/null 2>&1; /usr/bin/python3 \"$3\" \"$0\" \"$2\" \"$1\" \"$4\" --set $6"
            $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/eval_${kind}.h5
            ${PROJECT_SOURCE_DIR}/studies/${study} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_eval.py
            ${CMAKE_CURRENT_BINARY_DIR} ${samples} ${set})
endforeach()

# Issue 15: `optimize --json` carries the numbers of the optimize file (exit 0 or 3: feasible or not).
add_test(NAME optimize_json_matches_the_file
  COMMAND sh -c "rm -f \"$1\" \"$1.json\"; \"$0\" optimize \"$2\" --quiet --samples 500 --max-evaluations 20 --check-samples 2000 --check-seeds 2 --out \"$1\" --json > \"$1.json\"; rc=$?; { [ $rc -eq 0 ] || [ $rc -eq 3 ]; } && /usr/bin/python3 \"$3\" \"$1.json\" \"$1\""
          $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/optimize_json.h5
          ${PROJECT_SOURCE_DIR}/studies/robust_design.toml ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_optimize_json.py)

# The optimize file read by h5py and h5dump alone.
add_test(NAME optimize_hdf5_readback_h5py_h5dump
  COMMAND sh -c "rm -f \"$1\"; \"$0\" optimize \"$2\" --quiet --samples 1000 --max-evaluations 60 --check-samples 5000 --out \"$1\" > /dev/null; rc=$?; [ $rc -eq 0 ] || [ $rc -eq 3 ] && /usr/bin/python3 \"$3\" \"$1\""
          $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/optimize_readback.h5
          ${PROJECT_SOURCE_DIR}/studies/robust_design.toml ${CMAKE_CURRENT_SOURCE_DIR}/cli/read_optimize.py)

# Issue 15: `h2vtol report` on every file kind (run of each study kind and sampler, --no-inputs
# --float32, optimize, simulate, sensitivity, the rare-event estimators, analyze-run, inputs),
# each page well-formed XML and rendered by headless Chromium (Debian package chromium, which
# .ci/setup installs) without a console message; a truncated, foreign, text, .partial, unfinished
# or unknown-version file refused with exit 2 naming it.
add_test(NAME report_pages_render
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/report_pages.py $<TARGET_FILE:h2vtol>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(report_pages_render PROPERTIES TIMEOUT 900)

# Issue 11: the bad-input corpus (exit code and message of each case; no crash, hang or NaN),
# its generated range cases kept current with the field table, and every field at both ends of
# its range through size, trim, stability, run and simulate with every number finite.
add_test(NAME bad_input_corpus
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_bad_inputs.py $<TARGET_FILE:h2vtol>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_studies)
add_test(NAME bad_input_range_cases_current
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/make_range_cases.py $<TARGET_FILE:h2vtol>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_studies --check)
add_test(NAME field_ends_sweep_finite
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/sweep_field_ends.py $<TARGET_FILE:h2vtol>
          ${PROJECT_SOURCE_DIR})

# Issue 11: SIGINT, SIGTERM and SIGKILL at a random block of every study kind, then
# `run --resume`: the finished file equals the uninterrupted run's; the refusals around it.
add_test(NAME run_interrupted_and_resumed
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_faults.py $<TARGET_FILE:h2vtol>)
set_tests_properties(run_interrupted_and_resumed PROPERTIES TIMEOUT 900)

# The engine's layers: every include points down (numerics < models < uq < study < evaluation
# < exec < io < report < cli), and no include cycle.
add_test(NAME layers_include_downward_only
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})

# Issue 15, 7g: .ci/setup with a package missing, as root (--check) and as a user (nobody, by
# setpriv when ctest runs as root), prints the apt-get line to run and exits 1 without building.
add_test(NAME ci_setup_names_the_apt_get_line
  COMMAND sh -c "out=$(H2VTOL_SETUP_EXTRA=h2vtol-no-such-package bash \"$0/.ci/setup\" --check 2>&1); [ $? -eq 1 ] && echo \"$out\" | grep -q 'apt-get install -y --no-install-recommends h2vtol-no-such-package' || { echo \"$out\"; exit 1; }; if [ $(id -u) -eq 0 ]; then user='setpriv --reuid=65534 --regid=65534 --clear-groups'; else user=''; fi; out=$($user env H2VTOL_SETUP_EXTRA=h2vtol-no-such-package bash \"$0/.ci/setup\" 2>&1); [ $? -eq 1 ] && echo \"$out\" | grep -q 'not root' && echo \"$out\" | grep -q 'apt-get install -y --no-install-recommends h2vtol-no-such-package' || { echo \"$out\"; exit 1; }"
          ${PROJECT_SOURCE_DIR})

# Designs kept under version control are tests: each study's [expect] must hold (exit 5 if not).
add_test(NAME study_expectations_baseline
  COMMAND $<TARGET_FILE:h2vtol> run ${PROJECT_SOURCE_DIR}/studies/baseline.toml --no-write)

# Issue 15, 8: README's "Your first study in five minutes" prints what this build prints.
add_test(NAME readme_walkthrough
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_walkthrough.py $<TARGET_FILE:h2vtol>
          ${PROJECT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_BINARY_DIR}/readme_walkthrough)

# The transition study's [expect] on a 300-sample run (the study's own 2000 are for h2vtol run).
add_test(NAME study_expectations_transition
  COMMAND $<TARGET_FILE:h2vtol> run ${PROJECT_SOURCE_DIR}/studies/transition.toml --samples 300 --no-write)

# --- install + find_package consumer ------------------------------------------------------
# Installs this build into a prefix inside the build tree, configures tests/consumer against it
# with find_package(h2vtol CONFIG), builds it and runs it (it sizes the seed example through
# h2vtol::engine and checks it against h2vtol::models). Its own folders, so safe with ctest -j.
add_test(NAME install_find_package_consumer
  COMMAND ${CMAKE_COMMAND}
          -DH2VTOL_BINARY_DIR=${PROJECT_BINARY_DIR}
          -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_find_package_consumer
          -DCONFIG=$<CONFIG>
          "-DGENERATOR=${CMAKE_GENERATOR}"
          -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -DPYTHON=$<$<TARGET_EXISTS:h2vtol_python>:${Python3_EXECUTABLE}>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(install_find_package_consumer PROPERTIES TIMEOUT 600)

# Issue 15, items 2 and 3: `run --range` shards joined by `h2vtol merge` equal one run (every
# kind, monte_carlo / sobol / latin_hypercube samplers, --no-inputs --compress), the merge's
# refusals, a shard interrupted and resumed; run --outputs, --failures-only and export --csv
# against the full file's values.
foreach(case reliability sobol design_space nested transition no_inputs refusals range_resume
        outputs failures_only export)
  add_test(NAME shards_merge_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/shards_merge.py $<TARGET_FILE:h2vtol>
            ${CMAKE_CURRENT_BINARY_DIR}/shards_merge_${case} ${case})
endforeach()

# --- MPI (engine/mpi, issue 17: a build with H2VTOL_MPI) ----------------------------------
# mpirun -np 2 and -np 3 over loopback give the one-process file; a killed or stopped rank ends
# the job in bounded time with a resumable file. Tests named mpi_*.
if(H2VTOL_MPI)
  foreach(case reliability design_space transition nested adaptive killed stopped refusals)
    add_test(NAME mpi_${case}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_runs.py $<TARGET_FILE:h2vtol>
              ${CMAKE_CURRENT_BINARY_DIR}/mpi_${case} ${case})
    set_tests_properties(mpi_${case} PROPERTIES TIMEOUT 600)
  endforeach()
  # The fault cases kill and stop ranks: one at a time, each only its own job's (by process tree).
  set_tests_properties(mpi_killed mpi_stopped PROPERTIES RESOURCE_LOCK mpi_faults)
endif()

# --- Python module (engine/python, issue 15 item 4) ---------------------------------------
# Debian's interpreter the module was built for (Python3_EXECUTABLE, /usr/bin/python3), the
# module from the build tree. Tests named python_*: .ci/sanitizers leaves them out of the ASan job.
if(TARGET h2vtol_python)
  set(H2VTOL_PYTHONPATH PYTHONPATH=$<TARGET_FILE_DIR:h2vtol_python>)
  # h2vtol.evaluate on the /inputs of a finished run equals its rows bit for bit (the run's exit
  # code is not checked: 4 transition samples cannot demonstrate its [expect]; the script fails
  # on a missing file).
  foreach(case "reliability;baseline.toml;500;study.seed=20261215"
               "design_space;design_space.toml;200;study.seed=20261215"
               "transition;transition.toml;4;transition.step_s=0.01")
    list(GET case 0 kind)
    list(GET case 1 study)
    list(GET case 2 samples)
    list(GET case 3 set)
    add_test(NAME python_evaluate_reproduces_a_run_${kind}
      COMMAND sh -c "rm -f \"$1\"; \"$0\" run \"$2\" --samples $6 --set $7 --out \"$1\" > /dev/null 2>&1; \"$3\" \"$4\" \"$0\" \"$2\" \"$1\" \"$5\" --set $7"
              $<TARGET_FILE:h2vtol> ${CMAKE_CURRENT_BINARY_DIR}/python_${kind}.h5
              ${PROJECT_SOURCE_DIR}/studies/${study} ${Python3_EXECUTABLE}
              ${CMAKE_CURRENT_SOURCE_DIR}/python/check_evaluate.py ${CMAKE_CURRENT_BINARY_DIR} ${samples} ${set})
    set_tests_properties(python_evaluate_reproduces_a_run_${kind} PROPERTIES ENVIRONMENT "${H2VTOL_PYTHONPATH}")
  endforeach()
  # size / analyze equal the tool's --json; InputError is a ValueError with the tool's message.
  add_test(NAME python_module_api_and_errors
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_module.py
            $<TARGET_FILE:h2vtol> ${PROJECT_SOURCE_DIR}/studies)
  # README's OpenTURNS example, run as it is printed there, and checked.
  add_test(NAME python_openturns_example
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_openturns_example.py
            ${PROJECT_SOURCE_DIR}/engine/python/examples/openturns_baseline.py ${PROJECT_SOURCE_DIR}/studies/baseline.toml)
  set_tests_properties(python_module_api_and_errors python_openturns_example PROPERTIES
                       ENVIRONMENT "${H2VTOL_PYTHONPATH}")
endif()

# Issue 16 item 4: the motor-failure Monte Carlo through `h2vtol run` (columns, summary, JSON,
# thread count and index reproducibility, bad [failure] values).
add_test(NAME motor_failure_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/motor_failure_run.py $<TARGET_FILE:h2vtol>
          ${PROJECT_SOURCE_DIR}/studies/motor_failure.toml ${PROJECT_SOURCE_DIR}/studies/transition.toml
          ${CMAKE_CURRENT_BINARY_DIR}/motor_failure_run)

# Issue 16 item 6: README's calm-air motor-out table (each motor in hover, transition, cruise)
# is what this build flies.
add_test(NAME motor_out_table_readme
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/motor_out_table.py $<TARGET_FILE:h2vtol>
          ${PROJECT_SOURCE_DIR}/studies/motor_failure.toml --check ${PROJECT_SOURCE_DIR}/README.md)
# ... and the back flight's (each motor in the back cruise hold, the back-transition, the landing).
add_test(NAME motor_out_back_table_readme
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/motor_out_table.py $<TARGET_FILE:h2vtol>
          ${PROJECT_SOURCE_DIR}/studies/motor_failure.toml --back --check ${PROJECT_SOURCE_DIR}/README.md)

# Issue 16 item 3: the back-transition and landing through the CLI (transition.phase, simulate,
# run's landing outputs).
add_test(NAME cli_back_transition
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/back_transition.py $<TARGET_FILE:h2vtol>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_back_transition_scratch)
# Issue 16 item 4: simulate --fail-rotor (the emergency landing, the outcome, the history, bad flags).
add_test(NAME cli_simulate_failure
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate_failure.py $<TARGET_FILE:h2vtol>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_simulate_failure_scratch)
