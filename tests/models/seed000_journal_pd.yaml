# Seed 000 in its dimensionless form (../shared/reference/seed-000-mhd-rotor.md):
# time scaled by the spin (omega = 1), displacements by the clearance (c = 1),
# forces by m c omega^2 (m = 1).  A rigid journal in a long (Gumbel pi-film)
# bearing with a PD magnetic control to ground (the chapter's eq. 1 without the
# housing excitation, Q0 = 0), Fig. 4a numbers: bearing number C = 0.03,
# alpha_m = kd = 0.001, gamma_m = kp = 450.
# The long model's force scale is K = 12 mu R^3 L / c^2 and its tangential
# force (pi/2) K eps (omega - 2 phi') / ((2 + eps^2) sqrt(1 - eps^2)) equals the
# chapter's P_tau = C pi eps (1 - 2 phi') / (q sqrt(p)) when K = 2 C: with
# R = 2 (D = 4), L = 1, c = 1: mu = 2 C / (12 R^3 L) = 6.25e-4.
# Linearised at the centre (the static point, no load) the film adds the
# isotropic damping pi K / 2 = pi C and the cross-coupled stiffness
# pi K omega / 4 = pi C / 2, so in r = x + i y
#     r'' + (kd + pi C) r' + (kp - i pi C / 2) r = 0.
# The axial spring only keeps z from being a rigid-body mode.
whirl: 1
title: "Seed 000 dimensionless journal in a long bearing with PD magnetic control (linear check)"
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 1.0}
bearings:
  - {node: 1, kzz: 1500}
journal_bearings:
  - {node: 1, model: long, diameter: 4.0, length: 1.0, clearance: 1.0, viscosity: 6.25e-4}
magnetic_controls:
  - {node: 1, kp: 450, kd: 0.001}
operating: {speed: 1.0}
