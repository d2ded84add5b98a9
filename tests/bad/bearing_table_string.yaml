# expect: 10:15: expected a number for 'cyy' in bearing, got a string
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 10.0}
bearings:
  - node: 1
    speeds: [0, 100]
    cyy: [10, fast]
