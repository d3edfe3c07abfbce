# The ctest install_find_package_consumer (tests/CMakeLists.txt), run as
#   cmake -DH2VTOL_BINARY_DIR=<h2vtol build> -DCONSUMER_SOURCE_DIR=<this folder>
#         -DWORK_DIR=<a folder of this test's own> [-DCONFIG=Release] [-DGENERATOR=...]
#         [-DMAKE_PROGRAM=...] [-DCXX_COMPILER=...] -P run_consumer.cmake
# (a) installs the h2vtol build into WORK_DIR/prefix, (b) configures tests/consumer against it
# into WORK_DIR/build, (c) builds it and (d) runs it. Any step that fails fails the test.
cmake_minimum_required(VERSION 3.25)

foreach(var IN ITEMS H2VTOL_BINARY_DIR CONSUMER_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED CONFIG OR CONFIG STREQUAL "")
  set(CONFIG Release)
endif()

set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)
# Start from nothing, so that a stale install or build cannot hide a failure.
file(REMOVE_RECURSE ${prefix} ${build})
file(MAKE_DIRECTORY ${WORK_DIR})
# An inherited DESTDIR would install somewhere else than --prefix says.
unset(ENV{DESTDIR})

# run(<step> <command...>): runs the command, fails the test on a non-zero exit.
function(run step)
  message(STATUS "[${step}]")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc COMMAND_ECHO STDOUT)
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "install_find_package_consumer: step '${step}' failed (exit ${rc})")
  endif()
endfunction()

run(install ${CMAKE_COMMAND} --install ${H2VTOL_BINARY_DIR} --prefix ${prefix} --config ${CONFIG})

set(configure_args -S ${CONSUMER_SOURCE_DIR} -B ${build} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=${CONFIG})
if(GENERATOR)
  list(APPEND configure_args -G ${GENERATOR})
endif()
if(MAKE_PROGRAM)
  list(APPEND configure_args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
run(configure ${CMAKE_COMMAND} ${configure_args})

# The package must come from the fresh install, not from some other h2vtol on this machine.
file(STRINGS ${build}/CMakeCache.txt found_dir REGEX "^h2vtol_DIR:")
string(REGEX REPLACE "^h2vtol_DIR:[A-Z]+=" "" found_dir "${found_dir}")
file(REAL_PATH "${found_dir}" found_dir)
file(REAL_PATH "${prefix}" real_prefix)
string(FIND "${found_dir}/" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "install_find_package_consumer: h2vtol was found in '${found_dir}', "
                      "not in the install prefix '${real_prefix}'")
endif()

run(build ${CMAKE_COMMAND} --build ${build} --config ${CONFIG})

find_program(consumer NAMES h2vtol_consumer PATHS ${build} ${build}/${CONFIG}
             NO_DEFAULT_PATH NO_CACHE)
if(NOT consumer)
  message(FATAL_ERROR "install_find_package_consumer: no h2vtol_consumer in ${build}")
endif()
run(run ${consumer})

# (e) With -DPYTHON=<interpreter> (the build has the Python module): the installed module, not
# the build tree's, imports from <prefix>/lib/python3/dist-packages and sizes the seed example.
if(PYTHON)
  set(site ${prefix}/lib/python3/dist-packages)
  run(python ${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON} -c
      "import h2vtol, os, sys\nassert os.path.realpath(h2vtol.__file__).startswith(os.path.realpath(sys.argv[1])), h2vtol.__file__\nprint(h2vtol.__file__, h2vtol.size(sys.argv[2])['status'])"
      ${site} ${CONSUMER_SOURCE_DIR}/../../studies/seed_example.toml)
endif()
