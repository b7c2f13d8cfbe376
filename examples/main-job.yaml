# yaml-language-server: $schema=../docs/schema/study.schema.json
# The main job: stvo's defaults (ORB-SLAM2's KITTI values) meet a camera they were not made for,
# and the study must show whether a tuned config holds on sequences the tuning never saw.
# scripts/run-main-job-study.sh makes the fourteen sequences with `slamtune synth` in data/
# beside a copy of this file (scripts/synth-main-job-sequences.sh): small (640x192) streets at
# dusk, a camera that gets a quarter of the light (--light 0.25, 20 electrons per grey level,
# read noise 3 electrons, gain 1: photon shot noise, and corners with a quarter of their
# contrast, so KITTI's FAST thresholds of 20 and 7 grey levels find few true corners), each
# sequence with its own seed. Why this domain: docs/usage/method.md ("The main job").
# Budget: <= 15 minutes on 2 cores, build included.
#
#   baseline    the default config 8 times on the training and test sequences -> reference CIs
#               (log-t: a positive, skewed ATE from few runs)
#   sensitivity 4 stvo parameters + the placebo, 7 values each, 1 run -> Spearman rho; top 3
#   train       the thesis GA (population 8, 5 generations) on both training sequences (each
#               trial's objective: its ATE over the default's, averaged over the two)
#   select      eq. 4.1 (training ATE <= l_d on each training sequence, no failure), best 3
#   validate    the 3 raced against the default on eight 40-frame validation sequences, 2 then
#               4 seeds each; the sequence is the unit of evidence, so eight sequences are what
#               3 candidates and 2 looks need (3 x 2^-8 < 0.05 / 2)
#   test        the survivors on four test sequences, 8 runs each, paired with the default's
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
  val-1: data/val-1
  val-2: data/val-2
  val-3: data/val-3
  val-4: data/val-4
  val-5: data/val-5
  val-6: data/val-6
  val-7: data/val-7
  val-8: data/val-8
  test-a: data/test-a
  test-b: data/test-b
  test-c: data/test-c
  test-d: data/test-d
space:
  ORBextractor.nFeatures: {rule: thesis, points: 7}     # [default/2, 2 default]
  ORBextractor.iniThFAST: {rule: thesis, points: 7}
  ORBextractor.minThFAST: {rule: thesis, points: 7}
  Stereo.TH_ORB: {rule: thesis, points: 7}
  Debug.placebo: {rule: thesis, points: 7}              # ignored by stvo; never tuned
objective: {metric: ate_rmse, align: se3}
steps:
  - baseline:
      sequences: [train-a, train-b, test-a, test-b, test-c, test-d]
      repeats: 8
      interval: log-t
  - sensitivity: {sequence: train-a, repeats: 1, top: 3, placebo: Debug.placebo}
  - train:
      name: ga
      sequences: [train-a, train-b]
      optimizer: {kind: ga, population: 8, generations: 5}
      budget: {runs: 80, time: 4m}
  - select: {top: 3, fallback: best}
  - validate:
      sequences: [val-1, val-2, val-3, val-4, val-5, val-6, val-7, val-8]
      candidates: 3
      repeats: {min: 2, max: 4, step: 2}
  - test:
      name: test-full
      sequences: [test-a, test-b, test-c, test-d]
      repeats: 8
      interval: log-t
