# expect: 12:11: analysis #2: duplicate name 'modes' (first used by analysis #1 at line 9, column 5)
whirl: 1
materials:
  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.0}
  - {id: 2, z: 0.5}
analyses:
  - name: modes
    command: modal
    options: {modes: 4}
  - name: modes
    command: campbell
    options: {speeds: "0:3000rpm:11"}
