# expect: timeline[0].clear_goal: write clear_goal: true
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
goal: {x: 3, y: 0}
timeline:
  - {at: 5, clear_goal: false}
