# Two-disk overhung rotor: both disks outboard of the bearing span, as on a
# single-stage-pair overhung fan or compressor.  The overhang makes the disks'
# gyroscopic moments matter: the forward and backward conical modes split
# strongly with speed (see `whirl campbell`).
#
# Shaft: steel, 40 mm solid, 1.0 m; bearings at z = 0 and 0.5 m; disks at
# z = 0.75 m and 1.0 m, steel, 40 mm thick, 250 mm and 300 mm in diameter:
#   m = rho pi r^2 t,  Jp = m r^2 / 2,  Jt = m (3 r^2 + t^2) / 12.
#   250 mm: m = 15.34 kg, Jp = 0.1198, Jt = 0.06195 kg m^2
#   300 mm: m = 22.09 kg, Jp = 0.2485, Jt = 0.1272 kg m^2
# Bearings: isotropic, 2e7 N/m with 2e3 N s/m (rolling-element bearings in
# damped housings); the first bearing also carries the thrust (kzz) and a
# light torsional spring so that the model has no rigid-body mode.
whirl: 1
title: "Two-disk overhung rotor"
materials:
  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.00}    # bearing A
  - {id: 2, z: 0.25}
  - {id: 3, z: 0.50}    # bearing B
  - {id: 4, z: 0.75}    # disk 1 (overhung)
  - {id: 5, z: 1.00}    # disk 2 (overhung, shaft end)
rods:
  - {nodes: [1, 2], od: 0.04, material: steel, divisions: 3}
  - {nodes: [2, 3], od: 0.04, material: steel, divisions: 3}
  - {nodes: [3, 4], od: 0.04, material: steel, divisions: 3}
  - {nodes: [4, 5], od: 0.04, material: steel, divisions: 3}
masses:
  - {node: 4, m: 15.34, Jt: 0.06195, Jp: 0.1198}   # 250 mm x 40 mm disk
  - {node: 5, m: 22.09, Jt: 0.1272, Jp: 0.2485}    # 300 mm x 40 mm disk
bearings:
  - {node: 1, kxx: 2.0e7, kyy: 2.0e7, cxx: 2.0e3, cyy: 2.0e3, kzz: 1.0e8, ktor: 1.0e3}
  - {node: 3, kxx: 2.0e7, kyy: 2.0e7, cxx: 2.0e3, cyy: 2.0e3}
unbalance:
  # ISO 21940 G6.3 at 3000 rpm for 37.4 kg of disks: e = 6.3e3 / 314.2 = 20 um,
  # U = 37.4 kg x 20 um = 7.5e-4 kg m, split over the two disks
  - {node: 4, me: 3.1e-4, phase: 0}
  - {node: 5, me: 4.4e-4, phase: 0}
operating:
  speed: 3000rpm
  speed_min: 2700rpm
  speed_max: 3300rpm
