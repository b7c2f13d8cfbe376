#!/usr/bin/env bash
# The first command of a fresh clone: installs the dependencies, builds slamtune, then runs the
# main job: synthesises two training, eight validation and four test sequences of a camera in
# poor light and runs the whole thesis pipeline on the embedded stereo SLAM
# (examples/main-job.yaml), ending with the HTML report and the recommendation.
# Re-running continues the stored study; delete build/main-job to start afresh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --main-job
# Only the programs the main job runs (the tests and benchmarks are built by scripts/test.sh).
bash scripts/build.sh slamtune slamtune-full stvo
bash scripts/run-main-job-study.sh build
