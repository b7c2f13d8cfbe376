#!/usr/bin/env bash
# A train step of 1-second runs on a study file without `workers:` (issue 32): the wall time of
# the driver with 1 and 2 workers, through the one-node Slurm cluster (--executor slurm
# --workers N) and through `slamtune worker` processes started by hand (--executor workers,
# N workers with --jobs 1). Goal: 2 workers take <= 0.6 of the time of 1. Before issue 32 the
# driver queued one trial at a time and 2 workers took turns (ratio ~1.0).
# Needs root (slurmd) and a private PostgreSQL server; the runs are fake_slam spinning for 1 s.
#   sudo bash bench/train_speedup.sh [RUNS]     (default 16)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-16}
work=$(mktemp -d /tmp/slamtune-train-speedup-XXXXXX)
chmod 755 "$work"  # the server runs as the postgres user
bin=${SLAMTUNE_BIN:-$PWD/build/bin}  # another build to compare with: SLAMTUNE_BIN=DIR
url=$(bash scripts/postgres-private.sh up "$work/pg")
export SLURM_CONF=$(bash scripts/slurm-single-node.sh up "$work/slurm")
trap 'bash scripts/slurm-single-node.sh down "$work/slurm"; bash scripts/postgres-private.sh down "$work/pg"; rm -rf "$work"' EXIT
"$bin/slamtune" synth --preset small --frames 10 --quiet --out "$work/a"
declare -A seconds
for executor in slurm workers; do
  for workers in 1 2; do
    db=${executor}_$workers
    psql "$url" -qc "CREATE DATABASE $db"
    storage=${url%/*}/$db
    cat >"$work/study-$db.yaml" <<YAML
study: train-speedup
seed: 1
storage: $storage
target:
  kind: command
  executable: $bin/fake_slam
  command: ["{executable}", --mode, spin, --cpu-ms, "1000", --truth, "{sequence}/poses.txt",
            --frames, "10", --output, "{output}", --seed, "{seed}", --noise, "{param:noise}"]
  parameters:
    - {name: noise, type: float, default: 0.05, min: 0}
sequences: {a: a}
space:
  noise: {type: float, min: 0.01, max: 0.1}
steps:
  - train: {name: rs, sequences: [a], optimizer: {kind: random}, budget: {runs: $runs},
            parameters: space}
YAML
    pids=()
    start=$(date +%s.%N)
    if [ "$executor" = workers ]; then
      for i in $(seq "$workers"); do
        "$bin/slamtune" worker --storage "$storage" --study train-speedup --jobs 1 \
          --idle-exit 3 --quiet --work "$work/runs-$db" >"$work/worker-$db-$i.log" 2>&1 &
        pids+=($!)
      done
    fi
    "$bin/slamtune" study run "$work/study-$db.yaml" --executor "$executor" --workers "$workers" \
      --quiet --work "$work/runs-$db" >"$work/driver-$db.log" 2>&1 || {
      cat "$work/driver-$db.log"
      exit 1
    }
    end=$(date +%s.%N)
    for pid in "${pids[@]}"; do wait "$pid"; done
    seconds[$db]=$(echo "$end - $start" | bc -l)
    printf -- '--executor %-7s with %d worker(s): %d train runs of 1 s in %.1f s\n' "$executor" \
      "$workers" "$runs" "${seconds[$db]}"
  done
  printf -- '--executor %-7s: 2 workers take %.2f of the time of 1 (goal <= 0.6)\n' "$executor" \
    "$(echo "${seconds[${executor}_2]} / ${seconds[${executor}_1]}" | bc -l)"
done
