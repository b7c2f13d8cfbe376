#!/usr/bin/env bash
# The main job after the build: synthesises two training, eight validation and four test
# sequences of one domain, runs the whole pipeline on stvo (examples/main-job.yaml), writes the
# HTML report and the spreadsheet, prints the recommendation (and writes it as an stvo parameter
# file), and says where everything is. Re-running continues the stored study (--resume);
# delete the output folder to start afresh.
#
#   scripts/run-main-job-study.sh [BUILD_DIR]      (default: build)
#   MAIN_JOB_DIR=/tmp/mj scripts/run-main-job-study.sh
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
slamtune="$build/bin/slamtune"
out="${MAIN_JOB_DIR:-$build/main-job}"
[ -x "$slamtune" ] || { echo "run-main-job-study: $slamtune not found (build first)" >&2; exit 2; }
[ -x "$build/bin/stvo" ] || { echo "run-main-job-study: $build/bin/stvo not found" >&2; exit 2; }

mkdir -p "$out/data"
cp "$root/examples/main-job.yaml" "$out/main-job.yaml"
start=$(date +%s)

# The fourteen sequences of the main job's domain (examples/main-job.yaml).
bash "$root/scripts/synth-main-job-sequences.sh" "$slamtune" "$out/data"

echo "== study run"
"$slamtune" study run "$out/main-job.yaml" --resume --work "$out/runs"
echo "== report"
"$slamtune" report "$out/main-job.yaml" --out "$out/report"
"$slamtune" export "$out/main-job.yaml" --format xlsx --out "$out/report" > /dev/null
"$slamtune" export "$out/main-job.yaml" --format csv --out "$out/report/csv" > /dev/null
echo "== recommendation"
"$slamtune" recommend "$out/main-job.yaml" --write "$out/recommended-params.yaml"
end=$(date +%s)
echo
echo "main job done in $((end - start)) s"
echo "report:      $out/report/index.html"
echo "spreadsheet: $out/report/main-job.xlsx"
echo "study state: $slamtune study status $out/main-job.yaml"
