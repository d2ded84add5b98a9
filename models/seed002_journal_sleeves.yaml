# Seed 002 (Przybyłowicz, Starczewski & Korczak-Komorowski): a rigid rotor on
# two long journal bearings whose sleeves are elastically mounted in the
# housing, the housing shaken vertically, z_b = A sin(ν t).  Corrected model:
# `model: long` (Sommerfeld long bearing, Gümbel π-film; the paper's polar
# eq. 13 with the reference note's corrections, derived Cartesian form,
# docs/fluid-film.md).  The paper's printed Cartesian forces are the labelled
# variant models/seed002_printed.yaml.  Validation: validation/seed002/.
#
# Coordinate mapping (paper -> whirl).  The paper's rotor axis x is whirl's z
# (spin about +z); its horizontal y is whirl's x; its vertical z is whirl's y.
# (x, y, z)_whirl = (y, z, x)_paper is a cyclic permutation, so both frames are
# right-handed and the spin sense is the same.  Gravity [0, -9.81, 0] and the
# base motion `y` are the paper's vertical.  The paper's D_i = sqrt(y_i² + z_i²)
# is whirl's sqrt(x² + y²) of journal node i (absolute, from the housing axis
# at rest): `whirl sweep --probe 1:r`.
#
# Given by the paper: l = a + b = 1 m, R = 0.1 m (diameter 0.2 m),
# L = 0.1 m, Δ = 1e-5 m (δ = Δ/R = 1e-4), μ = 0.319 Pa s, ω = ν = 360 rad/s,
# k_i = 1e10 (this file), 1e8, 1e6 N/m; a = 0.5 l (this file), 0.4 l, 0.2 l.
#
# Chosen here (not in the paper):
# * Rotor: a solid steel cylinder of radius R and length l (ρ = 7850 kg/m³):
#   m = ρ π R² l = 246.615 kg, I1 = m R²/2 = 1.23308 kg m² (polar, whirl Jp),
#   I2 = m (3 R² + l²)/12 = 21.1678 kg m² (transverse about the centre of
#   gravity, whirl Jt).  Its centre of gravity is mid-span (node 3, z = 0.5 m).
#   (The paper's eq. 2 puts the centre of gravity at the load point a; with a
#   uniform cylinder it cannot be there, so here the asymmetry is the load's.)
# * Q = 2419.29 N = m g downwards at z = a (node 4): an external transverse
#   load as large as the weight (belt or gear load), so that a changes the
#   bearing loads W_1 = m g/2 + Q b/l, W_2 = m g/2 + Q a/l (a = 0.5 l:
#   2419.29 N each; a = 0.2 l: 3145.08 and 1693.51 N).  Gravity is on as well.
# * Sleeve: a steel ring, bore R, outer radius 0.12 m, length L:
#   m_i = ρ π (0.12² − R²) L = 10.8511 kg, Jt = m_i ((0.12² + R²)/4 + L²/12)
#   = 0.075234 kg m², Jp = m_i (0.12² + R²)/2 = 0.132383 kg m².  The sleeve
#   does not spin; whirl gives every Jp a gyroscopic term, which here only
#   couples the sleeve's own tilts, decoupled from the lateral motion (the film
#   acts on x, y only) and not excited, so it changes nothing that is sampled.
# * Mounting damping: a viscoelastic ring with loss factor η = 0.1 at the
#   excitation frequency, c_i = η k_i / ν: 2.7778e6 N s/m for k = 1e10
#   (2.7778e4 for 1e8, 277.78 for 1e6).  The paper finds damping of minor
#   importance; validation/seed002/README.md shows the effect of η.
# * Supports of the DOFs the paper does not have (so that no DOF is a free
#   rigid-body mode; all are decoupled from the lateral motion): the rotor's
#   axial and torsional DOFs kzz = 1e8 N/m, ktor = 1e5 N m/rad at node 3; the
#   sleeves' axial kzz = 1e8 N/m and tilt ktt = 1e6 N m/rad, ktor = 1e6.
#
# Scale (checked in tests/cli/seed002_model.sh against the long-bearing
# closed form): the film force scale is 12 μ R L ω / δ² = 12 μ R³ L ω / Δ²
# = 1.378e9 N (the reference note's 1.4e8 N is a factor 10 off; its
# ε ≈ 1e-6 matches 1.378e9 N), so a bearing load of 2419 N sits at
# ε = 2.24e-6: the film is a near-rigid, heavily damped link.
whirl: 1
title: "Seed 002: rigid rotor, long journal bearings in elastically mounted sleeves (corrected)"
gravity: [0, -9.81, 0]

nodes:
  - {id: 1, z: 0.0}     # journal 1 (left bearing)
  - {id: 2, z: 1.0}     # journal 2 (right bearing), z = l
  - {id: 3, z: 0.5}     # centre of gravity (rigid-body master)
  - {id: 4, z: 0.5}     # load point, z = a   @a
  - {id: 11, z: 0.0}    # sleeve 1
  - {id: 12, z: 1.0}    # sleeve 2

masses:
  - {node: 3, m: 246.615, Jt: 21.1678, Jp: 1.23308}
  - {node: 11, m: 10.8511, Jt: 0.075234, Jp: 0.132383}
  - {node: 12, m: 10.8511, Jt: 0.075234, Jp: 0.132383}

rigid_links:
  - {master: 3, slaves: [1, 2, 4]}

bearings:
  # sleeve mountings to the (moving) housing: k_i, c_i = 0.1 k_i / 360   @k
  - {node: 11, kxx: 1.0e10, kyy: 1.0e10, cxx: 2.7778e6, cyy: 2.7778e6, kzz: 1.0e8, ktt: 1.0e6, ktor: 1.0e6}
  - {node: 12, kxx: 1.0e10, kyy: 1.0e10, cxx: 2.7778e6, cyy: 2.7778e6, kzz: 1.0e8, ktt: 1.0e6, ktor: 1.0e6}
  # the rotor's axial and torsional DOFs (not in the paper)
  - {node: 3, kzz: 1.0e8, ktor: 1.0e5}

journal_bearings:
  - {node: 1, to: 11, model: long, diameter: 0.2, length: 0.1, clearance: 1.0e-5, viscosity: 0.319}
  - {node: 2, to: 12, model: long, diameter: 0.2, length: 0.1, clearance: 1.0e-5, viscosity: 0.319}

loads:
  - {node: 4, fy: -2419.29}   # Q = m g at z = a

base_motion: {y: 5.0e-4, freq: 360}   # A (swept 0 .. 8e-4 m), ν = 360 rad/s

operating: {speed: 360}               # ω = 360 rad/s
