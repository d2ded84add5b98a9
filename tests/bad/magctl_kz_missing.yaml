# expect: 5:37: missing key 'kz' in magnetic control: eta = 0.7 < 1 adds the Bouc-Wen hysteresis
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
magnetic_controls:
  - {node: 1, kp: 1e5, kd: 50, eta: 0.7, beta: 1, sigma: 1}
