#!/usr/bin/env bash
# Long fuzzing runs: every harness of tests/fuzz for SECONDS each, or for RUNS executions each
# (libFuzzer, ASan + UBSan), then the line coverage of the code each harness reaches (llvm-cov
# over a coverage build replaying the corpus the run grew). Prints, per harness: executions,
# executions/s, corpus size, findings (crash-*, leak-*, timeout-* files), and the line coverage
# of the parser it fuzzes.
#   bench/fuzz_long.sh [SECONDS] [HARNESS...]          (default 600 s, every harness)
#   bench/fuzz_long.sh --runs RUNS [--max-seconds S] [HARNESS...]
#                                      (e.g. --runs 1000000: each stops at RUNS or S, if given)
#   bench/fuzz_long.sh --coverage-only [HARNESS...]   (the table of the last runs, no fuzzing)
# The harnesses run one after another (one core); on a shared machine run it under nice.
# Builds in build-fuzz/ (clang, -fsanitize=fuzzer,address,undefined) and build-fuzz-cov/
# (clang, -fprofile-instr-generate -fcoverage-mapping). The grown corpora go to
# build-fuzz/corpus/H (seeded from tests/fuzz/corpus/H); copy a finding's input into
# tests/fuzz/corpus/H once it is fixed, so the ordinary suite replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=../tests/fuzz/harnesses.sh
source tests/fuzz/harnesses.sh
limit=()
fuzz=yes
while [ $# -gt 0 ]; do
  case "$1" in
    --coverage-only) fuzz=no; shift ;;
    --runs|--max-seconds)
      case "${2:-}" in ''|*[!0-9]*) echo "fuzz_long: $1 needs a whole number, not '${2:-}'" >&2; exit 2;; esac
      if [ "$1" = --runs ]; then limit+=(-runs="$2"); else limit+=(-max_total_time="$2"); fi
      shift 2 ;;
    *[!0-9]*|'') break ;;
    *) limit+=(-max_total_time="$1"); shift ;;
  esac
done
[ ${#limit[@]} -gt 0 ] || limit=(-max_total_time=600)
all=("${fuzz_harnesses[@]}")
if [ $# -gt 0 ]; then harnesses=("$@"); else harnesses=("${all[@]}"); fi
for h in "${harnesses[@]}"; do
  [ -f "tests/fuzz/fuzz_$h.cpp" ] || { echo "fuzz_long: no harness '$h' (have: ${all[*]})" >&2; exit 2; }
done
command -v clang++ >/dev/null || { echo "fuzz_long: needs clang++ (apt-get install clang libclang-rt-14-dev llvm)" >&2; exit 2; }
[ -n "${CCACHE_BASEDIR:-}" ] || export CCACHE_BASEDIR="$PWD"

fuzz_configure build-fuzz -DSLAMTUNE_FUZZ=ON -DSLAMTUNE_SANITIZE=address,undefined
fuzz_configure build-fuzz-cov -DCMAKE_CXX_FLAGS="-g -fprofile-instr-generate -fcoverage-mapping" \
  -DCMAKE_EXE_LINKER_FLAGS="-fprofile-instr-generate"
targets=() cov_targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); cov_targets+=("fuzz_replay_$h"); done
[ "$fuzz" = no ] || cmake --build build-fuzz --parallel "$(nproc)" --target "${targets[@]}" >/dev/null

# The inputs the harnesses write go to memory, not to disk (the trajectory and sequence
# harnesses write every input to a file).
[ -d /dev/shm ] && export TMPDIR=/dev/shm
for h in "${harnesses[@]}"; do
  [ "$fuzz" = yes ] || break
  corpus=build-fuzz/corpus/$h
  findings=build-fuzz/findings/$h
  mkdir -p "$corpus" "$findings"
  cp -n tests/fuzz/corpus/"$h"/* "$corpus"/ 2>/dev/null || true
  echo "fuzz_long: fuzz_$h ${limit[*]} (log build-fuzz/fuzz-$h.log)" >&2
  # -rss_limit_mb: a reader that needs more than 2 GB for a small input is itself a finding.
  # -timeout=60 (wall clock): under nice on a shared machine an input of 0.2 s CPU can wait 12 s.
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
    build-fuzz/bin/fuzz_"$h" "$corpus" -dict="$(fuzz_dict_of "$h")" "${limit[@]}" \
    -max_len=8192 -rss_limit_mb=2048 -timeout=60 -artifact_prefix="$findings/" -print_final_stats=1 \
    >build-fuzz/fuzz-"$h".log 2>&1 || true
done

# Coverage, once every harness has run (its build waits until the fuzzing is done): the replay
# program of each harness (no fuzzing engine) over the corpus its run grew.
cmake --build build-fuzz-cov --parallel "$(nproc)" --target "${cov_targets[@]}" >/dev/null
printf '%-15s %12s %10s %8s %9s %s\n' harness executions exec/s corpus findings "line coverage"
for h in "${harnesses[@]}"; do
  corpus=build-fuzz/corpus/$h
  log=build-fuzz/fuzz-$h.log
  [ -f "$log" ] || { echo "fuzz_long: no run of $h yet ($log)" >&2; continue; }
  executions=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  # slow-unit-* files are inputs libFuzzer found slow, not failures.
  found=$(find build-fuzz/findings/"$h" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
    -o -name 'oom-*' \) | wc -l)
  LLVM_PROFILE_FILE=build-fuzz-cov/$h.profraw build-fuzz-cov/bin/fuzz_replay_"$h" "$corpus" >/dev/null 2>&1 || true
  llvm-profdata merge -sparse build-fuzz-cov/"$h".profraw -o build-fuzz-cov/"$h".profdata
  # shellcheck disable=SC2046
  coverage=$(llvm-cov report build-fuzz-cov/bin/fuzz_replay_"$h" -instr-profile=build-fuzz-cov/"$h".profdata \
    $(fuzz_sources_of "$h") 2>/dev/null | awk '/^TOTAL/ {print $(NF-3)}')
  printf '%-15s %12s %10s %8s %9s %s\n' "$h" "$executions" "$rate" "$(ls "$corpus" | wc -l)" "$found" \
    "${coverage:-?} of $(fuzz_sources_of "$h")"
done
echo "findings (inputs that crashed, leaked or timed out): build-fuzz/findings/<harness>/; logs: build-fuzz/fuzz-<harness>.log"
