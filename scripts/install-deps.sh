#!/usr/bin/env bash
# Installs what slamtune needs on Debian 12. Idempotent: packages already present are skipped;
# safe to re-run.
#   scripts/install-deps.sh             everything: build, tests (Chromium for the browser
#                                       checks, a PostgreSQL server and a one-node Slurm
#                                       cluster for the storage and cluster tests, clang and
#                                       libFuzzer for the fuzz harnesses), benchmarks
#   scripts/install-deps.sh --main-job  only what building and running the main job needs, so a
#                                       fresh machine's first command spends its time on the job
set -euo pipefail

build_and_run=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev
  libvalijson-dev libutfcpp-dev
  libopencv-dev libceres-dev
  libsqlite3-dev sqlite3 libpqxx-dev libxlsxwriter-dev libpng-dev libjpeg62-turbo-dev libdeflate-dev
  libcairo2-dev libboost-dev
  libcpp-httplib-dev libsimdjson-dev
  librosbag-storage-dev libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev
  libgtest-dev libgmock-dev
  # The Python package (src/python, python/slamtune) for Debian's /usr/bin/python3, and what
  # its DataFrames, plots and tests use.
  pybind11-dev python3-dev python3-venv python3-numpy python3-pandas python3-matplotlib
  python3-pytest
)
tests_and_bench=(
  clang-format libbenchmark-dev
  clang libclang-rt-14-dev llvm
  time hyperfine
  chromium chromium-driver
  postgresql postgresql-client
  slurm-wlm munge
)

packages=("${build_and_run[@]}")
case "${1:-}" in
  --main-job) ;;
  "") packages+=("${tests_and_bench[@]}") ;;
  *) echo "install-deps: unknown option '$1' (use --main-job or nothing)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
