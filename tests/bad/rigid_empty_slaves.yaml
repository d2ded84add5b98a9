# expect: 5:25: 'slaves' in rigid link is empty: list at least one node id
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
rigid_links:
  - {master: 2, slaves: []}
