# Seed 000: the chapter's 1:2 internal resonance (its Fig. 3) reproduced with whirl's own
# film instead of eq. 2's fitted quadratic monomials.  Dimensionless (spin 1, c = 1, m = 1;
# mu = C / 48 gives K = 2 C, see models/seed000_mhd_rotor.yaml).
# Eq. 2 is eq. 1 expanded about the static equilibrium (x0, y0); with a static load Q0 the
# equilibrium is off-centre and the film force has quadratic terms there.
#   C = 1e-3 (viscosity 1e-3/48), Q0 = 0.0038 along -y carried by the film alone
#   (eps0 = 0.89963), PD control with its set point at the equilibrium (the chapter's
#   F = -alpha_m x' - gamma_m (x - x0)): kd = alpha_m = 1e-3, kp = gamma_m = 0.0046505073043,
#   tuned (validation/seed000/seed000_ir.c tune) so that the damped frequencies are exactly
#   1:2: omega1 = 0.0945871, omega2 = 0.1891743 (zeta 0.0050, 0.2074; `whirl modal`).
# The frequencies are ~0.1 of the spin, not the chapter's 10 and 20: a film-dominated
# stiffness (needed for the 2:1 anisotropy) is lightly damped only when it is weak.
# Forcing Fy sin(omega2 t): validation/seed000/README.md (saturation above Fy = 1.096e-4).
whirl: 1
title: "Seed 000, 1:2 internal resonance of an off-centre long-bearing journal (dimensionless)"
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 1.0}
bearings:
  - {node: 1, kzz: 1.0}   # axial only: keeps z from being a rigid-body mode
journal_bearings:
  - {node: 1, model: long, diameter: 4.0, length: 1.0, clearance: 1.0,
     viscosity: 2.0833333333333333e-05, eps_max: 0.99}
magnetic_controls:
  - {node: 1, kp: 0.0046505073043, kd: 0.001, x0: 0.54544717880457982, y0: -0.71541629966582754}
loads:
  - {node: 1, fy: -0.0038}
harmonic_loads:
  - {node: 1, fy: 1.5e-4, freq: 0.1891742564}
operating: {speed: 1.0}
