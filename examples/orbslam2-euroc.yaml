# yaml-language-server: $schema=../docs/schema/study.schema.json
# ORB-SLAM2 on EuRoC MAV (stereo, ASL folders). Every path below is a placeholder: point them at
# your build of ORB-SLAM2 (its Examples/Stereo/stereo_euroc, the ORBvoc.txt vocabulary and its
# Examples/Stereo/EuRoC.yaml, whose ORBextractor values the tuner patches per run) and at your
# EuRoC copy (each sequence a folder holding mav0/). The calibration of the settings file
# (Camera.*, LEFT.* and RIGHT.* K, D, R, P) is not the template's: the target writes it per run
# from the sequence's mav0/cam0/sensor.yaml and mav0/cam1/sensor.yaml and their rectification,
# and scores ORB-SLAM2's camera poses in the body frame, moved by T_BS, against
# state_groundtruth_estimate0 (docs/usage/run.md, docs/usage/sequences.md).
study: orbslam2-euroc
seed: 1
workers: 2
target:
  kind: orbslam2
  executable: /opt/ORB_SLAM2/Examples/Stereo/stereo_euroc
  vocabulary: /opt/ORB_SLAM2/Vocabulary/ORBvoc.txt
  settings: {template: /opt/ORB_SLAM2/Examples/Stereo/EuRoC.yaml}
  timeout: 900s
  min_tracked_fraction: 0.9
  parameters:
    - {name: ORBextractor.nFeatures, type: int, default: 1200, min: 100, max: 5000}
    - {name: ORBextractor.scaleFactor, type: float, default: 1.2, min: 1.05, max: 2.0}
    - {name: ORBextractor.nLevels, type: int, default: 8, min: 1, max: 12}
    - {name: ORBextractor.iniThFAST, type: int, default: 20, min: 1, max: 100}
    - {name: ORBextractor.minThFAST, type: int, default: 7, min: 1, max: 100}
    - {name: ThDepth, type: float, default: 35.0, min: 5.0, max: 200.0}
sequences:
  # rectify_alpha: how much of the distorted images the rectification (LEFT/RIGHT R and P of
  # every run's settings) keeps; ground_truth: how the 200 Hz ground truth pairs with the frames
  # (docs/usage/sequences.md). These are the defaults.
  train-MH01m: {path: /data/euroc/MH_01_easy, frames: "0:1200", rectify_alpha: 0.0,
                ground_truth: {offset: 0.0, max_diff: 0.01}}
  MH03: /data/euroc/MH_03_medium
  V101: /data/euroc/V1_01_easy
  V202m: {path: /data/euroc/V2_02_medium, frames: "0:1500"}
space:
  ORBextractor.iniThFAST: {rule: thesis}
  ORBextractor.minThFAST: {rule: thesis}
  ORBextractor.nLevels: {rule: thesis}
  ORBextractor.nFeatures: {rule: thesis}
  ORBextractor.scaleFactor: {rule: thesis}
  ThDepth: {rule: thesis}
objective: {metric: ate_rmse, align: se3}
steps:
  - baseline: {sequences: [train-MH01m, MH03, V101, V202m], repeats: 20}
  - sensitivity: {sequence: train-MH01m, repeats: 5, top: 5}
  - train:
      name: bohb
      sequences: [train-MH01m]
      optimizer: {kind: bohb, max_resource: 27, eta: 3, resource: frames}
      budget: {time: 8h}
  - select: {top: 5}
  - test: {name: full, sequences: [MH03, V101, V202m], repeats: 10}
