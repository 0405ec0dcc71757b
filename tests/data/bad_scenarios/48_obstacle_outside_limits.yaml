# expect: obstacle 1 centre (9, 0) is outside the world limits x [-5, 5], y [-5, 5] m
world:
  limits: {x: [-5, 5], y: [-5, 5], z: [0, 5]}
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
obstacles:
  - {id: 1, x: 9, y: 0, radius: 0.5}
