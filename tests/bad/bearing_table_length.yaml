# expect: 10:10: 'kxx' in bearing has 2 values but 'speeds' has 3
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 10.0}
bearings:
  - node: 1
    speeds: [0, 100, 200]
    kxx: [1e5, 2e5]
