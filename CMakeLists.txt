cmake_minimum_required(VERSION 3.25)
project(slamtune VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SLAMTUNE_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(SLAMTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SLAMTUNE_BUILD_BENCH "Build the benchmark programs in bench/" ON)
# The Python package `slamtune` (src/python: pybind11 modules over the libraries; python/: the
# package's Python files; tests/python: its pytest suite). Built for Debian's /usr/bin/python3.
option(SLAMTUNE_PYTHON "Build the Python package (needs pybind11-dev, python3-dev)" ON)
# Sanitizers for every target, e.g. "address,undefined" or "thread" (a build folder of its own:
# scripts/build-sanitized.sh). With SLAMTUNE_FUZZ (clang only) the code is also instrumented for
# libFuzzer and tests/fuzz builds the fuzzing programs.
set(SLAMTUNE_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target")
option(SLAMTUNE_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang)" OFF)
if(SLAMTUNE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SLAMTUNE_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SLAMTUNE_SANITIZE)
  # Frame pointers and no recovery: a report names its stack and fails the test that caused it.
  add_compile_options(-fsanitize=${SLAMTUNE_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SLAMTUNE_SANITIZE})
endif()

include(cmake/warnings.cmake)
include(cmake/dependencies.cmake)

# Every library and executable sees src/ as its include root: #include "traj/trajectory.hpp".
# All programs (slamtune, stvo, test targets, benches) land in one folder, so slamtune finds
# stvo beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(SLAMTUNE_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(SLAMTUNE_VERSION ${PROJECT_VERSION})

# Layers, bottom to top (see docs/architecture.md). A lower layer never links an upper one.
set(SLAMTUNE_LAYERS core plot traj dataset bag vo synth target storage optim analysis studyfile exec
                    method report serve)
foreach(layer IN LISTS SLAMTUNE_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()
add_subdirectory(src/cli)
if(SLAMTUNE_PYTHON)
  add_subdirectory(src/python)
endif()

if(SLAMTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SLAMTUNE_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
