# Seed 000 (rigid rotor in a magneto-hydrodynamic bearing), eq. 28 at the
# Fig. 5 parameters, SQUEEZE-FILM READING: the bounded model the chaos maps of
# validation/seed000/ use.  Everything is as in models/seed000_mhd_rotor.yaml
# (the direct reading; read its comments for the units and the conversion of
# C to the viscosity) except one thing: the film sees no journal spin.
#
# Why: read directly, eq. 28 has an unstable centre (the film's
# cross-coupled stiffness pi C / 2 against the direct stiffness
# eta gamma_m = 0.05 < 1/4: half-frequency whirl), and the journal whirls out
# to the wall by tau ~ 77, while the chapter plots bounded motion of the size
# of the linear forced response (|y| ~ 2e-3).  Its model cannot have had the
# film's wedge term acting at that strength.  This file drops exactly that
# term: with operating speed 0, whirl's long-bearing force becomes
#   P_tau = -2 C pi eps phi' / (q sqrt(p)),
#   P_r   = -C [-4 eps^2 phi' / (p q) + squeeze(eps')]    (1 - 2 phi' -> -2 phi')
# i.e. a squeeze-film damper: at the centre the isotropic damping pi C and no
# cross-coupling, so the centre is stable for every eta gamma_m > 0 and
# the linear forced response is |Y| = Q / |k - w^2 + i pi C w|
# (2.00e-3 at Q = 0.00177, w = 0.87; the chapter's Fig. 5a: ~2e-3).
# The hysteresis, the PD control, the load and the initial state are the
# chapter's.  This is a reading, not the chapter's printed equations: it is
# labelled as such wherever its results appear.
whirl: 1
title: "Seed 000 rotor in an MHD bearing, eq. 28, Fig. 5 parameters (dimensionless, squeeze-film reading: no spin in the film)"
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
operating: {speed: 0.0}   # the film sees no spin: the reading of this file
