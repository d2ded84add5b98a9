whirl: 1
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 2.0, Jp: 0.01}
bearings:
  - {node: 1, kxx: 1.0e6, kyy: 1.0e6, kzz: 4.0e6}
analyses:
  - command: modal
    options: {modes: 4, json: true, quiet: false}
  - name: spin-down_1
    command: transient
    options:
      t-end: 300s
      speed0: "314rad/s"
      torque: [const:0.001, viscous:6e-5]
      probe: [1]
      out: out/spin
  - {command: static}
