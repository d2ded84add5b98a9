# Seed 000 linear check, forced and undamped (../shared/reference/seed-000-mhd-rotor.md):
# models/seed000_linear.yaml (gamma = 1500, alpha = 70) plus the chapter's
# vertical force F cos(Omega t + tau0) with F = 0.005, Omega = 10, tau0 = -pi/2,
# i.e. F sin(Omega t): whirl's harmonic load amp sin(freq t + phase), phase 0.
# Steady particular solution: x = X cos(Omega t), y = Y sin(Omega t) with
# X = Omega alpha F / ((gamma - Omega^2)^2 - (Omega alpha)^2) = 2.38095e-6,
# Y = (gamma - Omega^2) F / (...) = 4.7619e-6 (tests/cli/seed000_mhd.sh).
whirl: 1
title: "Seed 000 linear part, forced (F = 0.005, Omega = 10)"
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 1.0}
bearings:
  - {node: 1, kxx: 1500, kyy: 1500, cxy: -70, cyx: 70, kzz: 1500}
harmonic_loads:
  - {node: 1, fy: 0.005, freq: 10.0, phase: 0.0}
