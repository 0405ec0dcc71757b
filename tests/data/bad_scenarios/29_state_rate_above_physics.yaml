# expect: world.state_rate_hz
world:
  physics_rate_hz: 100
  state_rate_hz: 1000
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
