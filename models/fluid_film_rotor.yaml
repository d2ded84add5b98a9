# A flexible rotor on two plain journal bearings (oil films, short-bearing
# theory): a 50 mm steel shaft, 0.8 m between the journals, with a 30 kg disk
# at mid-span.  The films are nonlinear elements; `whirl modal`, `campbell`,
# `unbalance` and `report` linearise them at the static operating point at
# the analysis speed (the film carries the weight only when the journal
# spins), `whirl transient` uses the full film forces.
#
# Journals: D = 50 mm, L = 25 mm (L/D = 0.5, where Ocvirk's short-bearing
# solution is a fair approximation), radial clearance c = 50 um (c/R = 0.002),
# ISO VG 32 oil at about 50 C (mu = 0.03 Pa s).  Sommerfeld number at
# 3000 rpm: S = mu N L D / W (R/c)^2 = 0.03 x 50 x 0.025 x 0.05 / 208 x 500^2
# = 2.3 with W = 208 N per bearing (half of 42.3 kg x 9.81): a lightly
# loaded bearing, eccentricity ratio about 0.1 (docs/fluid-film.md).
# whirl report flags the second critical speed (~3890 rpm, 18 % above the
# range where API 684 asks ~26 %): an instructive FAIL.
# Disk: 300 mm x 54 mm steel: m = 29.8 kg, Jp = m r^2 / 2, Jt = m (3 r^2 + t^2) / 12.
whirl: 1
title: "Flexible rotor on two short journal bearings"
gravity: [0, -9.81, 0]
materials:
  - {name: steel, E: 2.11e11, nu: 0.3, rho: 7810}
nodes:
  - {id: 1, z: 0.0}     # journal A
  - {id: 2, z: 0.2}
  - {id: 3, z: 0.4}     # disk
  - {id: 4, z: 0.6}
  - {id: 5, z: 0.8}     # journal B
rods:
  - {nodes: [1, 2], od: 0.05, material: steel, divisions: 2}
  - {nodes: [2, 3], od: 0.05, material: steel, divisions: 2}
  - {nodes: [3, 4], od: 0.05, material: steel, divisions: 2}
  - {nodes: [4, 5], od: 0.05, material: steel, divisions: 2}
masses:
  - {node: 3, m: 29.8, Jt: 0.1749, Jp: 0.3353}
bearings:
  # axial and torsional restraint only (thrust collar, coupling); the lateral
  # support is the oil film
  - {node: 1, kzz: 1.0e8, ktor: 1.0e3}
journal_bearings:
  - {node: 1, model: short, diameter: 0.05, length: 0.025, clearance: 5.0e-5, viscosity: 0.03}
  - {node: 5, model: short, diameter: 0.05, length: 0.025, clearance: 5.0e-5, viscosity: 0.03}
unbalance:
  - {node: 3, me: 1.0e-4, phase: 0}   # 100 g mm at the disk
operating:
  speed: 3000rpm
  speed_min: 2700rpm
  speed_max: 3300rpm
