# expect: world limits x [-50, 50], y [-50, 50] m
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
goal: {x: 500, y: 0}
