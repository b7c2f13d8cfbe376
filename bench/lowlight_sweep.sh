#!/usr/bin/env bash
# Direct stvo sweep of the low-light domain (bench/method.md, "The main job"): every config on
# every sequence with every seed, ATE (SE(3)-aligned RMSE) of each run, and per config and
# sequence the geometric-mean ATE over the seeds divided by the default's. A run that exits
# non-zero (tracking lost) or tracks < 90 % of its frames counts as a failure, never a number.
#   bench/lowlight_sweep.sh BUILD_DIR OUT_DIR SEQUENCE_DIR...
#   SEEDS="1 2 3" CONFIGS="default: ; fast10:ORBextractor.iniThFAST=10,ORBextractor.minThFAST=4"
# CONFIGS is a ';'-separated list of NAME:KEY=VALUE,...; the first one is the reference.
# METRIC=rpe scores each run by its frame-to-frame RPE (translation RMSE over 1-frame pairs,
# `slamtune rpe --delta 1 --unit frames`) instead of the ATE.
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 BUILD_DIR OUT_DIR SEQUENCE_DIR..." >&2; exit 2; }
build=$1 out=$2
shift 2
seeds=${SEEDS:-1 2 3}
configs=${CONFIGS:-"default: ;fast10-4:ORBextractor.iniThFAST=10,ORBextractor.minThFAST=4"}
mkdir -p "$out"
results="$out/runs.tsv"
: > "$results"
IFS=';' read -r -a config_list <<< "$configs"
for sequence in "$@"; do
  frames=$(wc -l < "$sequence/poses.txt")
  for entry in "${config_list[@]}"; do
    name=$(echo "${entry%%:*}" | xargs)
    sets=()
    IFS=',' read -r -a pairs <<< "${entry#*:}"
    for pair in "${pairs[@]}"; do
      pair=$(echo "$pair" | xargs)
      [ -n "$pair" ] && sets+=(--set "$pair")
    done
    for seed in $seeds; do
      est="$out/$(basename "$sequence")-$name-$seed.txt"
      stats="${est%.txt}.json"
      ate=fail
      if "$build/bin/stvo" --sequence "$sequence" "${sets[@]}" --seed "$seed" --output "$est" \
        --stats "$stats" --quiet 2> /dev/null; then
        tracked=$(grep -o '"tracked_frames": *[0-9]*' "$stats" | grep -o '[0-9]*$')
        if [ "$((tracked * 10))" -ge "$((frames * 9))" ]; then
          if [ "${METRIC:-ate}" = rpe ]; then
            score=(rpe "$sequence/poses.txt" "$est" --delta 1 --unit frames --json)
          else
            score=(ape "$sequence/poses.txt" "$est" --align se3 --json)
          fi
          ate=$("$build/bin/slamtune" "${score[@]}" |
            grep -o '"rmse": *[0-9.e+-]*' | head -1 | grep -o '[0-9.e+-]*$')
        fi
      fi
      printf '%s\t%s\t%s\t%s\n' "$(basename "$sequence")" "$name" "$seed" "$ate" | tee -a "$results"
    done
  done
done
echo
echo "geometric-mean ${METRIC:-ate} over the seeds / the reference's (${config_list[0]%%:*}); fails in ()"
awk -F'\t' -v ref="$(echo "${config_list[0]%%:*}" | xargs)" '
  { key = $1 SUBSEP $2; if (!($1 in seen_s)) { seen_s[$1]; seq[++ns] = $1 }
    if (!($2 in seen_c)) { seen_c[$2]; cfg[++nc] = $2 }
    if ($4 == "fail") fails[key]++; else { logsum[key] += log($4); count[key]++ } }
  END {
    printf "%-16s", "config"; for (j = 1; j <= ns; j++) printf " %13s", seq[j]; printf " %9s\n", "geo-mean"
    for (i = 1; i <= nc; i++) {
      c = cfg[i]; printf "%-16s", c; total = 0; m = 0
      for (j = 1; j <= ns; j++) {
        k = seq[j] SUBSEP c; r = seq[j] SUBSEP ref
        if (count[k] > 0 && count[r] > 0) {
          ratio = exp(logsum[k] / count[k] - logsum[r] / count[r]); total += log(ratio); m++
          cell = sprintf("%.3f", ratio)
        } else cell = "-"
        if (fails[k] > 0) cell = cell "(" fails[k] "f)"
        printf " %13s", cell
      }
      if (m > 0) printf " %9.3f\n", exp(total / m); else printf " %9s\n", "-"
    }
    printf "%-16s", "ref geo-mean m"
    for (j = 1; j <= ns; j++) { r = seq[j] SUBSEP ref; if (count[r] > 0) printf " %13.3f", exp(logsum[r] / count[r]); else printf " %13s", "-" }
    printf "\n"
  }' "$results" | tee "$out/summary.txt"
