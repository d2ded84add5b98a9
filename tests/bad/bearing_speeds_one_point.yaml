# expect: 9:13: 'speeds' has 1 point
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 10.0}
bearings:
  - node: 1
    speeds: [100]
    cxx: [50]
