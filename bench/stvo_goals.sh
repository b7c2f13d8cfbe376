#!/usr/bin/env bash
# The measured goals of stvo (issue 3, section 4): accuracy on a synthetic 1000-frame sequence
# with KITTI geometry, tracking of the real KITTI raw drive, speed on one core, memory on a long
# sequence, and the effect of ORBextractor.nFeatures / iniThFAST on ATE.
#   bench/stvo_goals.sh [BUILD_DIR] [DATA_DIR]      (defaults: build, /tmp/stvo-bench)
# Sequences are rendered with `slamtune synth` on first use and kept in DATA_DIR. Everything
# runs single-threaded; stvo_accuracy reports CPU time, so a busy machine inflates nothing but
# the wall time. Takes about 30-60 minutes on one core (the 5000-frame memory run is last).
set -euo pipefail
build=${1:-build}
data=${2:-/tmp/stvo-bench}
bin=$build/bin
shared=$(dirname "$0")/../../shared/data/kitti-raw-2011_09_26_drive_0001
mkdir -p "$data"

make_sequence() {  # name preset frames trajectory seed
  [ -f "$data/$1/poses.txt" ] || "$bin/slamtune" synth --out "$data/$1" --preset "$2" \
    --frames "$3" --trajectory "$4" --seed "$5" --quiet
}

echo "== accuracy and speed: synthetic KITTI geometry (1241x376), 1000 frames, defaults, 3 seeds"
make_sequence kitti-curves-1000 kitti 1000 curves 1
"$bin/stvo_accuracy" --sequence "$data/kitti-curves-1000" --seed 1 --repeats 3

echo "== real KITTI raw drive 2011_09_26_0001 (108 frames, no ground truth): tracking and speed"
if [ -d "$shared" ]; then "$bin/stvo_accuracy" --sequence "$shared"; else echo "(not present)"; fi

echo "== parameters matter: small preset, 300 frames"
make_sequence small-curves-300 small 300 curves 2
"$bin/stvo_accuracy" --sequence "$data/small-curves-300" --sweep ORBextractor.nFeatures=600,1000,2000,4000
"$bin/stvo_accuracy" --sequence "$data/small-curves-300" --sweep ORBextractor.iniThFAST=8,14,20,30,45
"$bin/stvo_accuracy" --sequence "$data/small-curves-300" --sweep Debug.placebo=0,0.5,1

echo "== memory: 5000 frames at 1241x376 (peak resident memory is the last column)"
# Rendering 5000 KITTI-geometry pairs takes hours on a shared machine, so the long sequence
# drives the 1000-frame street forwards, backwards, forwards ... (symbolic links, no ground
# truth): 5000 frames of map building with the same images. The turn-arounds are abrupt
# velocity reversals that the motion model may miss for a frame.
pingpong="$data/kitti-pingpong-5000"
if [ ! -f "$pingpong/times.txt" ]; then
  src="$data/kitti-curves-1000"
  mkdir -p "$pingpong/image_0" "$pingpong/image_1"
  cp "$src/calib.txt" "$pingpong/"
  : > "$pingpong/times.txt"
  i=0 k=0 step=1
  while [ $i -lt 5000 ]; do
    for cam in image_0 image_1; do
      ln -sf "$(realpath "$src/$cam/$(printf %06d $k).png")" "$pingpong/$cam/$(printf %06d $i).png"
    done
    printf '%e\n' "$(echo "$i * 0.1" | bc -l)" >> "$pingpong/times.txt"
    i=$((i + 1))
    if [ $((k + step)) -gt 999 ] || [ $((k + step)) -lt 0 ]; then step=$((-step)); fi
    k=$((k + step))
  done
fi
"$bin/stvo_accuracy" --sequence "$pingpong"
