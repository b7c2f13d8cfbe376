space:
  a: {type: float, min: 0.1, max: 10, points: 00000000000000100002}
  2.5, 4]}
