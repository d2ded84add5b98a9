# expect: 5:22: model must be 'short', 'long', 'finite' or 'seed002_printed', not 'ocvirk'
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
journal_bearings:
  - {node: 1, model: ocvirk, diameter: 0.05, length: 0.02, clearance: 5e-5, viscosity: 0.03}
