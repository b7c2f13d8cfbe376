# yaml-language-server: $schema=../docs/schema/study.schema.json
# A small study for trying the cluster executors out (docs/usage/cluster.md, "A one-machine
# Slurm and PostgreSQL for trying it out"): stvo on two short synthetic streets, about 20 runs
# of a second or two. Make its data beside it first:
#   slamtune synth --out data/train --preset small --frames 30 --seed 21 --quiet
#   slamtune synth --out data/test  --preset small --frames 30 --seed 22 --quiet
# It has no `workers:` on purpose: with --executor workers|slurm the driver queues for the
# --workers it is given.
study: cluster-try
seed: 1
target:
  kind: stvo
  timeout: 120s
sequences:
  train: data/train
  test: data/test
space:
  ORBextractor.nFeatures: {rule: thesis, points: 5}
  Tracking.minInliers: {rule: thesis, points: 5}
steps:
  - baseline: {sequences: [train, test], repeats: 3}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 8},
            parameters: space}
  - select: {top: 1, fallback: best}
  - test: {name: test-full, sequences: [test], repeats: 3}
