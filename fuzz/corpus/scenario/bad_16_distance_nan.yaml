# expect: formation.distances[0][1]
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, .nan], [.nan, 0]]
