# expect: 5:5: missing required key 'freq' in harmonic load
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
harmonic_loads:
  - {node: 2, fy: 100}
