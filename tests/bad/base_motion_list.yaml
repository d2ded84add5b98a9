# expect: 5:3: expected a mapping (key: value) for 'base_motion', got a list of 1
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
base_motion:
  - {y: 1e-4, freq: 50}
