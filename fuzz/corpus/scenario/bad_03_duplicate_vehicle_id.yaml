# expect: vehicles[1].id
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 1, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
