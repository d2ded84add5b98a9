# expect: 6:26: rigid link #2: node 1 is already a slave of rigid link #1 (first at line 5, column 26)
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
rigid_links:
  - {master: 2, slaves: [1]}
  - {master: 3, slaves: [1]}
