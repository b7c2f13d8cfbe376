# yaml-language-server: $schema=../docs/schema/study.schema.json
# "As accurate, but faster": the main job's domain (scripts/synth-main-job-sequences.sh makes
# the sequences in data/, as for examples/main-job.yaml), tuned for accuracy and CPU time
# together. A config may be slower to be more accurate, or less accurate to be faster; this
# study asks for the second: a config whose ATE is at most 10 % above the default's on
# sequences the tuning never saw, and whose CPU seconds per frame are lower there.
# How it decides: docs/usage/method.md ("Accuracy and speed together").
#
#   baseline    the default 8 times on the training and test sequences
#   train       NSGA-II on accuracy (ATE over the default's) and CPU seconds per frame; the
#               failure rate a constraint (a config failing more than 1 run in 10 is infeasible)
#   select      the non-dominated configs (the trained front; eq. 4.1 is not asked: a faster
#               config need not be more accurate)
#   validate    5 of the front, spread along it, raced against the default on eight sequences:
#               each survivor shown within the margin (or better) and faster, each claim with
#               Holm-adjusted p < 0.05 / 2 looks, the sequence as the unit of evidence
#   test        the survivors on four test sequences, 8 runs each, paired with the default's
#               runs of the same seeds (each test sequence's verdict: a Student-t bound)
#   recommend   the survivor `prefer: speed` ranks first (`slamtune recommend --prefer
#               accuracy|balanced` asks for another), with its speed-up and 95 % interval
study: fast-and-accurate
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
  ORBextractor.nFeatures: {rule: thesis, points: 7}     # fewer features: less work per frame
  ORBextractor.nLevels: {rule: thesis, points: 7}       # fewer pyramid levels: likewise
  ORBextractor.iniThFAST: {rule: thesis, points: 7}
  ORBextractor.minThFAST: {rule: thesis, points: 7}
objectives:
  - {metric: ate_rmse, align: se3}
  - {metric: cpu_seconds_per_frame}
  - {metric: failure_rate, at_most: 0.1}
steps:
  - baseline:
      sequences: [train-a, train-b, test-a, test-b, test-c, test-d]
      repeats: 8
      interval: log-t
  - train:
      name: front
      sequences: [train-a, train-b]
      optimizer: {kind: nsga2, population: 8, generations: 6}
      budget: {runs: 96, time: 6m}
  - select: {}
  - validate:
      sequences: [val-1, val-2, val-3, val-4, val-5, val-6, val-7, val-8]
      candidates: 5
      repeats: {min: 2, max: 4, step: 2}
      margin: 10%
      prefer: speed
  - test:
      name: held-out
      sequences: [test-a, test-b, test-c, test-d]
      repeats: 8
      interval: log-t
