# expect: 9:17: 'speeds' in bearing
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 10.0}
bearings:
  - node: 1
    speeds: [0, 3000rpn]
    kxx: [1e5, 2e5]
