# expect: vehicles
formation:
  distances: [[0, 2], [2, 0]]
