# yaml-language-server: $schema=../docs/schema/study.schema.json
# The thesis's set-up at full scale (methodology sections 2-8), for users with time: 100-run
# baselines, 5 parameters x 21 values with 5 repeats, the GA at 200 x 15, Hyperband, grid and
# random search on the GA's time, and 50-run full tests. On stvo and KITTI odometry it takes
# days on a laptop; with 16 workers about a day. Paths are placeholders for a KITTI odometry
# copy (dataset/sequences/NN with image_0, image_1, times.txt, calib.txt, and
# dataset/poses/NN.txt as ground truth).
study: thesis-full
seed: 1
workers: 16
target:
  kind: stvo
  timeout: 1800s
  min_tracked_fraction: 0.9
sequences:
  train-04m: {path: /data/kitti/dataset/sequences/04, frames: "0:135"}   # 04 shortened
  00m: {path: /data/kitti/dataset/sequences/00, frames: "0:1000"}
  01m: {path: /data/kitti/dataset/sequences/01, frames: "0:300"}
  02m: {path: /data/kitti/dataset/sequences/02, frames: "0:1000"}
  03m: {path: /data/kitti/dataset/sequences/03, frames: "0:400"}
  05m: {path: /data/kitti/dataset/sequences/05, frames: "0:1000"}
  06m: {path: /data/kitti/dataset/sequences/06, frames: "0:500"}
  07m: {path: /data/kitti/dataset/sequences/07, frames: "0:500"}
  08: /data/kitti/dataset/sequences/08
  09: /data/kitti/dataset/sequences/09
  10m: {path: /data/kitti/dataset/sequences/10, frames: "0:600"}
space:                                   # the thesis rule: 21 values on [lambda/2, 2 lambda]
  ORBextractor.iniThFAST: {rule: thesis}
  ORBextractor.nLevels: {rule: thesis}
  ORBextractor.nFeatures: {rule: thesis}
  MapPoint.minObservations: {rule: thesis}
  KeyFrame.maxFrames: {rule: thesis}
  Stereo.TH_ORB: {rule: thesis}
  Tracking.minInliers: {rule: thesis}
objective: {metric: ate_rmse, align: se3}
steps:
  - baseline:
      sequences: [train-04m, 00m, 01m, 02m, 03m, 05m, 06m, 07m, 08, 09, 10m]
      repeats: 100
  - sensitivity: {sequence: train-04m, repeats: 5, top: 5, placebo: Debug.placebo}
  - train:
      name: ga
      sequences: [train-04m]
      optimizer: {kind: ga, population: 200, generations: 15}
      budget: {time: 14h}                # the thesis's GA run time
  - train:
      name: hyperband
      sequences: [train-04m]
      optimizer: {kind: hyperband, max_resource: 27, eta: 3, resource: frames, iterations: 0}
      budget: {time: 14h}
  - train:
      name: grid
      sequences: [train-04m]
      optimizer: {kind: grid}
      budget: {time: 14h}                # equal time, as the thesis
  - train:
      name: random
      sequences: [train-04m]
      optimizer: {kind: random}
      budget: {time: 14h}
  - select: {top: 10}
  - test: {name: shortened, sequences: [00m, 01m, 02m, 03m, 05m, 06m, 07m, 10m], repeats: 1}
  - test: {name: full, sequences: [08, 09], repeats: 50}
