#!/usr/bin/env bash
# Installs everything slamtune needs to build, test and benchmark on Debian 12.
# Idempotent: packages already present are skipped by apt-get; safe to re-run.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev
  libopencv-dev libceres-dev
  libsqlite3-dev sqlite3 libxlsxwriter-dev libpng-dev libjpeg62-turbo-dev libdeflate-dev libcairo2-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  time hyperfine
  chromium chromium-driver
)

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
