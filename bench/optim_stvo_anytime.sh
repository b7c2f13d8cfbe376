#!/usr/bin/env bash
# Anytime curves of the thesis GA and of BOHB on stvo (issue 5, goal 2): 5 parameters by the
# thesis rule, a short synthetic training sequence, best full-fidelity ATE so far against runs.
# Goal: BOHB reaches the GA's final best in <= 20 % of the GA's runs.
#
#   bench/optim_stvo_anytime.sh [BUILD_DIR] [OUT_DIR]   (defaults: build, /tmp/optim-stvo)
#   POP=200 GENS=15 FRAMES=120 WORKERS=2 bench/optim_stvo_anytime.sh build-optim
#
# POP x GENS stvo runs for the GA (thesis: 200 x 15 = 3,000; hours on 2 cores), BOHB gets
# BOHB_SHARE (default 0.5) of the GA's runs, frames resource R = 9 (prefixes of at least 20
# frames). Re-running continues the stored study. Prints both curves at 5 % steps of the GA's
# runs and the fraction of the GA's runs BOHB needed (counted in runs, and in frames-weighted
# runs, since a prefix run is cheaper).
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
out=${2:-/tmp/optim-stvo}
pop=${POP:-200}
gens=${GENS:-15}
frames=${FRAMES:-120}
workers=${WORKERS:-2}
share=${BOHB_SHARE:-0.5}
bohb_r=${BOHB_R:-9}           # max_resource: the smallest prefix is 1/BOHB_R of the frames
tpe_share=${TPE_SHARE:-0}     # > 0: also TPE (model-based, full fidelity) on that share
slamtune=$build/bin/slamtune
[ -x "$slamtune" ] && [ -x "$build/bin/stvo" ] || { echo "build slamtune and stvo first" >&2; exit 2; }
mkdir -p "$out/data"
[ -f "$out/data/train/poses.txt" ] || "$slamtune" synth --out "$out/data/train" --preset small \
  --frames "$frames" --trajectory curves --seed 21 --quiet

ga_runs=$((pop * gens))
bohb_runs=$(python3 -c "print(max(1, int($ga_runs * $share)))")
tpe_runs=$(python3 -c "print(int($ga_runs * $tpe_share))")
cat > "$out/study.yaml" <<EOF
study: optim-stvo-anytime
seed: 5
workers: $workers
target: {kind: stvo, timeout: 120s, min_tracked_fraction: 0.9}
sequences:
  train: {path: data/train, frames: "0:$frames"}
space:
  ORBextractor.nFeatures: {rule: thesis}
  ORBextractor.iniThFAST: {rule: thesis}
  ORBextractor.nLevels: {rule: thesis}
  Stereo.TH_ORB: {rule: thesis}
  Tracking.localMapWindow: {rule: thesis}
objective: {metric: ate_rmse, align: se3}
steps:
  - train:
      name: bohb
      sequences: [train]
      parameters: space
      optimizer: {kind: bohb, max_resource: $bohb_r, eta: 3, resource: frames, iterations: 0}
      budget: {runs: $bohb_runs}
EOF
if [ "$tpe_runs" -gt 0 ]; then
  cat >> "$out/study.yaml" <<EOF
  - train:
      name: tpe
      sequences: [train]
      parameters: space
      optimizer: {kind: tpe}
      budget: {runs: $tpe_runs}
EOF
fi
# The GA last: the short BOHB and TPE curves exist early in a long run.
cat >> "$out/study.yaml" <<EOF
  - train:
      name: ga
      sequences: [train]
      parameters: space
      optimizer: {kind: ga, population: $pop, generations: $gens}
      budget: {runs: $ga_runs}
EOF
"$slamtune" study run "$out/study.yaml" --resume --work "$out/runs"
"$slamtune" export "$out/study.yaml" --format csv --out "$out/csv" > /dev/null

python3 - "$out/csv" "$ga_runs" <<'PY'
import csv, math, sys
folder, ga_total = sys.argv[1], int(sys.argv[2])
def curve(name):
    # (runs so far, frames-weighted runs so far, best full-fidelity objective so far)
    points, runs, weighted, best = [], 0, 0.0, math.inf
    with open(f"{folder}/train_{name}.csv") as f:
        for row in csv.DictReader(f):
            n = int(row["runs"] or 0)
            runs += n
            weighted += n * float(row["frames_fraction"] or 1)
            if row["objective"] and not row["failure"] and float(row["frames_fraction"] or 1) >= 1:
                best = min(best, float(row["objective"]))
            points.append((runs, weighted, best))
    return points
import os
ga, bohb = curve("ga"), curve("bohb")
tpe = curve("tpe") if os.path.exists(f"{folder}/train_tpe.csv") else None
target = ga[-1][2]
print(f"GA: {ga[-1][0]} runs, final best ATE {target:.5f} m")
print("| % of GA runs | runs | GA best | BOHB best |" + (" TPE best |" if tpe else "") +
      "\n|---:|---:|---:|---:|" + ("---:|" if tpe else ""))
def at(points, r):
    best = math.inf
    for p in points:
        if p[0] > r: break
        best = p[2]
    return best
for pct in range(5, 105, 5):
    r = ga_total * pct / 100
    print(f"| {pct} | {int(r)} | {at(ga, r):.5f} | {at(bohb, r):.5f} |" +
          (f" {at(tpe, r):.5f} |" if tpe else ""))
hit = next((p for p in bohb if p[2] <= target), None)
if hit:
    print(f"BOHB reached the GA's final best after {hit[0]} runs = {100 * hit[0] / ga_total:.1f} % "
          f"of the GA's runs ({100 * hit[1] / ga_total:.1f} % frames-weighted); goal <= 20 %")
else:
    print(f"BOHB did not reach the GA's final best within {bohb[-1][0]} runs "
          f"({100 * bohb[-1][0] / ga_total:.1f} % of the GA's); best {bohb[-1][2]:.5f}")
if tpe:
    hit = next((p for p in tpe if p[2] <= target), None)
    print(f"TPE reached the GA's final best after {hit[0]} runs = {100 * hit[0] / ga_total:.1f} %"
          if hit else f"TPE did not reach the GA's final best within {tpe[-1][0]} runs")
PY
