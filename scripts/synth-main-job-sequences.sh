#!/usr/bin/env bash
# The main job's seven sequences, in one place: two for training, two for validation, three
# for testing, each with its own seed, all in one domain (examples/main-job.yaml says why): small
# (640x192) streets seen by a noisy, slow-shutter camera with drifting exposure. The main job
# (scripts/run-main-job-study.sh) and the optimiser benchmark on its problem
# (bench/optim_domain_shift.sh) both make them here, so they are the same problem. A sequence
# already there (poses.txt written) is kept.
#   scripts/synth-main-job-sequences.sh SLAMTUNE DATA_DIR
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 SLAMTUNE DATA_DIR" >&2; exit 2; }
slamtune=$1
data=$2
mkdir -p "$data"
# name frames trajectory seed
synth() {
  if [ ! -f "$data/$1/poses.txt" ]; then
    echo "== synth $1 ($2 frames, $3)"
    "$slamtune" synth --out "$data/$1" --preset small --frames "$2" --trajectory "$3" \
      --seed "$4" --noise 6 --motion-blur --exposure-drift 0.3 --threads 2 --quiet
  fi
}
synth train-a 50 curves 41
synth train-b 50 straight 42
synth val-a 50 curves 43
synth val-b 50 straight 44
synth test-a 50 curves 45
synth test-b 50 straight 46
synth test-c 50 curves 47
