#!/usr/bin/env bash
# Throughput through Slurm with 1 and 2 workers (issue 17: a study of 1-second runs gets >= 1.8x
# with 2 workers). The one-node cluster of scripts/slurm-single-node.sh (root) and a private
# PostgreSQL server; the runs are fake_slam spinning one CPU for 1 s, RUNS of them in one step.
#   sudo bash bench/slurm_speedup.sh [RUNS]     (default 24)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-24}
work=$(mktemp -d /tmp/slamtune-slurm-speedup-XXXXXX)
chmod 755 "$work"  # the server runs as the postgres user
bin=$PWD/build/bin
url=$(bash scripts/postgres-private.sh up "$work/pg")
export SLURM_CONF=$(bash scripts/slurm-single-node.sh up "$work/slurm")
trap 'bash scripts/slurm-single-node.sh down "$work/slurm"; bash scripts/postgres-private.sh down "$work/pg"; rm -rf "$work"' EXIT
for s in a b; do "$bin/slamtune" synth --preset small --frames 10 --quiet --out "$work/$s"; done
for workers in 1 2; do
  psql "$url" -qc "CREATE DATABASE w$workers"
  cat >"$work/study-$workers.yaml" <<YAML
study: speedup
seed: 1
storage: ${url%/*}/w$workers
target:
  kind: command
  executable: $bin/fake_slam
  command: ["{executable}", --mode, spin, --cpu-ms, "1000", --truth, "{sequence}/poses.txt",
            --frames, "10", --output, "{output}", --seed, "{seed}", --noise, "{param:noise}"]
  parameters:
    - {name: noise, type: float, default: 0.05, min: 0}
sequences: {a: a, b: b}
space:
  noise: {type: float, min: 0.01, max: 0.1}
steps:
  - baseline: {sequences: [a, b], repeats: $((runs / 2))}
YAML
  start=$(date +%s.%N)
  "$bin/slamtune" study run "$work/study-$workers.yaml" --executor slurm --workers "$workers" \
    --quiet --work "$work/runs-$workers" >"$work/driver-$workers.log" 2>&1 || {
    cat "$work/driver-$workers.log"
    exit 1
  }
  end=$(date +%s.%N)
  seconds=$(echo "$end - $start" | bc -l)
  printf '%d worker(s): %d runs of 1 s in %.1f s = %.2f runs/s\n' "$workers" "$runs" "$seconds" \
    "$(echo "$runs / $seconds" | bc -l)"
done
