#!/usr/bin/env bash
# Installs the Python package `slamtune` into a virtual environment, without the internet:
#   bash scripts/install-python.sh [VENV]          (default: .venv in this checkout)
#   VENV/bin/python -c 'import slamtune'
#
# Debian 12's /usr/bin/python3 is "externally managed" (PEP 668, /usr/lib/python3.11/
# EXTERNALLY-MANAGED): pip refuses to install into it, so that apt stays the one owner of
# /usr/lib/python3. The package therefore goes into a venv made with --system-site-packages:
# the venv sees Debian's numpy, pandas, matplotlib and pytest (apt, scripts/install-deps.sh)
# and adds only slamtune. Nothing is downloaded: the modules are built here with CMake
# (pybind11-dev) and copied into the venv's site-packages by `cmake --install`; no pip, no
# index. Re-running updates the installed package in place.
set -euo pipefail
venv="$(realpath -m "${1:-$(dirname "$0")/../.venv}")"
cd "$(dirname "$0")/.."
if [ ! -x "$venv/bin/python" ]; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
if [ "$("$venv/bin/python" -c 'import sys; print(sys.base_prefix)')" != "/usr" ]; then
  echo "install-python: $venv is not a venv of Debian's /usr/bin/python3; give another folder" >&2
  exit 2
fi
# The package, and the programs its examples call (slamtune synth, stvo).
bash scripts/build.sh slamtune_python slamtune slamtune-full
cmake --install build --component python --prefix "$venv" >/dev/null
"$venv/bin/python" -c 'import slamtune, sys; print("install-python: slamtune in", sys.prefix)'
