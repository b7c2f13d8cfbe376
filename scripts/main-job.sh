#!/usr/bin/env bash
# The first command of a fresh clone: installs the dependencies, builds slamtune, then evaluates
# a trajectory pair it generates (until the tuning pipeline is wired in here).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
slamtune=build/bin/slamtune
out=build/main-job
mkdir -p "$out"
echo "== generating a 5000-pose ground truth and an estimate of it (scale 1.02, offset, drift, noise)"
"$slamtune" traj generate "$out/reference.tum" "$out/estimate.tum" --poses 5000 --seed 1
"$slamtune" traj info "$out/reference.tum"
echo "== slamtune ape --align sim3"
"$slamtune" ape "$out/reference.tum" "$out/estimate.tum" --align sim3 --plot "$out/ape.svg"
echo "== slamtune rpe --delta 10 --unit meters"
"$slamtune" rpe "$out/reference.tum" "$out/estimate.tum" --delta 10 --unit meters
echo "== slamtune drift"
"$slamtune" drift "$out/reference.tum" "$out/estimate.tum"
echo "main-job: done; top view of the aligned estimate in $out/ape.svg"
