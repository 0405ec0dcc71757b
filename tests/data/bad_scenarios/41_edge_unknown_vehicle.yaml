# expect: formation
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  edges: [{i: 1, j: 5, distance: 2}]
