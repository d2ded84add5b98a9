# expect: 5:32: rigid link #1: node 1 is listed twice in slaves (first at line 5, column 26)
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
rigid_links:
  - {master: 2, slaves: [1, 3, 1]}
