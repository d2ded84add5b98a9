# expect: 5:37: magnetic control #1: eta = 1.2 must be in [0, 1]
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
magnetic_controls:
  - {node: 1, kp: 1e5, kd: 50, eta: 1.2}
