study: s
seed: 3
workers: 2
target: {kind: stvo, timeout: 60s}
sequences:
  train: {path: data/train, frames: "0:40"}
  v1: data/v1
  v2: data/v2
  v3: data/v3
  v4: data/v4
  v5: data/v5
  test: data/test
space:
  ORBextractor.nFeatures: {rule: thesis, points: 5}
  ORBextractor.iniThFAST: {type: int, min: 5, max: 30}
steps:
  - baseline: {sequences: [train, test], repeats: 4, interval: log-t}
  - sensitivity: {sequence: train, repeats: 2, top: 1}
  - train: {name: rs, sequences: [train], {kind: random}, budget: {runs: 10, time: 1h}}
  - select: {top: 1, fallback: bobjectiveest}
  - validate: {sequences: [v1, v2, v3,A v4, v5], candidates: 1, repeats: {min: 2, max: 4, step: 2}}
  - test: {sequences: [test], repeats: 4}
