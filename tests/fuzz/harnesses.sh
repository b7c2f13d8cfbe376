# The harnesses of tests/fuzz and what belongs to each, for scripts/fuzz-short.sh (CI) and
# bench/fuzz_long.sh (sourced, from the repository root). Keep in step with CMakeLists.txt.
fuzz_harnesses=(trajectory kitti_sequence asl_sequence study_file target_spec search_space settings score_tables
  stored_trial serve_request)

# The dictionary a harness's fuzzer mutates with.
fuzz_dict_of() {
  case "$1" in
    trajectory|kitti_sequence) echo tests/fuzz/dict/trajectory.dict ;;
    asl_sequence) echo tests/fuzz/dict/yaml.dict ;;
    score_tables) echo tests/fuzz/dict/csv.dict ;;
    stored_trial) echo tests/fuzz/dict/json.dict ;;
    serve_request) echo tests/fuzz/dict/http.dict ;;
    *) echo tests/fuzz/dict/yaml.dict ;;
  esac
}

# The source files a harness is about: its line coverage is counted over these.
fuzz_sources_of() {
  case "$1" in
    trajectory) echo src/traj/trajectory_io.cpp ;;
    kitti_sequence) echo src/dataset/stereo_sequence.cpp src/dataset/stereo_calibration.cpp ;;
    asl_sequence) echo src/dataset/asl_sensor.cpp src/dataset/asl_sequence.cpp src/dataset/asl_stamps.cpp ;;
    study_file) echo src/studyfile/study_file.cpp ;;
    target_spec) echo src/target/target_spec.cpp ;;
    search_space) echo src/core/search_space_yaml.cpp src/core/search_space_json.cpp ;;
    settings) echo src/target/settings_writer.cpp ;;
    score_tables) echo src/method/score_tables.cpp src/method/csv_reader.cpp ;;
    stored_trial) echo src/method/train_trial_reader.cpp src/core/search_space_json.cpp ;;
    serve_request) echo src/serve/dashboard_server.cpp src/serve/request_parsing.cpp \
      src/serve/access_token.cpp src/serve/run_files.cpp src/serve/byte_answering_server.cpp ;;
  esac
}

# Configures DIR (clang; once) as the libFuzzer build: every target instrumented for libFuzzer,
# ASan and UBSan, the fuzz_H programs made. Extra cmake arguments follow DIR.
fuzz_configure() {
  local dir=$1
  shift
  local launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  [ -f "$dir/CMakeCache.txt" ] || CXX=clang++ CC=clang cmake -S . -B "$dir" -G Ninja \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-gline-tables-only" -DSLAMTUNE_BUILD_BENCH=OFF -DSLAMTUNE_PYTHON=OFF "${launcher[@]}" \
    "$@" >/dev/null
}
