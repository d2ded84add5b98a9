# expect: 5:111: feed_at_max_film (p = 0 on the line of maximum film) needs model 'finite'
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
journal_bearings:
  - {node: 1, model: short, diameter: 0.05, length: 0.02, clearance: 5e-5, viscosity: 0.03, feed_at_max_film: true}
