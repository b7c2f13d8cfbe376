#!/usr/bin/env bash
# Reads of a study of 1,000,000 runs (issue 17: `study status`, `export` and `report` < 2 s each
# on SQLite and PostgreSQL, with a bounded number of queries). A small study is run for real
# (fake_slam, 24 runs), then its training step is cloned in SQL to RUNS runs, and the three
# verbs are timed with hyperfine on each backend.
#   bash bench/read_scale.sh [RUNS]        (default 1000000; needs build/bin and hyperfine)
#   BACKENDS=postgresql VERBS=status bash bench/read_scale.sh   only those
#   KEEP=1 bash bench/read_scale.sh   keeps the studies and the server afterwards, for profiling
#   RUNS_PER_TRIAL=10 bash bench/read_scale.sh   the same runs in a tenth of the trials, each
#     trial with 10 repeats (the shape of the thesis's studies); the default, 1, is the worst
#     case for the reads, a trial row per run
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
per_trial=${RUNS_PER_TRIAL:-1}
work=$(mktemp -d /tmp/slamtune-read-scale-XXXXXX)
chmod 755 "$work"  # the server runs as the postgres user
pg_dir=$work/pg
url=$(bash scripts/postgres-private.sh up "$pg_dir")
if [[ -n ${KEEP:-} ]]; then  # keep the studies and the server, to profile the verbs by hand
  trap 'echo "kept $work (server $url; stop: bash scripts/postgres-private.sh down $pg_dir)"' EXIT
else
  trap 'bash scripts/postgres-private.sh down "$pg_dir"; rm -rf "$work"' EXIT
fi
bin=build/bin
for s in train test-a; do "$bin/slamtune" synth --preset small --frames 10 --quiet --out "$work/$s"; done
write_study() {  # $1: storage URL
  cat >"$work/study.yaml" <<YAML
study: scale
seed: 4
workers: 2
storage: $1
target:
  kind: command
  executable: $PWD/$bin/fake_slam
  command: ["{executable}", --truth, "{sequence}/poses.txt", --first, "{first_frame}",
            --frames, "10", --output, "{output}", --seed, "{seed}", --noise, "{param:noise}"]
  parameters:
    - {name: noise, type: float, default: 0.2, min: 0}
sequences: {train: train, test-a: test-a}
space:
  noise: {type: float, min: 0.001, max: 0.25, log: true}
steps:
  - baseline: {sequences: [train, test-a], repeats: 6}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 8}}
  - select: {top: 1, fallback: best}
  - test: {name: test-full, sequences: [test-a], repeats: 4}
YAML
}
# Clone the training trials (with their runs) until the study holds $runs runs. Plain SQL that
# both databases take: new trials numbered after the last, each with a config of its own (as a
# random search's are: selection then keeps a million distinct configs) and an objective of its
# own (rising with the noise, plus a jitter, as fake_slam's ATE does: the importance forest
# then has a response to fit, and selection no ties to break), runs copied from trial 'rs' #0.
# $1: the SQL of the clone's attributes, those of rs #0 with optimizer_id 100000 + g (the
# optimiser numbers its trials in order, and readers rely on it), and RUNS_PER_TRIAL runs and
# repeats. Each clone has RUNS_PER_TRIAL runs, rs #0's run with repeats 0, 1, ...
clone_sql() {
  cat <<SQL
INSERT INTO trials(study_id, number, step, key, config, state, objective, attributes, created_at)
SELECT t.study_id, 100000 + g, t.step, 'clone-' || g, '{"noise":' || (0.001 + g * 2.4e-7) || '}',
  t.state, t.objective * (0.5 + 4 * (0.001 + g * 2.4e-7)) + (((g % 1000) * 7919) % 1000) * 1e-6, $1,
  t.created_at
FROM trials t, generate_series(1, $(((runs - 24) / per_trial))) g
WHERE t.id = (SELECT min(id) FROM trials WHERE step = 'rs');
INSERT INTO runs(study_id, trial_id, sequence, sequence_path, first_frame, end_frame, seed, fidelity,
  repeat, state, attempts, queued_at, started_at, finished_at, outcome, cause, exit_code, signal,
  metrics, wall_seconds, cpu_seconds, peak_rss_kb, workdir, stdout_log, stderr_log, trajectory, stderr_tail)
SELECT r.study_id, c.id, r.sequence, r.sequence_path, r.first_frame, r.end_frame, r.seed, r.fidelity,
  r.repeat + j, r.state, r.attempts, r.queued_at, r.started_at, r.finished_at, r.outcome, r.cause,
  r.exit_code, r.signal, r.metrics, r.wall_seconds, r.cpu_seconds, r.peak_rss_kb, r.workdir,
  r.stdout_log, r.stderr_log, r.trajectory, r.stderr_tail
FROM trials c JOIN runs r ON r.trial_id = (SELECT min(id) FROM trials WHERE step = 'rs'),
  generate_series(0, $((per_trial - 1))) j
WHERE c.key LIKE 'clone-%';
SQL
}
backends=${BACKENDS:-sqlite postgresql}
verbs=${VERBS:-status export report}
measure() {  # $1: label
  echo "== $1: $("$bin/slamtune" study status "$work/study.yaml" | head -1)"
  local commands=()
  for verb in $verbs; do
    case $verb in
      status) commands+=("$bin/slamtune study status $work/study.yaml") ;;
      export) commands+=("$bin/slamtune export $work/study.yaml --format csv --out $work/export") ;;
      report) commands+=("$bin/slamtune report $work/study.yaml --out $work/report") ;;
    esac
  done
  hyperfine -N -w 1 -r 3 "${commands[@]}" 2>&1 | grep -E "Benchmark|Time"
}
if [[ " $backends " == *" sqlite "* ]]; then
  write_study "sqlite:$work/scale.db"
  "$bin/slamtune" study run "$work/study.yaml" --quiet --work "$work/runs" >/dev/null
  sed 's/generate_series(1, \([0-9]*\)) g/(WITH RECURSIVE s(g) AS (SELECT 1 UNION ALL SELECT g + 1 FROM s WHERE g < \1) SELECT g FROM s) AS s/; s/generate_series(0, \([0-9]*\)) j/(WITH RECURSIVE u(j) AS (SELECT 0 UNION ALL SELECT j + 1 FROM u WHERE j < \1) SELECT j FROM u) AS u/' \
    <(clone_sql "json_set(t.attributes, '\$.optimizer_id', 100000 + g, '\$.repeats', $per_trial, '\$.runs_summary.runs', $per_trial)") |
    sqlite3 "$work/scale.db"
  measure "SQLite, $runs runs, $per_trial per trial"
fi
if [[ " $backends " == *" postgresql "* ]]; then
  write_study "$url"
  "$bin/slamtune" study run "$work/study.yaml" --quiet --work "$work/runs-pg" >/dev/null
  clone_sql "jsonb_set(jsonb_set(jsonb_set(t.attributes::jsonb, '{optimizer_id}', to_jsonb(100000 + g)), '{repeats}', to_jsonb($per_trial)), '{runs_summary,runs}', to_jsonb($per_trial))::text" |
    psql "$url" -q
  # A study grows slowly and autovacuum keeps up; a million rows inserted at once would be
  # vacuumed during the measurement instead (export varied by +-1.4 s).
  psql "$url" -qc "VACUUM ANALYZE"
  measure "PostgreSQL, $runs runs, $per_trial per trial"
fi
