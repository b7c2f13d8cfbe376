#!/usr/bin/env bash
# Anytime curves of the thesis GA, BOHB and TPE on stvo (issue 5, goal 2): 5 parameters by the
# thesis rule, a short synthetic training sequence, best ATE so far against SLAM runs.
# Goal: BOHB reaches the GA's final best in <= 20 % of the GA's runs.
#
#   bench/optim_stvo_anytime.sh [BUILD_DIR] [OUT_DIR]   (defaults: build, /tmp/optim-stvo)
#   POP=20 GENS=15 FRAMES=60 SEEDS="5 6 7 8" bench/optim_stvo_anytime.sh build /tmp/os
#
# One study per optimiser seed, so that a claim does not rest on one lucky seed:
# - GA_SEEDS (default 5): the thesis GA, POP x GENS runs (thesis 200 x 15 = 3,000);
# - SEEDS (default "5 6 7 8"): BOHB (resource BOHB_RESOURCE, max resource BOHB_R, eta 3) on
#   BOHB_SHARE (default 0.2) of the GA's runs, TPE on TPE_SHARE (default 0.2; 0 = no TPE) and
#   random search on RANDOM_SHARE (default 0); all three with CONFIRM_RUNS (default 1): a
#   config needs that many runs, re-runs paid from the budget, before it can be the incumbent.
#   GRID_SHARE and HYPERBAND_SHARE (default 0) add grid search and Hyperband (HYPERBAND_R,
#   default 3, on BOHB_RESOURCE) to the same studies, for the curves of every optimiser.
# BOHB_OPTIONS adds keys to BOHB's optimizer map (with a TAG naming the study set).
# A study's `seed:` drives both its optimiser and its training runs' seeds, so the seeds give
# independent replicates. Re-running continues the stored studies (the runs are not repeated).
#
# The training objective is one run (or a few, for the repeats resource) per config, so the best
# training value so far is partly luck. Every incumbent (each config an optimiser would hand out,
# whenever its best improved) is therefore re-run REEVAL (default 10) times on held-out seeds,
# and the goal is judged on that mean: the GA's final incumbent's held-out mean is the target.
# The configs that decide the goal (each GA seed's final incumbent, each optimiser's incumbent
# at 20 %) are then re-run CONFIRM (default 30) times on other fresh seeds, an estimate that
# played no part in picking them, and compared with a 95 % interval of the difference.
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
out=${2:-/tmp/optim-stvo}
pop=${POP:-200}
gens=${GENS:-15}
frames=${FRAMES:-60}
workers=${WORKERS:-2}
ga_seeds=${GA_SEEDS:-5}
seeds=${SEEDS:-5 6 7 8}
share=${BOHB_SHARE:-0.2}
bohb_r=${BOHB_R:-3}                       # frames: smallest prefix 1/R; repeats: up to R runs
bohb_resource=${BOHB_RESOURCE:-repeats}   # repeats (runs averaged) or frames (prefixes)
tpe_share=${TPE_SHARE:-0.2}
grid_share=${GRID_SHARE:-0}
hyperband_share=${HYPERBAND_SHARE:-0}
hyperband_r=${HYPERBAND_R:-3}
random_share=${RANDOM_SHARE:-0}  # > 0: random search too, the baseline model-based search must beat
reeval=${REEVAL:-10}
confirm=${CONFIRM:-30}   # fresh seeds for the final comparison (0 = none)
confirm_runs=${CONFIRM_RUNS:-1}  # optimizer confirm_runs of BOHB, TPE and random search
bohb_options=${BOHB_OPTIONS:-}  # more keys of BOHB's optimizer map, e.g. "min_bandwidth: 0.02"
slamtune=$build/bin/slamtune
[ -x "$slamtune" ] && [ -x "$build/bin/stvo" ] || { echo "build slamtune and stvo first" >&2; exit 2; }
mkdir -p "$out/data" "$out/csv"
[ -f "$out/data/train/poses.txt" ] || "$slamtune" synth --out "$out/data/train" --preset small \
  --frames "$frames" --trajectory curves --seed 21 --quiet

ga_runs=$((pop * gens))
bohb_runs=$(python3 -c "print(max(1, int($ga_runs * $share)))")
tpe_runs=$(python3 -c "print(int($ga_runs * $tpe_share))")
random_runs=$(python3 -c "print(int($ga_runs * $random_share))")
grid_runs=$(python3 -c "print(int($ga_runs * $grid_share))")
hyperband_runs=$(python3 -c "print(int($ga_runs * $hyperband_share))")

# study NAME SEED: the common head of every study file.
study_head() {
  cat <<EOF
study: $1
seed: $2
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
EOF
}
run_study() {  # FILE NAME
  "$slamtune" study run "$1" --resume --work "$out/runs-$2" --quiet
  "$slamtune" export "$1" --format csv --out "$out/csv/$2" > /dev/null
}

# train_step NAME RUNS OPTIMIZER: a train step over the whole space (nothing when RUNS is 0).
train_step() {
  [ "$2" -gt 0 ] || return 0
  cat <<EOF
  - train:
      name: $1
      sequences: [train]
      parameters: space
      optimizer: {$3}
      budget: {runs: $2}
EOF
}

for s in $ga_seeds; do
  name=ga-p$pop-g$gens-s$s
  { study_head "$name" "$s"
    train_step ga "$ga_runs" "kind: ga, population: $pop, generations: $gens"
  } > "$out/$name.yaml"
  echo "== $name: $ga_runs runs" >&2
  run_study "$out/$name.yaml" "$name"
done
# Studies with confirmation are other studies (other asks): their own names; TAG names a study
# set made by another version of an optimiser (a stored study replays only with its own).
suffix=$([ "$confirm_runs" -gt 1 ] && echo "-c$confirm_runs" || true)${TAG:+-$TAG}
[ -z "$bohb_options" ] || [ -n "${TAG:-}" ] || { echo "BOHB_OPTIONS needs a TAG (other studies)" >&2; exit 2; }
confirm_key=$([ "$confirm_runs" -gt 1 ] && echo ", confirm_runs: $confirm_runs" || true)
for s in $seeds; do
  name=model-$bohb_resource-r$bohb_r$suffix-s$s
  { study_head "$name" "$s"
    train_step bohb "$bohb_runs" "kind: bohb, max_resource: $bohb_r, eta: 3, resource: $bohb_resource, iterations: 0$confirm_key${bohb_options:+, $bohb_options}"
    train_step tpe "$tpe_runs" "kind: tpe$confirm_key"
    train_step random "$random_runs" "kind: random$confirm_key"
    train_step grid "$grid_runs" "kind: grid"
    train_step hyperband "$hyperband_runs" "kind: hyperband, max_resource: $hyperband_r, eta: 3, resource: $bohb_resource, iterations: 0$confirm_key"
  } > "$out/$name.yaml"
  echo "== $name: BOHB $bohb_runs runs, TPE $tpe_runs runs, random $random_runs runs," \
    "grid $grid_runs runs, Hyperband $hyperband_runs runs" >&2
  run_study "$out/$name.yaml" "$name"
done

echo "kind: stvo" > "$out/target.yaml"
ga_names=$(for s in $ga_seeds; do printf 'ga-p%s-g%s-s%s ' "$pop" "$gens" "$s"; done)
model_names=$(for s in $seeds; do printf 'model-%s-r%s%s-s%s ' "$bohb_resource" "$bohb_r" "$suffix" "$s"; done)
python3 - "$out" "$ga_runs" "$reeval" "$frames" "$slamtune" "$ga_names" "$model_names" "$confirm" "$share" <<'PY'
import csv, json, math, os, statistics, subprocess, sys
out, ga_total, reeval, frames, slamtune = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
ga_names, model_names, confirm = sys.argv[6].split(), sys.argv[7].split(), int(sys.argv[8])
# Every optimiser is judged where BOHB's budget ends (BOHB_SHARE of the GA's runs; the goal: 20 %).
share = float(sys.argv[9])
share_label = f"{100 * share:g} %"
caches = {}

def rerun(config, repeats, seed):
    # Statistics of `repeats` runs of a config from base seed `seed`, cached per (repeats, seed).
    cache_file = f"{out}/reeval-{repeats}-s{seed}.json"
    if cache_file not in caches:
        caches[cache_file] = json.load(open(cache_file)) if os.path.exists(cache_file) else {}
    cache = caches[cache_file]
    if config not in cache:
        sets = [a for kv in config.split(",") if kv for a in ("--set", kv)]
        result = subprocess.run([slamtune, "run", "--target", f"{out}/target.yaml", "--sequence",
                                 f"{out}/data/train", "--frames", f"0:{frames}", "--repeats",
                                 str(repeats), "--seed", str(seed), "--json", "--progress", "none"]
                                + sets, capture_output=True, text=True, check=True)
        s = json.loads(result.stdout)["statistics"]
        ok = s["ok"] > 0
        cache[config] = {"mean": s["ate_rmse"]["mean"] if ok else None,
                         "std": s["ate_rmse"]["std"] if ok else None,
                         "n": s["ok"], "failed": s["failed"]}
        json.dump(cache, open(cache_file, "w"), indent=1)
    return cache[config]

def rows(study, step):
    path = f"{out}/csv/{study}/train_{step}.csv"
    return list(csv.DictReader(open(path))) if os.path.exists(path) else None

def incumbents(table, history):
    # (runs so far, training objective, config) whenever the incumbent changed: the study's own
    # record of the optimiser's incumbent (the lowest mean over a config's runs) when it has
    # one, else, for studies from before it was recorded, the lowest single full-fidelity value
    # (with the repeats resource only trials at the most repeats count as full fidelity).
    if history:
        return [(int(r["runs"]), float(r["mean"]), r["config"]) for r in history]
    most = max((int(r["repeats"] or 1) for r in table), default=1)
    runs, best, points = 0, math.inf, []
    for r in table:
        runs += int(r["runs"] or 0)
        full = float(r["frames_fraction"] or 1) >= 1 and int(r["repeats"] or 1) >= most
        if r["objective"] and not r["failure"] and full and float(r["objective"]) < best:
            best = float(r["objective"])
            points.append((runs, best, r["config"]))
    return points

def held_out(config):
    m = rerun(config, reeval, 1000)["mean"]
    return m if m is not None else math.inf

def curve(study, step):
    # The incumbents, and the runs the optimiser had in all (its curve ends there).
    table = rows(study, step)
    total = sum(int(r["runs"] or 0) for r in table)
    points = incumbents(table, rows(study, f"{step}_incumbents"))
    return [(runs, train, held_out(config), config) for runs, train, config in points], total

def at(c, r):
    points, total = c
    if r > total: return None
    best = None
    for p in points:
        if p[0] > r: break
        best = p
    return best

def cell(p):
    return "-" if not p else f"{p[1]:.4f} / {p[2]:.4f}"

ga_curves = {n: curve(n, "ga") for n in ga_names}
targets = [c[0][-1][2] for c in ga_curves.values()]
train_targets = [c[0][-1][1] for c in ga_curves.values()]
target = statistics.mean(targets)
print(f"Training ATE / mean ATE over {reeval} held-out seeds of each optimiser's incumbent, "
      "metres, at % of the GA's runs\n")
checkpoints = (5, 10, 15, 20, 30, 40, 60, 100)
print("| optimiser, seed | " + " | ".join(f"{p} % ({int(ga_total * p / 100)})" for p in checkpoints) + " |")
print("|---|" + "---:|" * len(checkpoints))
for n, c in ga_curves.items():
    print(f"| GA {n} | " + " | ".join(cell(at(c, ga_total * p / 100)) for p in checkpoints) + " |")
steps = ("bohb", "tpe", "random", "grid", "hyperband")
at_share = {step: [] for step in steps}  # (study, incumbent point or None) per optimiser seed
for n in model_names:
    for step in steps:
        if rows(n, step) is None: continue
        c = curve(n, step)
        print(f"| {step.upper()} {n} | " + " | ".join(cell(at(c, ga_total * p / 100)) for p in checkpoints) + " |")
        at_share[step].append((n, at(c, ga_total * share)))

def judge(column, goal_targets, what, reached, extra=lambda values: ""):
    # Each optimiser's value at the share (point[column]; inf if it had fewer runs) against each
    # GA seed's final one.
    for step, points in at_share.items():
        if not points: continue
        values = [p[column] if p else math.inf for _, p in points]
        pairs = sum(v <= t for v in values for t in goal_targets)
        print(f"{step.upper()} after {int(ga_total * share)} runs ({share_label}): {what} median "
              f"{statistics.median(values):.5f}, per seed " + ", ".join(f"{v:.4f}" for v in values)
              + f"; {reached} in {pairs} of {len(values) * len(goal_targets)} (optimiser seed, "
              "GA seed) pairs" + extra(values))
# The incumbent an optimiser hands out after BOHB's share of the GA's runs, against the GA's
# final one.
# (Not "any incumbent on the way": a later incumbent can be better in training and worse on
# held-out seeds, and the user gets the later one.)
print(f"\nGA's final incumbent, held-out mean: " + ", ".join(f"{t:.5f}" for t in targets)
      + (f" (mean {target:.5f})" if len(targets) > 1 else "") + " m")
judge(2, targets, "held-out mean of the incumbent", "as good as the GA's final",
      lambda values: f"; as good as the GA seeds' mean in {sum(v <= target for v in values)} "
                     f"of {len(values)} seeds")
# The goal read literally, on the anytime curves themselves: the best training value so far.
# Both are a minimum over noisy runs, the GA's over five times as many, so this reading favours
# the GA's luck; with the repeats resource BOHB's values are means of several runs as well.
print(f"\nGA's final best training value: " + ", ".join(f"{t:.5f}" for t in train_targets) + " m")
judge(1, train_targets, "best training value", "at or below the GA's final best")
if confirm > 0:
    # Fresh seeds (base 2000) for the configs that decide the goal: an estimate that played no
    # part in choosing them. Difference of means with a 95 % normal interval (Welch).
    def stats(config):
        r = rerun(config, confirm, 2000)
        return (r["mean"], r["std"], r["n"]) if r["mean"] is not None else (math.inf, 0.0, 0)
    ga_configs = [c[0][-1][3] for c in ga_curves.values()]
    ga_stats = [stats(config) for config in ga_configs]
    print(f"\nConfirmation on {confirm} fresh seeds: mean +- 95 % half-width, and the difference "
          "to each GA seed's final incumbent (negative: better than the GA), metres\n")
    print("| config | mean | " + " | ".join(f"minus {g}" for g in ga_names) + " |")
    print("|---|---:|" + "---:|" * len(ga_names))
    def row(label, config):
        m, sd, n = stats(config)
        half = 1.96 * sd / math.sqrt(n) if n else math.inf
        cells = []
        for ga_config, (gm, gsd, gn) in zip(ga_configs, ga_stats):
            h = 1.96 * math.sqrt(sd * sd / max(n, 1) + gsd * gsd / max(gn, 1))
            cells.append("same config" if config == ga_config else f"{m - gm:+.4f} +- {h:.4f}")
        print(f"| {label} | {m:.4f} +- {half:.4f} | " + " | ".join(cells) + " |")
    for name, config in zip(ga_names, ga_configs):
        row(f"GA {name}, final", config)
    for step, points in at_share.items():
        for n, p in points:
            if p: row(f"{step.upper()} {n}, at {share_label}", p[3])
PY
