# expect: 9:5: missing required key 'command' in analysis
whirl: 1
materials:
  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.0}
  - {id: 2, z: 0.5}
analyses:
  - name: modes
    options: {modes: 4}
