# expect: vehicles[0].position[1]
vehicles:
  - {id: 1, position: [0, north, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
