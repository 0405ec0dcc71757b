# expect: vehicles
vehicles: {id: 1, position: [0, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
