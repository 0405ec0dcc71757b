# expect: controller.altitude.kd
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
controller:
  altitude: {kp: 2.0, kd: 2.8}
