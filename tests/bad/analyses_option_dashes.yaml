# expect: 12:7: option '--t-end' in analysis 'spin': write option names without the leading '--' ('t-end')
whirl: 1
materials:
  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.0}
  - {id: 2, z: 0.5}
analyses:
  - name: spin
    command: transient
    options:
      --t-end: 300s
