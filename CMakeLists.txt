cmake_minimum_required(VERSION 3.25)
# C is enabled because CMake's FindHDF5 needs it.
project(h2vtol VERSION 0.1.0 LANGUAGES C CXX)

option(H2VTOL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(H2VTOL_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(H2VTOL_FUZZ "Build the libFuzzer target tests/fuzz (clang)" OFF)
# `mpirun -np R h2vtol run STUDY.toml` (engine/mpi; Debian: libopenmpi-dev openmpi-bin). OFF:
# no MPI anywhere. ON: the h2vtol tool links MPI and calls it only when an MPI launcher started
# it; started any other way it behaves as the OFF build.
option(H2VTOL_MPI "Build the h2vtol tool with MPI (runs spread over ranks)" OFF)
# -Werror in CI, where the toolchain is pinned (GCC 12); the clang fuzz build turns it off.
if(DEFINED ENV{CI})
  set(H2VTOL_WERROR_DEFAULT ON)
else()
  set(H2VTOL_WERROR_DEFAULT OFF)
endif()
option(H2VTOL_WERROR "Warnings are errors" ${H2VTOL_WERROR_DEFAULT})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Floating point: no contraction of a * b + c into a fused multiply-add (a build for a machine
# with FMA then gives the same doubles as a portable one, and a loop the compiler vectorises the
# same doubles as its scalar form), and libm calls that need not set errno (sqrt becomes one
# instruction and vectorises; nothing in h2vtol reads errno). Neither changes a result. The
# batch sources add -fno-trapping-math (H2VTOL_BATCH_FLAGS): no floating-point traps, so both
# sides of a select may be computed, the if-conversion their vectorised loops need (h2vtol never
# enables traps; every operation stays IEEE-754, so that changes no result either).
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off> $<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)
set(H2VTOL_BATCH_FLAGS -fno-trapping-math)
# The batch (structure-of-arrays) sample path is written for the compiler to vectorise: built
# for this machine's vector units (-march=native: AVX2 / AVX-512 where present) by default; OFF
# gives a portable x86-64 (SSE2) binary with the same results, slower (README, "Speed").
option(H2VTOL_NATIVE "Build for the vector units of the building machine (-march=native)" ON)
if(H2VTOL_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native H2VTOL_HAS_MARCH_NATIVE)
  if(H2VTOL_HAS_MARCH_NATIVE)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
  endif()
endif()

include(CheckIPOSupported)
check_ipo_supported(RESULT H2VTOL_IPO OUTPUT H2VTOL_IPO_MSG LANGUAGES CXX)
if(H2VTOL_IPO AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

# Every dependency is a Debian package found with find_package: nothing vendored or downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost 1.74 REQUIRED)          # header-only parts: Boost.Random, Boost.Math
find_package(NLopt CONFIG REQUIRED)
# Debian ships the C library (libnlopt-dev, NLopt::nlopt) and a C++ build (libnlopt-cxx-dev,
# NLopt::nlopt_cxx); either config may be found first. Both export the C API.
if(TARGET NLopt::nlopt)
  set(H2VTOL_NLOPT NLopt::nlopt)
else()
  set(H2VTOL_NLOPT NLopt::nlopt_cxx)
endif()
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
if(H2VTOL_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# Warnings on, warning-free build (-Werror: H2VTOL_WERROR, on in CI).
add_library(h2vtol_warnings INTERFACE)
target_compile_options(h2vtol_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
if(H2VTOL_WERROR)
  target_compile_options(h2vtol_warnings INTERFACE -Werror)
endif()
# Built for AVX-512, GCC 12 warns inside its own intrinsics as Eigen inlines them into small
# fixed-size kernels (allocation, trim): maybe-uninitialized from _mm256_undefined_pd (GCC bug
# 105593), and array-bounds / stringop-overread / stringop-overflow on 512-bit packet paths that
# Eigen never takes for those sizes. False positives in the compiler's and Eigen's headers: off
# in native builds (the suite passes there); a portable build (H2VTOL_NATIVE=OFF) keeps them on.
set(H2VTOL_NATIVE_QUIET -Wno-maybe-uninitialized -Wno-array-bounds -Wno-stringop-overread
                        -Wno-stringop-overflow)
if(H2VTOL_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(h2vtol_warnings INTERFACE ${H2VTOL_NATIVE_QUIET})
  target_link_options(h2vtol_warnings INTERFACE ${H2VTOL_NATIVE_QUIET})
endif()

add_subdirectory(models)
add_subdirectory(engine)

# Installation: headers, libraries, the h2vtol tool and a package config, so that another
# project can `find_package(h2vtol CONFIG)` and link h2vtol::engine (tests/consumer does).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(H2VTOL_ENGINE_LAYERS uq study evaluation exec io report)
set(H2VTOL_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/h2vtol)
set(H2VTOL_EXPORTED_LIBRARIES h2vtol_numerics h2vtol_models h2vtol_engine)
set(H2VTOL_PUBLIC_INCLUDE_DIRS models/numerics/include models/include)
foreach(layer IN LISTS H2VTOL_ENGINE_LAYERS)
  list(APPEND H2VTOL_EXPORTED_LIBRARIES h2vtol_${layer})
  list(APPEND H2VTOL_PUBLIC_INCLUDE_DIRS engine/${layer}/include)
endforeach()
install(TARGETS ${H2VTOL_EXPORTED_LIBRARIES} EXPORT h2vtolTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS h2vtol RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir IN LISTS H2VTOL_PUBLIC_INCLUDE_DIRS)
  # Each folder holds include/h2vtol/...: the trailing slash installs its contents.
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(EXPORT h2vtolTargets NAMESPACE h2vtol:: FILE h2vtolTargets.cmake
        DESTINATION ${H2VTOL_INSTALL_CMAKEDIR})
# The config template needs the NLopt target the libraries were linked with (see above).
configure_package_config_file(cmake/h2vtolConfig.cmake.in
  ${PROJECT_BINARY_DIR}/h2vtolConfig.cmake INSTALL_DESTINATION ${H2VTOL_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/h2vtolConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/h2vtolConfig.cmake ${PROJECT_BINARY_DIR}/h2vtolConfigVersion.cmake
        DESTINATION ${H2VTOL_INSTALL_CMAKEDIR})

if(H2VTOL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(H2VTOL_BUILD_BENCHMARKS)
  add_subdirectory(tests/bench)
endif()
if(H2VTOL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
