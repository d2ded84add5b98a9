# Linear damped oscillator under harmonic base motion, for the sweep tests
# (tests/cli/sweep.sh): unit mass on k = 1 N/m with c = 0.1 N s/m
# (ζ = 0.05, ω_n = 1 rad/s) to a ground moving as u_y = A sin(0.8 t).
# Closed-form steady state Y = A (k + i c ν) / (k - m ν² + i c ν): at
# ν = 0.8, |Y| / A = 2.7235 (transmissibility; Rao, Mechanical Vibrations,
# §3.6.2).  Dimensionless numbers keep the runs short.
whirl: 1
title: "Base-excited linear oscillator (sweep tests)"
nodes:
  - {id: 1, z: 0.0}
masses:
  - {node: 1, m: 1.0}
bearings:
  - {node: 1, kxx: 1.0, kyy: 1.0, cxx: 0.1, cyy: 0.1, kzz: 4.0}
base_motion: {y: 1.0e-4, freq: 0.8}
