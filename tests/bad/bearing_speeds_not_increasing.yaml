# expect: 9:13: 'speeds' must increase strictly: speeds[2] = 100
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 10.0}
bearings:
  - node: 1
    speeds: [0, 200, 100]
    kxx: [1e5, 2e5, 3e5]
