# expect: timeline[0].at
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
timeline:
  - {goal: {x: 1, y: 1}}
