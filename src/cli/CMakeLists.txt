# Two executables from one set of verb files (see lean_main.cpp for why):
# - slamtune-full: main.cpp plus every verb, linked against every layer present;
# - slamtune: lean_main.cpp plus the trajectory verbs, linked statically against its own copy of
#   core and traj only (no cairo, SQLite, OpenCV ...), see below.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/version.hpp @ONLY)
set(cli_lean_only lean_main.cpp top_view_figure_elsewhere.cpp)
set(cli_shared run_app.cpp option_errors.cpp verb_registry.cpp verb_ape.cpp verb_rpe.cpp verb_drift.cpp
               verb_traj.cpp)
file(GLOB cli_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_sources ${cli_lean_only})

add_executable(slamtune-full ${cli_sources})
target_include_directories(slamtune-full PRIVATE ${SLAMTUNE_SOURCE_ROOT}
                                                 ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(slamtune-full PRIVATE CLI11::CLI11 fmt::fmt)
foreach(layer IN LISTS SLAMTUNE_LAYERS)
  if(TARGET slamtune_${layer})
    target_link_libraries(slamtune-full PRIVATE slamtune_${layer})
  endif()
endforeach()
slamtune_set_warnings(slamtune-full)

# The lean program is linked statically: a dynamically linked C++ hello-world already takes
# 4 ms to start here (loading libstdc++ and libfmt), a static one 1.7 ms. Debian ships no static
# libfmt, so the lean program gets its own copy of the core and traj code compiled with fmt
# header-only (trajectory_plot.cpp, the only cairo user, is left out).
file(GLOB lean_layer_sources CONFIGURE_DEPENDS ${SLAMTUNE_SOURCE_ROOT}/core/*.cpp
     ${SLAMTUNE_SOURCE_ROOT}/traj/*.cpp)
list(FILTER lean_layer_sources EXCLUDE REGEX "trajectory_plot\\.cpp$")
add_library(slamtune_lean_layers STATIC ${lean_layer_sources})
target_include_directories(slamtune_lean_layers PUBLIC ${SLAMTUNE_SOURCE_ROOT})
# yaml-cpp only for its headers (system include dir): the trajectory verbs call none of the
# YAML code, so nothing of it is linked.
target_link_libraries(slamtune_lean_layers PUBLIC fmt::fmt-header-only Eigen3::Eigen
                                                  nlohmann_json::nlohmann_json Boost::boost)
slamtune_set_warnings(slamtune_lean_layers)
# The Python trajectory module (src/python) links this same copy, for the same reason: `import
# slamtune` must not load cairo or libfmt. A shared object needs position-independent code.
if(SLAMTUNE_PYTHON)
  set_target_properties(slamtune_lean_layers PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

add_executable(slamtune ${cli_lean_only} ${cli_shared})
target_include_directories(slamtune PRIVATE ${SLAMTUNE_SOURCE_ROOT}
                                            ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(slamtune PRIVATE CLI11::CLI11 slamtune_lean_layers Threads::Threads)
# The sanitizers' runtimes cannot be linked statically: a sanitized build links it dynamically.
if(NOT SLAMTUNE_SANITIZE)
  target_link_options(slamtune PRIVATE -static)
endif()
# `slamtune` execs slamtune-full for every other verb. The two stay separate targets (no
# dependency between them): whoever builds one by name builds both (scripts/main-job.sh does).
slamtune_set_warnings(slamtune)
