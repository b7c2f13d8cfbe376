#!/usr/bin/env bash
# Speed and memory of `slamtune ape`: the KITTI-00 pair (4541 poses, needs ../shared) and a
# generated pair of 1,000,000-pose trajectories. Usage: bench/traj_speed.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
slamtune=$build/bin/slamtune
data=../shared/testdata/evo-kitti00
echo "== start-up: slamtune --version (lean program) and /bin/true (the machine's floor)"
if command -v hyperfine >/dev/null; then
  hyperfine -N -w 10 -r 100 "$slamtune --version" "/bin/true"
fi
if [ -f "$data/KITTI_00_gt.txt" ]; then
  echo "== KITTI-00, sim3, whole process"
  ape="$slamtune ape $data/KITTI_00_gt.txt $data/KITTI_00_ORB.txt --align sim3"
  if command -v hyperfine >/dev/null && command -v evo_ape >/dev/null; then
    # The paired run: hyperfine times both commands in turn on the same files and prints the
    # ratio ("... times faster than ...").
    hyperfine -N -w 3 -r 20 "$ape" \
      "evo_ape kitti $data/KITTI_00_gt.txt $data/KITTI_00_ORB.txt --align --correct_scale"
  elif command -v hyperfine >/dev/null; then
    echo "(evo_ape not on PATH: slamtune alone; pip install evo for the paired run)"
    hyperfine -N -w 5 -r 50 "$ape" "$build/bin/slamtune-full ape $data/KITTI_00_gt.txt $data/KITTI_00_ORB.txt --align sim3"
  else
    for _ in 1 2 3 4 5; do
      /usr/bin/time -f "%e s wall, %M KB peak" "$slamtune" ape "$data/KITTI_00_gt.txt" "$data/KITTI_00_ORB.txt" --align sim3 >/dev/null
    done
  fi
fi
tmp=$build/bench-traj
mkdir -p "$tmp"
for format in tum kitti; do
  if [ ! -f "$tmp/ref1m.$format" ]; then
    "$slamtune" traj generate "$tmp/ref1m.$format" "$tmp/est1m.$format" --poses 1000000 --to "$format"
  fi
  echo "== 1,000,000 poses ($format, $(du -h "$tmp/ref1m.$format" | cut -f1) per file), sim3"
  for _ in 1 2 3; do
    /usr/bin/time -f "%e s wall, %U s user, %M KB peak RSS" \
      "$slamtune" ape "$tmp/ref1m.$format" "$tmp/est1m.$format" --align sim3 >/dev/null
  done
done
