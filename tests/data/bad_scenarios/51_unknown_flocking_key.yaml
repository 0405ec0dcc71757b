# expect: controller.flocking.kappa
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
controller:
  law: flocking
  flocking: {lattice_distance_m: 2, kappa: 1.2}
