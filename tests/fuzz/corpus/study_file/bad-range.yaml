study: s
target: {kind: stvo}
sequences:
  a: x
space:
  ORBextractor.nFeatures: {min: 10, max: 1}
steps:
  - baseline: {sequences: [a], repeats: 0}
