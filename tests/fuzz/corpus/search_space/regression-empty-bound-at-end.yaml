space:
  a: {type: int, min: 1, max:
