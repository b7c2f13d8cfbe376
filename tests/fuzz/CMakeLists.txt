# Fuzz harnesses (docs: tests/fuzz/README.md). Each harness H is one entry point of slamtune
# with the properties every input must keep. Two programs are made of each:
# - fuzz_replay_H (every build): replays tests/fuzz/corpus/H/ through the harness without a
#   fuzzing engine, as a ctest, so every input a fuzzer found stays a regression test;
# - fuzz_H (SLAMTUNE_FUZZ=ON, clang): the libFuzzer program, for bench/fuzz_long.sh and the short
#   runs of .ci/run.
set(SLAMTUNE_FUZZ_HARNESSES
    trajectory:slamtune_traj
    kitti_sequence:slamtune_dataset
    asl_sequence:slamtune_dataset
    study_file:slamtune_studyfile
    target_spec:slamtune_target
    search_space:slamtune_core
    settings:slamtune_target
    score_tables:slamtune_method
    stored_trial:slamtune_method
    serve_request:slamtune_serve)

add_library(slamtune_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(slamtune_fuzz_support PUBLIC slamtune_core)
target_include_directories(slamtune_fuzz_support PUBLIC ${CMAKE_SOURCE_DIR}/src)
slamtune_set_warnings(slamtune_fuzz_support)

foreach(entry IN LISTS SLAMTUNE_FUZZ_HARNESSES)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 harness)
  list(GET parts 1 library)
  add_executable(fuzz_replay_${harness} fuzz_${harness}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${harness} PRIVATE ${library} slamtune_fuzz_support)
  slamtune_set_warnings(fuzz_replay_${harness})
  add_test(NAME fuzz_replay.${harness}
           COMMAND fuzz_replay_${harness} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
  set_tests_properties(fuzz_replay.${harness} PROPERTIES TIMEOUT 300)
  if(SLAMTUNE_FUZZ)
    add_executable(fuzz_${harness} fuzz_${harness}.cpp)
    target_link_libraries(fuzz_${harness} PRIVATE ${library} slamtune_fuzz_support)
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
    slamtune_set_warnings(fuzz_${harness})
  endif()
endforeach()
