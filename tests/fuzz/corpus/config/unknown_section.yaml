nonsense:
  x: 1
