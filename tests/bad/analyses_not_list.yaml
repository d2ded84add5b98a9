# expect: 9:3: expected a list of analysis entries for 'analyses', got a mapping
whirl: 1
materials:
  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.0}
  - {id: 2, z: 0.5}
analyses:
  command: modal
