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
bohb_r=${BOHB_R:-9}           # max_resource: frames: smallest prefix 1/R; repeats: up to R runs
bohb_resource=${BOHB_RESOURCE:-frames}  # frames (prefixes) or repeats (runs averaged)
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
      optimizer: {kind: bohb, max_resource: $bohb_r, eta: 3, resource: $bohb_resource, iterations: 0}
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
def full_repeats(name):
    # With the repeats resource only trials at the most repeats are at full fidelity.
    with open(f"{folder}/train_{name}.csv") as f:
        return max((int(row["repeats"] or 1) for row in csv.DictReader(f)), default=1)
def curve(name):
    # (runs so far, frames-weighted runs so far, best full-fidelity objective so far)
    points, runs, weighted, best = [], 0, 0.0, math.inf
    most = full_repeats(name)
    with open(f"{folder}/train_{name}.csv") as f:
        for row in csv.DictReader(f):
            n = int(row["runs"] or 0)
            runs += n
            weighted += n * float(row["frames_fraction"] or 1)
            if (row["objective"] and not row["failure"] and
                    float(row["frames_fraction"] or 1) >= 1 and int(row["repeats"] or 1) >= most):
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

# The training objective is one run per config with the study's seed, and stvo's ATE on a short
# sequence depends on the seed about as much as on the parameters (RANSAC). So "best so far"
# partly measures luck. Each optimiser's incumbents (the configs it would hand out, every time
# its best improved) are re-run REEVAL times on held-out seeds: the mean is the config's real
# quality, and the goal is checked on it too.
reeval=${REEVAL:-5}
[ "$reeval" -gt 0 ] || exit 0
echo "kind: stvo" > "$out/target.yaml"
python3 - "$out" "$ga_runs" "$reeval" "$frames" "$slamtune" <<'PY'
import csv, json, math, os, subprocess, sys
out, ga_total, reeval, frames, slamtune = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
cache_file = f"{out}/reeval.json"
cache = json.load(open(cache_file)) if os.path.exists(cache_file) else {}
def incumbents(name):
    runs, best, points = 0, math.inf, []
    with open(f"{out}/csv/train_{name}.csv") as f:
        most = max((int(row["repeats"] or 1) for row in csv.DictReader(f)), default=1)
    with open(f"{out}/csv/train_{name}.csv") as f:
        for row in csv.DictReader(f):
            runs += int(row["runs"] or 0)
            full = float(row["frames_fraction"] or 1) >= 1 and int(row["repeats"] or 1) >= most
            if row["objective"] and not row["failure"] and full and float(row["objective"]) < best:
                best = float(row["objective"])
                points.append((runs, best, row["config"]))
    return points
def reevaluate(config):
    if config not in cache:
        sets = [a for kv in config.split(",") if kv for a in ("--set", kv)]
        result = subprocess.run([slamtune, "run", "--target", f"{out}/target.yaml", "--sequence",
                                 f"{out}/data/train", "--frames", f"0:{frames}", "--repeats",
                                 str(reeval), "--seed", "1000", "--json", "--progress", "none"]
                                + sets, capture_output=True, text=True, check=True)
        s = json.loads(result.stdout)["statistics"]
        cache[config] = {"mean": s["ate_rmse"]["mean"] if s["ok"] else None, "failed": s["failed"]}
        json.dump(cache, open(cache_file, "w"), indent=1)
    return cache[config]
names = [n for n in ("ga", "bohb", "tpe") if os.path.exists(f"{out}/csv/train_{n}.csv")]
curves = {}
for n in names:
    curves[n] = [(r, b, reevaluate(c)) for r, b, c in incumbents(n)]
def at(points, r):
    best = None
    for p in points:
        if p[0] > r: break
        best = p
    return best
def cell(p):
    if not p: return "-"
    m = p[2]["mean"]
    return f"{p[1]:.4f} / {m:.4f}" + (f" ({p[2]['failed']} failed)" if p[2]["failed"] else "") if m is not None else f"{p[1]:.4f} / failed"
print(f"\nIncumbents re-run {reeval} times on held-out seeds: study-seed ATE / held-out mean ATE")
print("| % of GA runs | runs | " + " | ".join(n.upper() for n in names) + " |")
print("|---:|---:|" + "---:|" * len(names))
for pct in (5, 10, 15, 20, 30, 40, 60, 80, 100):
    r = ga_total * pct / 100
    print(f"| {pct} | {int(r)} | " + " | ".join(cell(at(curves[n], r)) for n in names) + " |")
ga_final = curves["ga"][-1][2]["mean"]
print(f"GA's final incumbent: held-out mean ATE {ga_final:.5f} m")
for n in names[1:]:
    hit = next((p for p in curves[n] if p[2]["mean"] is not None and p[2]["mean"] <= ga_final), None)
    print(f"{n.upper()}: " + (f"an incumbent as good on held-out seeds after {hit[0]} runs = "
                              f"{100 * hit[0] / ga_total:.1f} % of the GA's runs (goal <= 20 %)"
                              if hit else f"no incumbent as good on held-out seeds within "
                              f"{curves[n][-1][0] if curves[n] else 0} runs"))
PY
