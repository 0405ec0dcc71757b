# expect: triangle inequality
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
  - {id: 3, position: [0, 2, 0]}
formation:
  distances: [[0, 1, 5], [1, 0, 1], [5, 1, 0]]
