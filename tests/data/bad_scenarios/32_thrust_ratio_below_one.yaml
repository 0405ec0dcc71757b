# expect: controller.altitude.max_thrust_ratio
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
controller:
  altitude: {max_thrust_ratio: 0.9}
