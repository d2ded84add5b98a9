# expect: 5:46: Bouc-Wen exponent n = 0 must be >= 1
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
magnetic_controls:
  - {node: 1, kp: 1e5, eta: 0.5, kz: 1e5, n: 0}
