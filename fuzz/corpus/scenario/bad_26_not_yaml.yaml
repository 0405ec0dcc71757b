# expect: not valid YAML
vehicles: [ {id: 1, position: [0, 0, 0]
formation: {distances: [[0]]
