#!/usr/bin/env bash
# The test suite under sanitizers, in a build folder of its own:
#   scripts/test-sanitized.sh [address,undefined | thread] [CTEST_ARGS...]
#     address,undefined (default)  AddressSanitizer + UndefinedBehaviorSanitizer, build-asan/
#     thread                       ThreadSanitizer, build-tsan/ (give -R for the concurrent tests)
# Any report fails the test that caused it (-fno-sanitize-recover=all, halt_on_error). The
# benchmarks are not built; with TARGETS="test_study test_serve ..." only those targets are
# (what the ctest regex given needs), e.g. for ThreadSanitizer:
#   TARGETS="test_study test_method test_serve slamtune slamtune-full fake_slam" \
#     scripts/test-sanitized.sh thread -R 'Executor|RunJob|Progress|Cluster|Serve'
# Suppressions, each with its reason, in scripts/sanitizer-*.supp.
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-address,undefined}
shift || true
case "$kind" in
  address,undefined|undefined,address) dir=build-asan ;;
  thread) dir=build-tsan ;;
  *) echo "test-sanitized: '$kind' is not a sanitizer set: use address,undefined or thread" >&2; exit 2 ;;
esac
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD"
fi
if [ ! -f "$dir/CMakeCache.txt" ]; then
  # -O1 -g1: stacks a person can read (functions, files and lines: -g1 is the line tables,
  # without the types and variables of -g, which make CI's cold build slower) at a speed the
  # suite can bear. No Python module: an instrumented extension cannot load into the
  # uninstrumented python3 (the sanitizer runtime must come first), and the C++ it binds is in
  # the suite already.
  cmake -S . -B "$dir" "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" -DSLAMTUNE_SANITIZE="$kind" -DSLAMTUNE_BUILD_BENCH=OFF \
    -DSLAMTUNE_PYTHON=OFF
fi
targets=()
for target in ${TARGETS:-}; do targets+=(--target "$target"); done
cmake --build "$dir" --parallel "$(nproc)" "${targets[@]}"
supp="$PWD/scripts"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$supp/sanitizer-leak.supp"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/sanitizer-thread.supp"
ctest --test-dir "$dir" --output-on-failure --parallel "$(nproc)" --timeout 1800 "$@"
