# expect: 5:30: harmonic load #1: freq = 0 rad/s must be > 0
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
harmonic_loads:
  - {node: 2, fy: 100, freq: 0}
