# expect: 5:99: tol = 1e-12 must be 0 (default 1e-3) or in [1e-8, 0.5]
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
journal_bearings:
  - {node: 1, model: finite, diameter: 0.05, length: 0.02, clearance: 5e-5, viscosity: 0.03, tol: 1e-12}
