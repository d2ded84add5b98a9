# expect: 9:11: analysis #1: name 'out/modes' may only hold letters, digits, '_' and '-'
whirl: 1
materials:
  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.0}
  - {id: 2, z: 0.5}
analyses:
  - name: out/modes
    command: modal
