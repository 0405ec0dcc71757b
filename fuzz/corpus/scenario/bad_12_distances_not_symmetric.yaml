# expect: formation.distances
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
  - {id: 3, position: [0, 2, 0]}
formation:
  distances: [[0, 2, 2], [2, 0, 2], [3, 2, 0]]
