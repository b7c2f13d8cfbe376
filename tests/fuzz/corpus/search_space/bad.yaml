space:
  a: {type: float, min: 2, max: 1}
  b: {type: wat}
  c: {rule: thesis}
