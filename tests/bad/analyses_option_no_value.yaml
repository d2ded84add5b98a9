# expect: 12:7: 'speed0' in the options of analysis 'transient-1' has no value: give one (or true for a flag)
whirl: 1
materials:
  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.0}
  - {id: 2, z: 0.5}
analyses:
  - command: transient
    options:
      t-end: 1s
      speed0:
