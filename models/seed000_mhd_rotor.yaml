# Seed 000 (rigid rotor in a magneto-hydrodynamic bearing), the hysteretic
# model of the chapter's eq. 28 at its Fig. 5 parameters, DIRECT READING.
# Source: ../shared/seeds/000_*.txt, ../shared/reference/seed-000-mhd-rotor.md;
# validation and figures: validation/seed000/README.md.
#
# Units: the chapter's dimensionless ones. Time tau = omega t (the spin is
# 1 rad/s), displacements over the clearance c (c = 1), forces over m c omega^2
# (m = 1).  A dimensional copy (1 kg, c = 100 um, omega = 300 rad/s) is
# tests/models/seed000_mhd_rotor_si.yaml; the conversion is listed there and
# tests/cli/seed000_mhd.sh checks that both give the same trajectories.
#
# Eq. 28 as this file reads it (x, y journal centre, z1, z2 Bouc-Wen states):
#   x'' = P_r cos(phi) - P_tau sin(phi) - alpha_m x' - eta gamma_m x - (1 - eta) z1
#   y'' = P_r sin(phi) + P_tau cos(phi) - alpha_m y' - eta gamma_m y - (1 - eta) z2
#         + Q sin(w tau)                                     (Q0 = 0)
#   z' = kz u' - beta |u'| |z|^(n-1) z - sigma u' |z|^n     (u = x, y)
# * film (P_r, P_tau): the long-bearing Gumbel pi-film, journal spinning at 1.
#   whirl's `long` model has the tangential force (pi/2) K eps (omega - 2 phi')
#   / ((2 + eps^2) sqrt(1 - eps^2)), K = 12 mu R^3 L / c^2; the chapter's
#   P_tau = C pi eps (1 - 2 phi') / (q sqrt(p)), q = 2 + eps^2, p = 1 - eps^2,
#   so K = 2 C; the radial wedge terms agree then too (2 C eps^2 (1 - 2 phi')
#   / (p q)).  With R = 2 (D = 4), L = 1, c = 1: mu = 2 C / 96 = C / 48.
#   C = 0.2 (Fig. 5): mu = 0.2 / 48 = 4.1666666666666667e-3.  The squeeze
#   term is whirl's (it has the eps eps'/p term the chapter's printed P_r
#   lacks: docs/fluid-film.md), so this is the chapter's film, not its print.
# * magnetic part: whirl's magnetic_controls law
#   f = -kd u' - eta kp (u - u0) - (1 - eta) z with kd = alpha_m = 0,
#   kp = gamma_m = 500, eta = 1e-4, u0 = x0 = y0 = 0, kz = 5.5e-5, beta = 15,
#   sigma = 0.25, n = 1.  The restoring force is -eta gamma_m x - (1 - eta) z:
#   gamma_m multiplies the elastic part only (the placement of gamma_m is
#   uncertain in the extraction; this is the reference note's reading).
# * excitation: Q sin(w tau) with Q = 0.00177, w = 0.87 (Fig. 5a, chaotic in
#   the chapter); the periodic case is Q = 0.0017, w = 1.2 (command line:
#   `whirl sweep ... --param harmonic_loads[0].freq=1.2:1.2:1`).
# * initial state: x(0) = y(0) = 1e-8 (`--offset 1:x:1e-8,1:y:1e-8`), at rest,
#   z = 0.
#
# KNOWN DIFFICULTY (validation/seed000/README.md): read this way the centre is
# linearly unstable.  At the centre the film adds the damping pi C = 0.628 and
# the cross-coupled stiffness pi C / 2 = 0.314 (K omega pi / 4); with the
# direct stiffness k = eta gamma_m = 0.05 the forward root of
# lambda^2 + pi C lambda + k - i pi C / 2 = 0 is +0.1140 + 0.3669 i (zeta
# -0.2967, what `whirl modal` gives); stable only for k > (pi C/2)^2/(pi C)^2
# = 1/4 (with alpha_m = 0), the half-frequency whirl limit.  The journal whirls out to the
# wall: the film element's eps_max event (0.95) ends the run, exit code 3.
# The bounded reading used for the chaos maps is
# models/seed000_mhd_rotor_squeeze.yaml.
whirl: 1
title: "Seed 000 rotor in an MHD bearing, eq. 28, Fig. 5 parameters (dimensionless, direct reading)"
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 1.0}
bearings:
  - {node: 1, kzz: 1.0}   # axial only: keeps z from being a rigid-body mode
journal_bearings:
  - {node: 1, model: long, diameter: 4.0, length: 1.0, clearance: 1.0,
     viscosity: 4.1666666666666667e-3, eps_max: 0.95}
magnetic_controls:
  - {node: 1, kp: 500, kd: 0.0, eta: 1e-4, kz: 5.5e-5, beta: 15, sigma: 0.25, n: 1}
harmonic_loads:
  - {node: 1, fy: 0.00177, freq: 0.87}
operating: {speed: 1.0}
