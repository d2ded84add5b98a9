# expect: 5:70: clearance = 0.03 m must be less than the journal radius
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
journal_bearings:
  - {node: 1, model: short, diameter: 0.05, length: 0.02, clearance: 0.03, viscosity: 0.03}
