#!/usr/bin/env bash
# The main job's fourteen sequences, in one place: two for training, eight for validation and
# four for testing, each with its own seed, all in one domain (examples/main-job.yaml says why):
# small (640x192) streets at dusk, seen by a camera that gets a quarter of the light
# (`--light 0.25`: photon shot noise of 20 electrons per grey level, read noise 3 electrons,
# analogue gain 1, so the images are as dark as their light). The validation race takes the
# sequence as its unit of evidence, so it needs many sequences; they are short and cheap.
# The main job (scripts/run-main-job-study.sh) and the optimiser benchmark on its problem
# (bench/optim_domain_shift.sh) both make them here, so they are the same problem. A sequence
# already there (poses.txt written) is kept.
#   scripts/synth-main-job-sequences.sh SLAMTUNE DATA_DIR
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 SLAMTUNE DATA_DIR" >&2; exit 2; }
slamtune=$1
data=$2
mkdir -p "$data"
# name frames trajectory seed; two at a time (one rendering thread each: 2 cores).
synth() {
  if [ ! -f "$data/$1/poses.txt" ]; then
    echo "== synth $1 ($2 frames, $3)"
    "$slamtune" synth --out "$data/$1" --preset small --frames "$2" --trajectory "$3" \
      --seed "$4" --light 0.25 --electrons-per-level 20 --read-noise 3 --gain 1 --noise 0 \
      --threads 1 --quiet > /dev/null
  fi
}
# Two at a time; `wait PID` passes a failed synth on to set -e.
both() {
  synth $1 & local first=$!
  synth $2 & local second=$!
  wait "$first"
  wait "$second"
}
both "train-a 50 curves 41" "train-b 50 straight 42"
both "val-1 40 curves 51" "val-2 40 straight 52"
both "val-3 40 curves 53" "val-4 40 straight 54"
both "val-5 40 curves 55" "val-6 40 straight 56"
both "val-7 40 curves 57" "val-8 40 straight 58"
both "test-a 50 curves 61" "test-b 50 straight 62"
both "test-c 50 curves 63" "test-d 50 straight 64"
