# Seed 001: the vertical rotor on passive permanent-magnet ring bearings
# (MSc thesis, Politecnico di Torino; ../shared/reference/seed-001-magnetic-rotor.md).
#
# The thesis gives the assembled rotor's mass and inertia (4.798 kg,
# Ixx = Iyy = 6.657e-3 kg m^2 about the centre of mass, Izz = 6.509e-3 kg m^2)
# but not its drawing, so the geometry below is ASSUMED, built so that mass
# and inertia match the thesis exactly (see validation/seed001/README.md):
#   - steel shaft, 12 mm solid, 177 mm long, pivot at its lower end (z = 0);
#   - two magnet carriers of 0.3 kg each (rotor rings od/id 29.5/24.5 mm on a
#     12 mm bore: Jp = m (ro^2 + ri^2)/2, Jt = m (3 (ro^2 + ri^2) + t^2)/12, t = 10 mm)
#     at z = 30.0 mm (lower bearing) and z = 147.0 mm (upper bearing): a span of
#     117 mm, 58.5 mm either side of the centre of mass, which the reference
#     note finds necessary to reproduce the 9.114 / 14.39 Hz modes;
#   - the central hub at z = 88.5 mm (the centre of mass) takes the rest:
#     m = 4.798 - 0.1563 - 0.6 = 4.0417 kg, Jp = 6.509e-3 - 2.81e-6 - 2 x 3.80e-5,
#     Jt = 6.657e-3 - 4.081e-4 (shaft) - 2 (2.15e-5 + 0.3 x 0.0585^2) (carriers)
#     (a steel disk of about 113 mm x 53 mm).
# Gravity acts along -z.  The sapphire pivot carries the rotor axially only
# (kzz = 1e7 N/m: the 229.8 Hz axial mode of the thesis is sqrt(kzz/m)); it is
# free laterally and in spin, so the spin is a rigid-body mode at 0 Hz.
# Magnet bearings: NdFeB rings, Br = 1.2 T, magnetised the same way, rotor
# rings nested inside the stator rings (radial gap 1.25 mm), rotor stacks 1 mm
# above the stator stacks; upper bearing 2 + 2 rings, lower 4 + 4, rings of a
# stack touching (spacing 0, assumed).  whirl computes their forces and
# stiffnesses from this geometry and linearises them at the static operating
# point for modal and Campbell analyses.
whirl: 1
title: "Seed 001 vertical rotor on permanent-magnet ring bearings"
gravity: [0, 0, -9.81]
materials:
  - {name: steel, E: 2.1e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.0}       # sapphire pivot
  - {id: 2, z: 0.0300}    # lower magnet bearing (4 + 4 rings)
  - {id: 3, z: 0.0885}    # central hub, centre of mass
  - {id: 4, z: 0.1470}    # upper magnet bearing (2 + 2 rings)
  - {id: 5, z: 0.1770}    # top of the shaft
rods:
  - {nodes: [1, 2], od: 0.012, material: steel, divisions: 2}
  - {nodes: [2, 3], od: 0.012, material: steel, divisions: 4}
  - {nodes: [3, 4], od: 0.012, material: steel, divisions: 4}
  - {nodes: [4, 5], od: 0.012, material: steel, divisions: 2}
masses:
  - {node: 2, m: 0.3, Jt: 2.1517e-5, Jp: 3.8034e-5}
  - {node: 3, m: 4.041658, Jt: 4.151038e-3, Jp: 6.430117e-3}
  - {node: 4, m: 0.3, Jt: 2.1517e-5, Jp: 3.8034e-5}
bearings:
  - {node: 1, kzz: 1.0e7}   # pivot: axial only
magnet_bearings:
  - {node: 2, rings: 4, rotor_od: 0.0295, rotor_id: 0.0245, rotor_h: 0.002,
     stator_od: 0.037, stator_id: 0.032, stator_h: 0.002, spacing: 0.0,
     Br: 1.2, magnetisation: same, offset: 0.001}
  - {node: 4, rings: 2, rotor_od: 0.0295, rotor_id: 0.0245, rotor_h: 0.002,
     stator_od: 0.037, stator_id: 0.032, stator_h: 0.002, spacing: 0.0,
     Br: 1.2, magnetisation: same, offset: 0.001}
# The studies of validation/seed001 (README.md, spindown.md), for
# `whirl run models/seed001_magnetic_rotor.yaml [--only NAME]`; out paths are
# relative to the current directory (run from the repository root).
# The spin-down takes about 100 s of integration.
analyses:
  - name: modes
    command: modal
    options: {modes: 6}
  - name: magnets
    command: magnets
  - name: campbell
    command: campbell
    options: {speeds: "0:300rad/s:61", modes: 6, png: out/seed001-campbell.png}
  - name: spindown
    command: transient
    options:
      t-end: 250s
      dt-out: 2ms
      speed0: 314rad/s
      torque: [const:0.001, viscous:6e-5]
      offset: 3:x:5e-4
      probe: [3, 2, 4]
      rayleigh-beta: 100us
      out: out/seed001-spindown
      png: out/seed001-spindown/plot.png
