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
# ccache, when installed, keeps compiled objects between builds and clones (paths hashed
# relative to this checkout): a rebuild of unchanged sources costs seconds, not 15 minutes.
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD"
fi
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DSLAMTUNE_WERROR="$werror"
else
  cmake -S . -B build -DSLAMTUNE_WERROR="$werror" >/dev/null
fi
targets=()
for target in "$@"; do targets+=(--target "$target"); done
cmake --build build --parallel "$(nproc)" "${targets[@]}"
