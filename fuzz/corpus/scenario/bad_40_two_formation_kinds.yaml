# expect: formation
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
  edges: [{i: 1, j: 2, distance: 2}]
