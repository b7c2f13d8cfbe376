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

include(cmake/warnings.cmake)
include(cmake/dependencies.cmake)

# Every library and executable sees src/ as its include root: #include "traj/trajectory.hpp".
# All programs (slamtune, stvo, test targets, benches) land in one folder, so slamtune finds
# stvo beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(SLAMTUNE_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(SLAMTUNE_VERSION ${PROJECT_VERSION})

# Layers, bottom to top (see docs/architecture.md). A lower layer never links an upper one.
set(SLAMTUNE_LAYERS core plot traj dataset vo synth target study optim method report serve)
foreach(layer IN LISTS SLAMTUNE_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()
add_subdirectory(src/cli)

if(SLAMTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SLAMTUNE_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
