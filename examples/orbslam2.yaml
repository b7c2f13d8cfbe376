# yaml-language-server: $schema=../docs/schema/study.schema.json
# The thesis pipeline on an ORB-SLAM2 installation (stereo, KITTI). Every path below is a
# placeholder: point them at your build of ORB-SLAM2 (its Examples/Stereo/stereo_kitti, the
# ORBvoc.txt vocabulary and a KITTI settings file such as KITTI04-12.yaml, whose values the
# tuner patches per run) and at your KITTI odometry copy. The parameter names are those of the
# settings file; the thesis moved 112 hard-coded constants into it (methodology section 1), so
# a stock ORB-SLAM2 only exposes ORBextractor.* and a few more.
study: orbslam2-kitti
seed: 1
workers: 4
target:
  kind: orbslam2
  executable: /opt/ORB_SLAM2/Examples/Stereo/stereo_kitti
  vocabulary: /opt/ORB_SLAM2/Vocabulary/ORBvoc.txt
  settings: {template: /opt/ORB_SLAM2/Examples/Stereo/KITTI04-12.yaml}
  timeout: 900s
  min_tracked_fraction: 0.9
  parameters:
    - {name: ORBextractor.nFeatures, type: int, default: 1200, min: 100, max: 5000}
    - {name: ORBextractor.scaleFactor, type: float, default: 1.2, min: 1.05, max: 2.0}
    - {name: ORBextractor.nLevels, type: int, default: 8, min: 1, max: 12}
    - {name: ORBextractor.iniThFAST, type: int, default: 12, min: 1, max: 100}
    - {name: ORBextractor.minThFAST, type: int, default: 7, min: 1, max: 100}
    - {name: ThDepth, type: float, default: 35.0, min: 5.0, max: 200.0}
sequences:
  train-04m: {path: /data/kitti/dataset/sequences/04, frames: "0:135"}
  03m: {path: /data/kitti/dataset/sequences/03, frames: "0:400"}
  05m: {path: /data/kitti/dataset/sequences/05, frames: "0:1000"}
  09: /data/kitti/dataset/sequences/09
space:
  ORBextractor.iniThFAST: {rule: thesis}    # [6, 24] around the settings file's 12
  ORBextractor.minThFAST: {rule: thesis}
  ORBextractor.nLevels: {rule: thesis}
  ORBextractor.nFeatures: {rule: thesis}
  ORBextractor.scaleFactor: {rule: thesis}
  ThDepth: {rule: thesis}
objective: {metric: ate_rmse, align: se3}
steps:
  - baseline: {sequences: [train-04m, 03m, 05m, 09], repeats: 50}
  - sensitivity: {sequence: train-04m, repeats: 5, top: 5}
  - train:
      name: bohb
      sequences: [train-04m]
      optimizer: {kind: bohb, max_resource: 27, eta: 3, resource: frames}
      budget: {time: 8h}
  - select: {top: 5}
  - test: {name: shortened, sequences: [03m, 05m], repeats: 1}
  - test: {name: full, sequences: [09], repeats: 20}
