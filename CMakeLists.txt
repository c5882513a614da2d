cmake_minimum_required(VERSION 3.25)
project(avoidlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AVOIDLAB_WERROR "Treat compiler warnings as errors" OFF)
option(AVOIDLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
# The sanitizer preset turns the command line (and its cli tests) and the
# benchmarks off: it runs the unit tests only.
option(AVOIDLAB_BUILD_CLI "Build the avoidlab command line" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# Used privately: SUNDIALS only in the CVODE propagator, Ceres only in the
# batch smoother (docs/design.md, Third-party libraries).
# SUNDIALS: the -O2 build of Debian's own source that
# scripts/build-sundials.sh puts in .deps/ is preferred; Debian's package is
# unoptimised and is the fallback (docs/performance.md, The optimised SUNDIALS).
option(AVOIDLAB_LOCAL_SUNDIALS
       "Prefer the optimised SUNDIALS in .deps/ (scripts/build-sundials.sh)" ON)
file(GLOB _avoidlab_local_sundials
     "${CMAKE_SOURCE_DIR}/.deps/sundials-*/lib/cmake/sundials")
if(AVOIDLAB_LOCAL_SUNDIALS AND _avoidlab_local_sundials)
  list(GET _avoidlab_local_sundials -1 _avoidlab_local_sundials)
  # Set, not searched: a build directory configured before keeps its
  # SUNDIALS_DIR in the cache otherwise.
  set(SUNDIALS_DIR "${_avoidlab_local_sundials}" CACHE PATH
      "SUNDIALS package configuration directory" FORCE)
  find_package(SUNDIALS 6.4 CONFIG REQUIRED COMPONENTS cvode)
  message(STATUS "SUNDIALS ${SUNDIALS_VERSION}: the optimised local build "
                 "(${SUNDIALS_DIR})")
else()
  if(SUNDIALS_DIR MATCHES "/\\.deps/")
    unset(SUNDIALS_DIR CACHE)  # the local build is gone or not wanted
  endif()
  find_package(SUNDIALS 6.4 CONFIG REQUIRED COMPONENTS cvode)
  message(STATUS "SUNDIALS ${SUNDIALS_VERSION}: the system library "
                 "(${SUNDIALS_DIR}; unoptimised in Debian 12, "
                 "scripts/build-sundials.sh builds a faster one)")
endif()
find_package(Ceres 2.1 REQUIRED)
# NLopt only in tuning/ (the C API; the C-only build is enough), Boost.Math
# (headers) for the exact McNemar test.
find_package(NLopt 2.7 CONFIG REQUIRED)
find_package(Boost 1.74 REQUIRED)
# SQLite only in database/ (the study database).
find_package(SQLite3 REQUIRED)
option(AVOIDLAB_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
# MPI only in mpi/ (the executor that spreads runs over ranks); on when
# found, and the build works without it.
find_package(MPI COMPONENTS CXX QUIET)
option(AVOIDLAB_MPI "Spread runs over MPI ranks (mpirun, srun)" ${MPI_CXX_FOUND})
if(AVOIDLAB_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "AVOIDLAB_MPI=ON but MPI (CXX) was not found: install "
                      "libopenmpi-dev openmpi-bin, or set AVOIDLAB_MPI=OFF")
endif()
if(AVOIDLAB_MPI)
  message(STATUS "MPI: used (MPI ${MPI_CXX_VERSION}, ${MPI_CXX_LIB_NAMES}; "
                 "launcher ${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "MPI: not used (one process; AVOIDLAB_MPI=OFF or MPI not "
                 "found)")
endif()

# The Python package (python/, docs/python.md): built when pybind11 is found,
# against Debian's /usr/bin/python3 (where python3-numpy and the rest live;
# another python3 may come first on PATH). Its module links the static
# libraries, which are then compiled position-independent.
option(AVOIDLAB_PYTHON "Build the Python package when pybind11 is found" ON)
set(_avoidlab_python OFF)
if(AVOIDLAB_PYTHON AND AVOIDLAB_BUILD_CLI)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    find_package(pybind11 2.10 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(_avoidlab_python ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    message(STATUS "Python package: built (pybind11 ${pybind11_VERSION}, "
                   "${Python_EXECUTABLE} ${Python_VERSION})")
  else()
    message(STATUS "Python package: not built (pybind11 or the Python "
                   "headers not found: scripts/install-deps.sh installs "
                   "pybind11-dev)")
  endif()
else()
  message(STATUS "Python package: not built (AVOIDLAB_PYTHON=OFF or no "
                 "command line in this preset)")
endif()

# Unity builds: each target's sources compiled in batches of 8, so the
# heavy headers (Eigen, gtest, nlohmann::json, toml++, CLI11) are parsed and
# their templates instantiated once per batch instead of once per file; the
# asan build takes 281 s instead of 455 s (docs/development.md, Presets).
# Sources stay one concept per file; names in a file's anonymous namespace
# must not repeat within its library.
option(AVOIDLAB_UNITY_BUILD "Compile each target's sources in batches" ON)
set(CMAKE_UNITY_BUILD ${AVOIDLAB_UNITY_BUILD})

# Warnings are attached per target through this interface library, never as
# global flags.
add_library(avoidlab_warnings INTERFACE)
target_compile_options(avoidlab_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${AVOIDLAB_WERROR}>:-Werror>)

# The git revision goes into every manifest.json.
execute_process(
  COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE AVOIDLAB_GIT_HASH
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(
  COMMAND git status --porcelain --untracked-files=no
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE AVOIDLAB_GIT_DIRTY
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT AVOIDLAB_GIT_HASH)
  set(AVOIDLAB_GIT_HASH "unknown")
elseif(AVOIDLAB_GIT_DIRTY)
  set(AVOIDLAB_GIT_HASH "${AVOIDLAB_GIT_HASH}-dirty")
endif()

include(GNUInstallDirs)
# Sources include each other as "avoidlab/<layer>/<file>.h", the path they
# have once installed. The include root is in the repository: include/avoidlab
# is a committed link to the source root, so an editor or a reader resolves
# the includes without configuring a build (compile_flags.txt names it).
set(AVOIDLAB_INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/include)
if(NOT EXISTS ${AVOIDLAB_INCLUDE_ROOT}/avoidlab/common/status.h)
  message(FATAL_ERROR "include/avoidlab, the link to the source root, is "
                      "missing: git checkout include/avoidlab")
endif()

add_subdirectory(common)
add_subdirectory(plant)
add_subdirectory(estimators)
add_subdirectory(guidance)
add_subdirectory(association)
add_subdirectory(config)
add_subdirectory(record)
add_subdirectory(stats)
add_subdirectory(episode)
add_subdirectory(metrics)
add_subdirectory(study)
add_subdirectory(tuning)
add_subdirectory(comparison)
add_subdirectory(database)
add_subdirectory(html_report)
if(AVOIDLAB_MPI AND AVOIDLAB_BUILD_CLI)
  add_subdirectory(mpi)
endif()
if(AVOIDLAB_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(AVOIDLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

# The conformance suite for plug-in authors (avoidlab::testing) needs
# GoogleTest; it is built and installed when GoogleTest is found.
if(AVOIDLAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
else()
  find_package(GTest QUIET)
endif()
if(GTest_FOUND)
  add_subdirectory(testing)
endif()
if(_avoidlab_python)
  add_subdirectory(python)
endif()
if(AVOIDLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The installed package (the sanitizer presets build no program and
# install nothing).
if(AVOIDLAB_BUILD_CLI)
  include(cmake/install.cmake)
endif()
