# expect: 11:14: expected a value (text, a number, true for a flag, or a list of values) for 'probe' in the options of analysis 'transient-1', got a mapping
whirl: 1
materials:
  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.0}
  - {id: 2, z: 0.5}
analyses:
  - command: transient
    options:
      probe: {node: 1}
