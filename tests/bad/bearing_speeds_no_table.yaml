# expect: 9:13: 'speeds' in bearing without a coefficient table
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 10.0}
bearings:
  - node: 1
    speeds: [0, 100]
    kxx: 1e5
