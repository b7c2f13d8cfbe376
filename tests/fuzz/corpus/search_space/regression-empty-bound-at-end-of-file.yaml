space:
  a:
    type: int
    min:
