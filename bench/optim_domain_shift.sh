#!/usr/bin/env bash
# The optimiser benchmark on the main job's domain-shift problem (issue 14, part 4): grid,
# random, the thesis GA, Hyperband, TPE and BOHB tune stvo on the main job's two training
# sequences (a camera in poor light, `slamtune synth --light 0.25`; before 2026-12-24 a noisy,
# slow-shutter camera with drifting exposure), and every incumbent is judged on five sequences
# the tuning never saw, never on its training value.
#
#   bench/optim_domain_shift.sh [BUILD_DIR] [OUT_DIR]     (defaults: build, /tmp/optim-shift)
#   SEEDS="1 2" GA_POP=20 GA_GENS=5 MODEL_RUNS=120 OTHER_RUNS=60 bench/optim_domain_shift.sh
#
# The problem is the main job's (examples/main-job.yaml, scripts/run-main-job-study.sh): the
# same sequences (same synth options and seeds), the same four parameters (7 values each),
# the same training objective (each config's mean ATE over the default's, averaged over
# train-a and train-b; a trial is one run on each, so 2 SLAM runs).
#
# Studies, one per optimiser seed (a study's seed drives its optimiser and its runs' seeds):
# - ga-s<seed>: the thesis GA. The first seed of SEEDS runs at THESIS_POP x THESIS_GENS
#   (200 x 15 = 3,000 trials = 6,000 runs); the others at GA_POP x GA_GENS (default the same).
# - model-s<seed>: TPE and BOHB (MODEL_RUNS runs each, default 25 % of the thesis GA's runs;
#   confirm_runs CONFIRM_RUNS), random search, grid search and Hyperband (OTHER_RUNS each).
# Re-running continues the stored studies; the held-out runs are cached in heldout-*.json.
#
# Held-out quality of a config: on each of val-1, val-2, test-a, test-b, test-c, its mean ATE
# over HELDOUT seeds divided by the default's mean on the same seeds (paired), averaged over
# the five (1 = the default; lower is better; a config that fails a held-out run counts as
# infinitely bad). The goal: TPE or BOHB reaches the thesis GA's final held-out quality in <= 25
# % of the GA's runs, median over the seeds.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build=$(cd "${1:-$root/build}" && pwd)
out=${2:-/tmp/optim-shift}
seeds=${SEEDS:-1 2 3 4 5}
thesis_pop=${THESIS_POP:-200}
thesis_gens=${THESIS_GENS:-15}
ga_pop=${GA_POP:-$thesis_pop}
ga_gens=${GA_GENS:-$thesis_gens}
thesis_runs=$((thesis_pop * thesis_gens * 2))
model_runs=${MODEL_RUNS:-$((thesis_runs / 4))}
other_runs=${OTHER_RUNS:-$model_runs}
confirm_runs=${CONFIRM_RUNS:-4}
heldout=${HELDOUT:-4}
workers=${WORKERS:-2}
slamtune=$build/bin/slamtune
[ -x "$slamtune" ] && [ -x "$build/bin/stvo" ] || { echo "build slamtune and stvo first" >&2; exit 2; }
mkdir -p "$out/data" "$out/csv"

# The main job's sequences, made by the script the main job uses.
bash "$root/scripts/synth-main-job-sequences.sh" "$slamtune" "$out/data"

# study NAME SEED: the common head (no placebo: nothing here is chosen by sensitivity).
study_head() {
  cat <<EOF
study: $1
seed: $2
workers: $workers
target: {kind: stvo, timeout: 1800s, min_tracked_fraction: 0.9}
sequences:
  train-a: data/train-a
  train-b: data/train-b
space:
  ORBextractor.nFeatures: {rule: thesis, points: 7}
  ORBextractor.iniThFAST: {rule: thesis, points: 7}
  ORBextractor.minThFAST: {rule: thesis, points: 7}
  Stereo.TH_ORB: {rule: thesis, points: 7}
objective: {metric: ate_rmse, align: se3}
steps:
  - baseline: {sequences: [train-a, train-b], repeats: 8}
EOF
}
# train_step NAME RUNS OPTIMIZER
train_step() {
  [ "$2" -gt 0 ] || return 0
  cat <<EOF
  - train:
      name: $1
      sequences: [train-a, train-b]
      parameters: space
      optimizer: {$3}
      budget: {runs: $2}
EOF
}
run_study() {  # NAME
  "$slamtune" study run "$out/$1.yaml" --resume --work "$out/runs-$1" --quiet
  "$slamtune" export "$out/$1.yaml" --format csv --out "$out/csv/$1" > /dev/null
}

first=1
for s in $seeds; do
  pop=$ga_pop gens=$ga_gens
  if [ "$first" = 1 ]; then pop=$thesis_pop gens=$thesis_gens; first=0; fi
  name=ga-s$s
  { study_head "$name" "$s"
    train_step ga $((pop * gens * 2)) "kind: ga, population: $pop, generations: $gens"
  } > "$out/$name.yaml"
  echo "== $name: GA $pop x $gens ($((pop * gens * 2)) runs)" >&2
  run_study "$name"
  name=model-s$s
  confirm=", confirm_runs: $confirm_runs"
  { study_head "$name" "$s"
    train_step tpe "$model_runs" "kind: tpe$confirm"
    train_step bohb "$model_runs" "kind: bohb, max_resource: 3, eta: 3, resource: repeats, iterations: 0$confirm"
    train_step random "$other_runs" "kind: random$confirm"
    train_step grid "$other_runs" "kind: grid"
    train_step hyperband "$other_runs" "kind: hyperband, max_resource: 3, eta: 3, resource: repeats, iterations: 0$confirm"
  } > "$out/$name.yaml"
  echo "== $name: TPE and BOHB $model_runs runs each; random, grid, Hyperband $other_runs each" >&2
  run_study "$name"
done

echo "kind: stvo" > "$out/target.yaml"
python3 - "$out" "$slamtune" "$heldout" "$thesis_runs" "$seeds" <<'PY'
import csv, json, math, os, statistics, subprocess, sys
out, slamtune, heldout, thesis_runs, seeds = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5].split()
sequences = ["val-1", "val-2", "test-a", "test-b", "test-c"]
cache_file = f"{out}/heldout-{heldout}.json"
cache = json.load(open(cache_file)) if os.path.exists(cache_file) else {}

def mean_ate(config, sequence):
    # Mean ATE of `heldout` runs on seeds 9000 + i (the same seeds for every config: paired).
    key = f"{sequence}|{config}"
    if key not in cache:
        sets = [a for kv in config.split(",") if kv for a in ("--set", kv)]
        result = subprocess.run([slamtune, "run", "--target", f"{out}/target.yaml", "--sequence",
                                 f"{out}/data/{sequence}", "--repeats", str(heldout), "--seed",
                                 "9000", "--json", "--progress", "none"] + sets,
                                capture_output=True, text=True, check=True)
        s = json.loads(result.stdout)["statistics"]
        cache[key] = s["ate_rmse"]["mean"] if s["ok"] == s["runs"] else None
        json.dump(cache, open(cache_file, "w"), indent=1)
    return cache[key]

def quality(config):
    # Mean over the held-out sequences of the config's mean ATE over the default's.
    ratios = []
    for sequence in sequences:
        mine, default = mean_ate(config, sequence), mean_ate("", sequence)
        if mine is None or default is None: return math.inf
        ratios.append(mine / default)
    return statistics.mean(ratios)

def curve(study, step):
    # (runs spent, training mean, config) whenever the step's incumbent changed.
    path = f"{out}/csv/{study}/train_{step}_incumbents.csv"
    if not os.path.exists(path): return None
    points = [(int(r["runs"]), float(r["mean"]), r["config"]) for r in csv.DictReader(open(path))]
    table = list(csv.DictReader(open(f"{out}/csv/{study}/train_{step}.csv")))
    return points, sum(int(r["runs"] or 0) for r in table)

def at(c, runs):
    # The incumbent handed out after `runs` runs (None before the first, or past the end).
    points, total = c
    if runs > total: return None
    best = None
    for p in points:
        if p[0] > runs: break
        best = p
    return best

checkpoints = [0.02, 0.05, 0.10, 0.25, 0.50, 1.00]
curves = {}
for s in seeds:
    curves[("ga", s)] = curve(f"ga-s{s}", "ga")
    for step in ("tpe", "bohb", "random", "grid", "hyperband"):
        curves[(step, s)] = curve(f"model-s{s}", step)
print(f"Held-out quality (mean over {', '.join(sequences)} of the incumbent's ATE over the "
      f"default's, {heldout} paired seeds each; 1 = the default, lower is better) after a share "
      f"of the thesis GA's {thesis_runs} runs\n")
print("| optimiser | seed | runs | " + " | ".join(f"{100 * c:g} % ({int(thesis_runs * c)})" for c in checkpoints) + " | final |")
print("|---|---|---:|" + "---:|" * (len(checkpoints) + 1))
finals = {}
for (step, s), c in curves.items():
    if c is None: continue
    cells = []
    for share in checkpoints:
        p = at(c, thesis_runs * share)
        cells.append("-" if p is None else f"{quality(p[2]):.3f}")
    final = c[0][-1] if c[0] else None
    finals[(step, s)] = quality(final[2]) if final else math.inf
    print(f"| {step} | {s} | {c[1]} | " + " | ".join(cells) + f" | {finals[(step, s)]:.3f} |")

thesis_seed = seeds[0]
target = finals.get(("ga", thesis_seed))
if target is not None:
    print(f"\nThe thesis GA's (seed {thesis_seed}) final incumbent: held-out quality {target:.3f}")
    for step in ("tpe", "bohb"):
        shares = []
        for s in seeds:
            c = curves.get((step, s))
            if c is None: continue
            reached = next((p[0] for p in c[0] if quality(p[2]) <= target), None)
            shares.append(math.inf if reached is None else reached / thesis_runs)
        if shares:
            median = statistics.median(shares)
            print(f"{step.upper()}: reaches it after " + ", ".join(
                "never" if x == math.inf else f"{100 * x:.1f} %" for x in shares)
                + f" of the GA's runs; median {'never' if median == math.inf else f'{100 * median:.1f} %'}"
                + " (goal <= 25 %)")
for step in ("ga", "tpe", "bohb", "random", "grid", "hyperband"):
    values = [v for (st, s), v in finals.items() if st == step]
    if values:
        print(f"{step}: final held-out quality median {statistics.median(values):.3f} over "
              f"{len(values)} seeds (" + ", ".join(f"{v:.3f}" for v in values) + ")")
PY
