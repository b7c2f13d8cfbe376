#!/usr/bin/env bash
# Times the main job (synth + the whole pipeline on stvo + report) from scratch in a fresh
# folder and prints the figures the brief asks for: wall time, runs per step, failures.
#   bench/method_main_job.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
dir="$(mktemp -d /tmp/slamtune-main-job-bench.XXXXXX)"
start=$(date +%s)
MAIN_JOB_DIR="$dir" "$root/scripts/run-main-job-study.sh" "$build"
end=$(date +%s)
echo
echo "main job wall time: $((end - start)) s  (cores: $(nproc), load: $(cut -d' ' -f1-3 /proc/loadavg))"
"$build/bin/slamtune" study status "$dir/main-job.yaml"
echo "output kept in $dir"
