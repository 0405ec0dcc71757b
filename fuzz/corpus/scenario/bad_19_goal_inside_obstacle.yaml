# expect: goal
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
obstacles:
  - {id: 1, x: 5, y: 5, radius: 1}
goal: {x: 5.2, y: 4.9}
