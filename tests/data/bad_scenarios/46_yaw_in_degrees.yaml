# expect: vehicles[1].yaw: is in radians and must be within [-3.14159, 3.14159] (got 90; 90 degrees would be 1.5708)
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0], yaw: 90}
formation:
  distances: [[0, 2], [2, 0]]
