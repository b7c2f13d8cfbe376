space:
  a: {type: float, min: 0.1, max: 2, log: true}
  b: {rule: thesis, default: 10, points: 5}
  c: {type: int, min: 1, max: 9, step: 2}
  d: {type: categorical, values: [x, y, z]}
  e: {type: bool}
  f: {values: [1, 2.5, 4]}
