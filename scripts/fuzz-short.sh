#!/usr/bin/env bash
# Every libFuzzer harness of tests/fuzz for a fixed number of executions under ASan + UBSan
# (CI; the long runs are bench/fuzz_long.sh):
#   scripts/fuzz-short.sh [RUNS] [HARNESS...]      (default 10000 executions, every harness)
# Each starts from its corpus (tests/fuzz/corpus/H, left unchanged: what the run adds goes to
# build-fuzz/short/H) with its dictionary. Exit 1 when a harness crashes, leaks, times out or
# breaks a property; the input that did is in build-fuzz/short-findings/H/.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=../tests/fuzz/harnesses.sh
source tests/fuzz/harnesses.sh
runs=${1:-10000}
shift || true
case "$runs" in '' | *[!0-9]*) echo "fuzz-short: RUNS must be a whole number, not '$runs'" >&2; exit 2 ;; esac
if [ $# -gt 0 ]; then harnesses=("$@"); else harnesses=("${fuzz_harnesses[@]}"); fi
command -v clang++ >/dev/null || { echo "fuzz-short: needs clang++ (scripts/install-deps.sh)" >&2; exit 2; }
[ -n "${CCACHE_BASEDIR:-}" ] || export CCACHE_BASEDIR="$PWD"
fuzz_configure build-fuzz -DSLAMTUNE_FUZZ=ON -DSLAMTUNE_SANITIZE=address,undefined
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build build-fuzz --parallel "$(nproc)" --target "${targets[@]}"
# The inputs the harnesses write go to memory, not to disk.
[ -d /dev/shm ] && export TMPDIR=/dev/shm
failed=()
for h in "${harnesses[@]}"; do
  grown=build-fuzz/short/$h findings=build-fuzz/short-findings/$h
  rm -rf "$grown" "$findings"
  mkdir -p "$grown" "$findings"
  log=build-fuzz/short-$h.log
  start=$SECONDS
  # New inputs go to the first folder given; the checked-in corpus is only read.
  if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
    build-fuzz/bin/fuzz_"$h" "$grown" tests/fuzz/corpus/"$h" -dict="$(fuzz_dict_of "$h")" \
    -runs="$runs" -seed=1 -max_len=8192 -rss_limit_mb=2048 -timeout=30 \
    -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1; then
    status=ok
  else
    status=FAILED
    failed+=("$h")
  fi
  executions=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  printf 'fuzz-short: %-15s %s, %s executions in %d s\n' "$h" "$status" "$executions" $((SECONDS - start))
done
if [ ${#failed[@]} -gt 0 ]; then
  for h in "${failed[@]}"; do
    echo "--- fuzz_$h (log build-fuzz/short-$h.log, input in build-fuzz/short-findings/$h/):"
    tail -40 build-fuzz/short-"$h".log
  done
  exit 1
fi
