# expect: 6:14: rigid link #2: master node 1 is a slave of rigid link #1 (at line 5, column 26); links cannot be chained
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
rigid_links:
  - {master: 2, slaves: [1]}
  - {master: 1, slaves: [3]}
