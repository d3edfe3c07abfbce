# The Python module h2vtol (pybind11, README "Python"): size, analyze, fields and a vectorised
# evaluate over the engine's eval_points (engine/exec/eval_points.hpp). Debian's interpreter
# (/usr/bin/python3, with python3-dev, numpy, h5py, openturns) unless Python3_EXECUTABLE says
# otherwise: the pyenv python3 first on some PATHs has neither numpy nor the headers.
# H2VTOL_PYTHON defaults to ON when pybind11 and Python 3's development files are found.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the h2vtol module is built for")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
if(Python3_FOUND AND pybind11_FOUND)
  set(H2VTOL_PYTHON_DEFAULT ON)
else()
  set(H2VTOL_PYTHON_DEFAULT OFF)
endif()
option(H2VTOL_PYTHON "Build the Python module h2vtol (pybind11)" ${H2VTOL_PYTHON_DEFAULT})
if(NOT H2VTOL_PYTHON)
  message(STATUS "h2vtol: Python module skipped (H2VTOL_PYTHON=OFF; pybind11 found: "
                 "${pybind11_FOUND}, Python 3 development files found: ${Python3_FOUND} for "
                 "${Python3_EXECUTABLE}; Debian: apt-get install pybind11-dev python3-dev)")
  return()
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "H2VTOL_PYTHON=ON needs pybind11 (found: ${pybind11_FOUND}) and Python 3 "
                      "development files (found: ${Python3_FOUND} for ${Python3_EXECUTABLE})")
endif()
message(STATUS "h2vtol: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

# A shared module links the static engine libraries: they are built position independent (the
# tool links the same objects; the Python tests check the module's rows against its files).
set_target_properties(h2vtol_numerics h2vtol_models h2vtol_uq h2vtol_study h2vtol_evaluation
                      h2vtol_exec h2vtol_io h2vtol_report PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(h2vtol_python MODULE h2vtol_module.cpp)
set_target_properties(h2vtol_python PROPERTIES OUTPUT_NAME h2vtol
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(h2vtol_python PRIVATE h2vtol::engine h2vtol_warnings)
# The module exports PyInit_h2vtol alone: the engine's functions inside it are then not
# interposable, so the link-time optimiser inlines across them as in the h2vtol tool (with every
# symbol exported, evaluate ran 2.5 times slower than `h2vtol eval` on the same points).
target_link_options(h2vtol_python PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/h2vtol_module.map)
set_target_properties(h2vtol_python PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/h2vtol_module.map)

# Installed as <prefix>/lib/python3/dist-packages/h2vtol.<abi>.so, where Debian's python3 looks for
# a /usr or /usr/local prefix (another prefix: PYTHONPATH=<prefix>/lib/python3/dist-packages).
set(H2VTOL_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "where cmake --install puts the h2vtol Python module, under the prefix")
install(TARGETS h2vtol_python LIBRARY DESTINATION ${H2VTOL_PYTHON_INSTALL_DIR})
