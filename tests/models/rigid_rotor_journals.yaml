# A rigid rotor on two short (Ocvirk) journal bearings, for the initial
# offset at speed (tests/unit/test_transient_offset_speed.c, tests/cli/
# transient_offset_speed.sh).  The body (m = 20 kg, Jt = 0.4, Jp = 0.05
# kg m^2) sits at node 2 midway between the journals (nodes 1 and 3, 0.2 m
# either side, rigid link), so each film carries W = m g / 2 = 98.1 N and a
# push at the centre loads both films alike.  Journals D = 50 mm,
# L = 20 mm, c = 50 um, mu = 0.02 Pa s; at 100 rad/s the Sommerfeld number
# S = (R/c)^2 mu N / (W / (L D)) = 0.81 gives the eccentricity ratio
# eps = 0.458 of the short-bearing relation.  At rest the films carry
# nothing: the rotor has no operating point there.  The axial spring and
# the torsional one only keep z and the spin angle's static DOF supported.
whirl: 1
title: "Rigid rotor on two short journal bearings"
gravity: [0, -9.81, 0]
nodes:
  - {id: 1, z: -0.2}   # journal A
  - {id: 2, z: 0.0}    # centre of mass
  - {id: 3, z: 0.2}    # journal B
masses:
  - {node: 2, m: 20.0, Jt: 0.4, Jp: 0.05}
rigid_links:
  - {master: 2, slaves: [1, 3]}
bearings:
  - {node: 2, kzz: 1.0e7, ktor: 1.0e3}
journal_bearings:
  - {node: 1, model: short, diameter: 0.05, length: 0.02, clearance: 5.0e-5, viscosity: 0.02}
  - {node: 3, model: short, diameter: 0.05, length: 0.02, clearance: 5.0e-5, viscosity: 0.02}
operating:
  speed: 100rad/s
