# expect: 5:29: rigid link #1: node 2 is the link's master and cannot also be its slave
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
rigid_links:
  - {master: 2, slaves: [1, 2]}
