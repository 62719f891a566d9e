cmake_minimum_required(VERSION 3.20)
project(sloshdock VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the simulator and solvers are only useful optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SLOSHDOCK_WITH_TORCH "Build the libtorch-based RL layer" ON)
option(SLOSHDOCK_BUILD_TESTS "Build the unit tests" ON)
option(SLOSHDOCK_BUILD_LONG_TESTS "Build the test programs of the label \"long\" (*_long_test.cc; scripts/test --long runs them, CI leaves them out)" ON)
option(SLOSHDOCK_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SLOSHDOCK_WITH_MPI "Spread `sloshdock eval` over the ranks of mpirun (Open MPI; off when absent)" ON)
option(SLOSHDOCK_WITH_PYTHON "Build the pybind11 module `sloshdock` (python/; off when pybind11 is absent)" ON)
option(SLOSHDOCK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer, GCC or clang (scripts/test --sanitize)" OFF)
option(SLOSHDOCK_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; docs/fuzzing.md, scripts/fuzz)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
if(SLOSHDOCK_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()
if(SLOSHDOCK_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, from C++
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "SLOSHDOCK_WITH_MPI: no MPI library found (Debian: libopenmpi-dev); eval runs in one process")
    set(SLOSHDOCK_WITH_MPI OFF)
  endif()
endif()

if(SLOSHDOCK_WITH_PYTHON)
  # Debian's interpreter (it has numpy); the first python3 on PATH may be another one.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the Python module is built for")
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(STATUS "SLOSHDOCK_WITH_PYTHON: no pybind11 or Python headers found (Debian: pybind11-dev "
                   "python3-pybind11 python3-dev); the Python module is not built")
    set(SLOSHDOCK_WITH_PYTHON OFF)
  else()
    # The libraries are linked into the module's shared object.
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  endif()
endif()

include(cmake/sloshdock_helpers.cmake)

add_compile_options(-Wall -Wextra -Wpedantic)
if(SLOSHDOCK_SANITIZE)
  # Every finding stops the test that made it (no recovery), with a stack trace. The same flags
  # work under GCC and clang (with SLOSHDOCK_FUZZ, the fuzz targets run under both sanitizers).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # RelWithDebInfo, the build type of scripts/test and scripts/fuzz: debug information of line
  # tables only. The reports' stack traces keep their functions, files and lines, and the
  # sanitized builds compile a fifth (clang) to a third (GCC) faster than with the types and
  # variables of full -g (this option comes after RelWithDebInfo's -g, and the last one wins).
  # A Debug build keeps full -g, for a debugger.
  if(CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo")
    if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      add_compile_options(-gline-tables-only)
    else()
      add_compile_options(-g1)
    endif()
  endif()
endif()
if(SLOSHDOCK_FUZZ)
  # libFuzzer is clang's: every library gets its coverage instrumentation (fuzzer-no-link, which
  # links into the tests and the CLI without the fuzzer runtime); fuzz/ links its targets with
  # -fsanitize=fuzzer (the runtime and its main).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SLOSHDOCK_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ (Debian: clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# Flown episodes give the same bits on every x86-64 processor (docs/reproducibility.md): no
# multiply-add fusion even when a user adds -march=native (the default x86-64
# target has no FMA instructions, so this changes no result of the default build).
add_compile_options(-ffp-contract=off)

add_subdirectory(src/sloshdock/common)
add_subdirectory(src/sloshdock/math)
add_subdirectory(src/sloshdock/dynamics)
add_subdirectory(src/sloshdock/fdir)
add_subdirectory(src/sloshdock/cfd)
add_subdirectory(src/sloshdock/mpc)
add_subdirectory(src/sloshdock/tasks)
if(SLOSHDOCK_WITH_TORCH)
  add_subdirectory(src/sloshdock/rl)
endif()
add_subdirectory(src/sloshdock/eval)
add_subdirectory(apps)
if(SLOSHDOCK_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(SLOSHDOCK_FUZZ)
  add_subdirectory(fuzz)
endif()

if(SLOSHDOCK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(SLOSHDOCK_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
