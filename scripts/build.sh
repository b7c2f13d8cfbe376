#!/usr/bin/env bash
# Configures and builds slamtune in build/ (Release). Under CI (CI=true) warnings are errors.
#   scripts/build.sh                 everything (programs, tests, benchmarks)
#   scripts/build.sh TARGET...       only those targets (the main job builds its programs only)
set -euo pipefail
cd "$(dirname "$0")/.."
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DSLAMTUNE_WERROR="$werror"
else
  cmake -S . -B build -DSLAMTUNE_WERROR="$werror" >/dev/null
fi
targets=()
for target in "$@"; do targets+=(--target "$target"); done
cmake --build build --parallel "$(nproc)" "${targets[@]}"
