# Dimensional twin of models/seed000_mhd_rotor.yaml (seed 000, eq. 28, Fig. 5
# parameters, direct reading): the same equations in SI units for a chosen
# physical journal.  tests/cli/seed000_mhd.sh integrates both and checks
# x(t) = c X(tau), t = tau / omega.
#
# Chosen: m = 1 kg, clearance c = 100 um, spin omega = 300 rad/s.
# Scales: length c = 1e-4 m, time 1/omega, force m c omega^2 = 9 N,
# stiffness m omega^2 = 9e4 N/m, damping m omega = 300 N s/m.
#   film: the chapter's C = 0.2 needs K = 12 mu R^3 L / c^2 = 2 C m c omega
#         = 0.012 N s; D = 20 mm, L = 10 mm: 12 mu (0.01)^3 (0.01) / 1e-8
#         = 12 mu, so mu = 1e-3 Pa s (a water-lubricated bearing);
#         C = 6 mu R L (R/c)^2 / (m c omega) = 6e-3 * 0.01 * 0.01 * 1e4 / 0.03
#         = 0.2 in the chapter's definition as well.
#   PD:   kp = gamma_m m omega^2 = 500 * 9e4 = 4.5e7 N/m, kd = alpha_m m omega = 0.
#   Bouc-Wen (z a force, z = 9 N * z^): kz = kz^ m omega^2 = 5.5e-5 * 9e4
#         = 4.95 N/m; beta = beta^ / (c (m c omega^2)^(n-1)) = 15 / 1e-4
#         = 1.5e5 1/m, sigma = 0.25 / 1e-4 = 2500 1/m (n = 1).
#   load: Q m c omega^2 = 0.00177 * 9 = 0.01593 N at 0.87 omega = 261 rad/s.
#   axial spring 1 * 9e4 N/m (keeps z from being a rigid-body mode).
whirl: 1
title: "Seed 000 rotor in an MHD bearing, eq. 28, Fig. 5 (SI twin: 1 kg, c = 100 um, 300 rad/s)"
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 1.0}
bearings:
  - {node: 1, kzz: 9.0e4}
journal_bearings:
  - {node: 1, model: long, diameter: 0.02, length: 0.01, clearance: 1.0e-4,
     viscosity: 1.0e-3, eps_max: 0.95}
magnetic_controls:
  - {node: 1, kp: 4.5e7, kd: 0.0, eta: 1e-4, kz: 4.95, beta: 1.5e5, sigma: 2500, n: 1}
harmonic_loads:
  - {node: 1, fy: 0.01593, freq: 261.0}
operating: {speed: 300.0}
