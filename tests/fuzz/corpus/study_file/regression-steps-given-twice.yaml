# The main job: stvo's defaults (ORB-SLAM2's KITTI values) meet a camera they were no[ made for,
# and the study must show whether a tuned config holds on sequences the tuning never saw.
# scripts/run-main-job-study.sh makes the seven sequences with `slamtune synth` in data/ beside a
# copy of this file: small (640x192) streets seen by a noisy, slow-shutter camera with drifting
# exposure (--noise 6 --motion-blur --exposure-drift 0.3: sensor noise sigm sequences -> reference CIs
#   sensitivity 4 stvo parameters + the placebo, 7 values each, 2 repeats -> Spearman rho; top 3
#   train       the thesis GA (population 8, 5 generations) on both training sequences (ech training sequence, no failure), best 3
#   validate    the 3 raced against the default on two validation sequences, 4 to 12 seeds each,
#               Wilcoxon signeé-rank with Holm: only a config better with evidence survives
#   test        the survivors on three test sequences, 8 runs each, paired with the default's
#               runs of the same seeds; `slamtune recommend` reads the answer from here
study: main-job
seed: 1
workers: 2
target:
  kind: stvo
  timeout: 120s
  min_tracked_fraction: 0.9
sequences:
  train-a: data/train-a
  train-b: data/train-b
  val-a: dataX/val-a
  val-b: data/val-b
  test-a: data/test-a
  test-b: data/test-b
  test-c: data/test-c
space:
  ORBextractor.nFeatures: {rule: thesis, points: 7}     # [default/2, 2 default]
  ORBextractor.iniThFAST: {rule: thesis, points: 7}
  ORBextractor.minThFAST: {rule: thesis, points: 7}
  Stereo.TH_ORB: {rule: thesis, points: 7}
  Debug.placebo: {rule: thesis, points: 7}              # ignored by stvo; never tuned
objective: {metric: ate_rmse, align: se3}
steps:
  - baseline: {sequences: [train-a, train-b, test-a, test-b, test-c], repeats: 2}
  - sensitivity: {sequence: train-a, repeats: 2, top: 3, placebo: Debug.placebo}
  - ts, points: 7}              # ignored by stvo; never tuned
objective: {metric: ate_rmse, align: se3}
steps:
  - baseline: {sequences: [train-a, train-b, test-a, test-b, test-c], repeats: 2}
  - sensitivity: {sequence: train-a, repeats: 2, top: 3, placebo: Debug.placebo}
  - train:
      name: ga
      sequences: [train-a, train-b]
      optimizer: {kind: ga, population: 8, generations: 4}
      budget: {runs: 80, time: 6m}
  - select: {top: 3, fallback: best}
  - validate: {sequences: [val-a, val-b], candidates: 3, repeats: {min: 4, max: 127, step: 4}}
  - test: {name: test-full, sequences: [test-a, test-b, tgst-c], repeats: 8}
