#!/usr/bin/env bash
# Long fuzzing runs: every harness of tests/fuzz for SECONDS each (libFuzzer, ASan + UBSan), then
# the line coverage of the code each harness reaches (llvm-cov over a coverage build replaying
# the corpus the run grew). Prints, per harness: executions, executions/s, corpus size,
# findings (crash-*, leak-*, timeout-* files), and the line coverage of the parser it fuzzes.
#   bench/fuzz_long.sh [SECONDS] [HARNESS...]     (default 600 s, every harness)
# Builds in build-fuzz/ (clang, -fsanitize=fuzzer,address,undefined) and build-fuzz-cov/
# (clang, -fprofile-instr-generate -fcoverage-mapping). The grown corpora go to
# build-fuzz/corpus/H (seeded from tests/fuzz/corpus/H); copy a finding's input into
# tests/fuzz/corpus/H once it is fixed, so the ordinary suite replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
all=(trajectory kitti_sequence study_file target_spec search_space settings score_tables stored_trial)
if [ $# -gt 0 ]; then harnesses=("$@"); else harnesses=("${all[@]}"); fi
case "$seconds" in ''|*[!0-9]*) echo "fuzz_long: SECONDS must be a whole number, not '$seconds'" >&2; exit 2;; esac
for h in "${harnesses[@]}"; do
  [ -f "tests/fuzz/fuzz_$h.cpp" ] || { echo "fuzz_long: no harness '$h' (have: ${all[*]})" >&2; exit 2; }
done
command -v clang++ >/dev/null || { echo "fuzz_long: needs clang++ (apt-get install clang libclang-rt-14-dev llvm)" >&2; exit 2; }

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
configure() {  # DIR EXTRA_CMAKE_ARGS...
  local dir=$1; shift
  [ -f "$dir/CMakeCache.txt" ] || CXX=clang++ CC=clang cmake -S . -B "$dir" -G Ninja \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-g" -DSLAMTUNE_BUILD_BENCH=OFF "${launcher[@]}" "$@" >/dev/null
}
configure build-fuzz -DSLAMTUNE_FUZZ=ON -DSLAMTUNE_SANITIZE=address,undefined
configure build-fuzz-cov -DCMAKE_CXX_FLAGS="-g -fprofile-instr-generate -fcoverage-mapping" \
  -DCMAKE_EXE_LINKER_FLAGS="-fprofile-instr-generate"
targets=() cov_targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); cov_targets+=("fuzz_replay_$h"); done
cmake --build build-fuzz --parallel "$(nproc)" --target "${targets[@]}" >/dev/null
cmake --build build-fuzz-cov --parallel "$(nproc)" --target "${cov_targets[@]}" >/dev/null

# The source files each harness is about: its coverage is counted over these.
sources_of() {
  case "$1" in
    trajectory) echo src/traj/trajectory_io.cpp ;;
    kitti_sequence) echo src/dataset/stereo_sequence.cpp src/dataset/stereo_calibration.cpp ;;
    study_file) echo src/studyfile/study_file.cpp ;;
    target_spec) echo src/target/target_spec.cpp ;;
    search_space) echo src/core/search_space_yaml.cpp src/core/search_space_json.cpp ;;
    settings) echo src/target/settings_writer.cpp ;;
    score_tables) echo src/method/score_tables.cpp src/method/csv_reader.cpp ;;
    stored_trial) echo src/method/train_trial_reader.cpp src/core/search_space_json.cpp ;;
  esac
}
dict_of() {
  case "$1" in
    trajectory|kitti_sequence) echo tests/fuzz/dict/trajectory.dict ;;
    score_tables) echo tests/fuzz/dict/csv.dict ;;
    stored_trial) echo tests/fuzz/dict/json.dict ;;
    *) echo tests/fuzz/dict/yaml.dict ;;
  esac
}

printf '%-15s %12s %10s %8s %9s %s\n' harness executions exec/s corpus findings "line coverage"
for h in "${harnesses[@]}"; do
  corpus=build-fuzz/corpus/$h
  findings=build-fuzz/findings/$h
  mkdir -p "$corpus" "$findings"
  cp -n tests/fuzz/corpus/"$h"/* "$corpus"/ 2>/dev/null || true
  log=build-fuzz/fuzz-$h.log
  # -rss_limit_mb: a reader that needs more than 2 GB for a small input is itself a finding.
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
    build-fuzz/bin/fuzz_"$h" "$corpus" -dict="$(dict_of "$h")" -max_total_time="$seconds" \
    -max_len=8192 -rss_limit_mb=2048 -timeout=10 -artifact_prefix="$findings/" -print_final_stats=1 \
    >"$log" 2>&1 || true
  executions=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  found=$(find "$findings" -type f | wc -l)
  # Coverage: the replay program (no fuzzing engine) over the grown corpus.
  LLVM_PROFILE_FILE=build-fuzz-cov/$h.profraw build-fuzz-cov/bin/fuzz_replay_"$h" "$corpus" >/dev/null 2>&1 || true
  llvm-profdata merge -sparse build-fuzz-cov/"$h".profraw -o build-fuzz-cov/"$h".profdata
  # shellcheck disable=SC2046
  coverage=$(llvm-cov report build-fuzz-cov/bin/fuzz_replay_"$h" -instr-profile=build-fuzz-cov/"$h".profdata \
    $(sources_of "$h") 2>/dev/null | awk '/^TOTAL/ {print $(NF-3)}')
  printf '%-15s %12s %10s %8s %9s %s\n' "$h" "$executions" "$rate" "$(ls "$corpus" | wc -l)" "$found" \
    "${coverage:-?} of $(sources_of "$h")"
done
echo "findings (inputs that crashed, leaked or timed out): build-fuzz/findings/<harness>/; logs: build-fuzz/fuzz-<harness>.log"
