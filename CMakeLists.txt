cmake_minimum_required(VERSION 3.25)
project(adaptune VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ADAPTUNE_WERROR "Treat warnings as errors" OFF)
option(ADAPTUNE_BUILD_TESTS "Build the tests" ON)
option(ADAPTUNE_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(ADAPTUNE_WERROR)
  add_compile_options(-Werror)
  # GCC 12 at -O3 reports false -Wrestrict positives inside std::string::assign (GCC bug 105329)
  # whose appearance depends on inlining, even on the length of the source path; keep them as
  # warnings rather than errors.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-error=restrict)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(ZLIB REQUIRED)
# Debian's liburdfdom-dev installs urdfdom-config.cmake (targets urdfdom::urdfdom_model, ...);
# adaptune_data links it (data/urdf_chain.cc).
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# The sanitizer and fuzzer options; the Eigen settings of libceres for every target.
include(scripts/cmake/sanitize.cmake)
include(scripts/cmake/eigen_abi.cmake)

# The Python module (cli/python, docs/python.md), built with Debian's pybind11 for Debian's
# python3 (/usr/bin/python3, not whichever python3 comes first on PATH) when both are found.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
set(_adaptune_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(_adaptune_python_default ON)
endif()
option(ADAPTUNE_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-dev)"
       ${_adaptune_python_default})
if(ADAPTUNE_BUILD_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "ADAPTUNE_BUILD_PYTHON needs python3-dev and pybind11-dev "
                        "(scripts/setup-deps.sh)")
  endif()
endif()

# Figures (SVG, PNG) through PLplot's cairo drivers; only data/plot/ (adaptune_plot) links it.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

# MPI (mpi/, docs/design.md "Running across ranks"): `mpirun -n N adaptune design` spreads each
# evaluation's simulations over the ranks. On by default when an MPI (Debian: libopenmpi-dev) is
# found; without it `adaptune design` runs in one process as before. The C API only.
set(MPI_CXX_SKIP_MPICXX ON CACHE BOOL "The C API of MPI only (no C++ bindings)")
find_package(MPI COMPONENTS CXX QUIET)
option(ADAPTUNE_MPI "Build `adaptune design` with MPI (needs libopenmpi-dev)" ${MPI_CXX_FOUND})
if(ADAPTUNE_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "ADAPTUNE_MPI needs an MPI (libopenmpi-dev, scripts/setup-deps.sh)")
endif()

include(GNUInstallDirs)
# Headers install under include/adaptune/ with the source layout (models/, data/, identify/,
# design/), so that `#include "models/plant.h"` works the same against the build and the install.
set(ADAPTUNE_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/adaptune)
# Programs built here find the optimiser module (design/) through their build-tree RUNPATH; the
# install removes it, and the installed `adaptune` finds the module relative to itself instead
# (design/optimizer.cc, LoadSolvers).
set(CMAKE_BUILD_RPATH "${CMAKE_BINARY_DIR}/design")

# Where tests and benchmarks look for the shared measured data (skipped when absent).
set(ADAPTUNE_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding the measured data sets (emps/, ...)")

add_subdirectory(models)
add_subdirectory(data)
add_subdirectory(identify)
add_subdirectory(design)
if(ADAPTUNE_MPI)
  add_subdirectory(mpi)
endif()
add_subdirectory(cli)
if(ADAPTUNE_BUILD_PYTHON)
  # The module is a shared object: the static libraries linked into it are position-independent
  # code (the programs and tests stay position-independent executables as before).
  set_target_properties(adaptune_models adaptune_data adaptune_data_urdf adaptune_identify
                        adaptune_design adaptune_cli_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(cli/python)
endif()
# install(), the exported CMake package, the man page, bash completion and the Debian package.
include(scripts/cmake/install.cmake)

if(ADAPTUNE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ADAPTUNE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
