# expect: 5:103: n_axial = 1 must be 0 (from tol) or even in [2, 512]
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
journal_bearings:
  - {node: 1, model: finite, diameter: 0.05, length: 0.02, clearance: 5e-5, viscosity: 0.03, n_axial: 1}
