# A rigid rotor on two bearings, built with a rigid link: the body's mass
# m = 10 kg, transverse inertia Jt = 0.3 kg m^2 and polar inertia
# Jp = 0.05 kg m^2 sit at its centre of gravity (node 1, z = 0); the journals
# (nodes 2 at z = -0.1 m and 3 at z = +0.2 m) move with it as one rigid body.
# Bearings k1 = 2 MN/m at node 2 and k2 = 1.5 MN/m at node 3 (k1 a != k2 b:
# bounce and pitch are coupled).  Closed form of the 2-DOF rigid rotor
# (tests/unit/test_rigid_link.c): det([[k1+k2, k2 b - k1 a], [k2 b - k1 a,
# k1 a^2 + k2 b^2]] - w^2 diag(m, Jt)) = 0 gives w = 486.96 and 616.06 rad/s
# at rest.  The axial and torsional springs keep z and θz supported.
whirl: 1
title: "Rigid rotor on two bearings (rigid link)"
nodes:
  - {id: 1, z: 0.0}
  - {id: 2, z: -0.1}
  - {id: 3, z: 0.2}
masses:
  - {node: 1, m: 10.0, Jt: 0.3, Jp: 0.05}
rigid_links:
  - {master: 1, slaves: [2, 3]}
bearings:
  - {node: 2, kxx: 2.0e6, kyy: 2.0e6, kzz: 1.0e6, ktor: 1.0e3}
  - {node: 3, kxx: 1.5e6, kyy: 1.5e6}
unbalance:
  - {node: 3, me: 1.0e-4}
