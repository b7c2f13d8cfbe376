# yaml-language-server: $schema=../docs/schema/study.schema.json
# The clean-street study (the main job until the domain-shift one replaced it): the whole thesis
# pipeline on stvo on clean synthetic streets, the conditions stvo's ORB-SLAM2 defaults were
# made for. It has no validate step, so its report says first that nothing is recommended.
# Make its data beside it first:
#   slamtune synth --out data/train  --preset small --frames 60 --trajectory curves   --seed 11
#   slamtune synth --out data/test-a --preset small --frames 50 --trajectory curves   --seed 12
#   slamtune synth --out data/test-b --preset small --frames 50 --trajectory straight --seed 13
#
#   baseline    the default config 10 times per sequence -> reference 95% CIs
#   sensitivity 4 stvo parameters + the placebo (Debug.placebo, ignored by stvo), 9 values
#               each, 2 repeats -> Spearman rho, p-value, bootstrap CI; the placebo must come
#               out not significant; the top 3 are tuned
#   train       the thesis GA (population 8, 4 generations) on the shortened training sequence
#   select      eq. 4.1: training ATE <= l_d of the training sequence, no failure; best 3
#               (if this short budget finds none, the best 3 trained are tested, marked so)
#   test        one run per test sequence (shortened test), then 5 runs each (full test, CIs)
study: clean-street
seed: 1
workers: 2
target:
  kind: stvo
  timeout: 120s
  min_tracked_fraction: 0.9
sequences:
  train-m: {path: data/train, frames: "0:40"}    # the shortened training sequence ("04m")
  test-a: {path: data/test-a}
  test-b: {path: data/test-b}
space:
  ORBextractor.nFeatures: {rule: thesis, points: 9}     # [default/2, 2 default]
  ORBextractor.iniThFAST: {rule: thesis, points: 9}
  Stereo.TH_ORB: {rule: thesis, points: 9}
  Tracking.minInliers: {rule: thesis, points: 9}
objective: {metric: ate_rmse, align: se3}
steps:
  - baseline: {sequences: [train-m, test-a, test-b], repeats: 10}
  - sensitivity: {sequence: train-m, repeats: 2, top: 3, placebo: Debug.placebo}
  - train:
      name: ga
      sequences: [train-m]
      optimizer: {kind: ga, population: 8, generations: 4}
      budget: {runs: 40, time: 6m}
  - select: {top: 3, fallback: best}
  - test: {name: test-short, sequences: [test-a, test-b], repeats: 1}
  - test: {name: test-full, sequences: [test-a, test-b], repeats: 5}
