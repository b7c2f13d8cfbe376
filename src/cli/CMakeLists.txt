# Two executables from one set of verb files (see lean_main.cpp for why):
# - slamtune-full: main.cpp plus every verb, linked against every layer present;
# - slamtune: lean_main.cpp plus the trajectory verbs, linked against core and traj only, with
#   --as-needed so the loader maps no library those verbs do not call (no cairo, SQLite, ...).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/version.hpp @ONLY)
set(cli_lean_only lean_main.cpp top_view_figure_elsewhere.cpp)
set(cli_shared run_app.cpp verb_registry.cpp verb_ape.cpp verb_rpe.cpp verb_drift.cpp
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

add_executable(slamtune ${cli_lean_only} ${cli_shared})
target_include_directories(slamtune PRIVATE ${SLAMTUNE_SOURCE_ROOT}
                                            ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(slamtune PRIVATE CLI11::CLI11 fmt::fmt slamtune_traj slamtune_core)
target_link_options(slamtune PRIVATE LINKER:--as-needed)
# `slamtune` execs slamtune-full for every other verb: building one builds the other.
add_dependencies(slamtune slamtune-full)
slamtune_set_warnings(slamtune)
