# expect: 9:10: 'kyy' in bearing is a table over speed: give 'speeds'
whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 10.0}
bearings:
  - node: 1
    kyy: [1e5, 2e5]
