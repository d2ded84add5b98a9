# Seed 002 AS PRINTED -- a labelled variant for reproducing the paper, not a
# physical model.  Identical to models/seed002_journal_sleeves.yaml (see its
# comments for every parameter, the coordinate mapping and the scale) except
# that both journal bearings use `model: seed002_printed`: the paper's
# Cartesian long-bearing forces exactly as printed (eqs. 15-16 with the
# projection of eq. 18 and the attitude of eq. 19 taken from the ABSOLUTE
# journal position y_i, z_i instead of the journal-minus-sleeve position),
# docs/fluid-film.md "Seed 002 as printed".  Against the consistent polar
# eq. 13 (model `long`): F_alpha (15) agrees; F_beta (16) has an extra
# factor pi, its wedge term's sign reversed (the film pushes the journal
# outwards), the whirl sign reversed inside it and arctan((1+e)/(1-e)) for
# arctan sqrt((1+e)/(1-e)); eq. 19 turns the force with the attitude of the
# absolute position, which with base motion A >> clearance swings with the
# housing, not with the film.  Validation: validation/seed002/.
whirl: 1
title: "Seed 002 AS PRINTED (eqs. 15-16, 19; known to be wrong): rigid rotor, journal bearings in elastically mounted sleeves"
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
  - {node: 1, to: 11, model: seed002_printed, diameter: 0.2, length: 0.1, clearance: 1.0e-5, viscosity: 0.319}
  - {node: 2, to: 12, model: seed002_printed, diameter: 0.2, length: 0.1, clearance: 1.0e-5, viscosity: 0.319}

loads:
  - {node: 4, fy: -2419.29}   # Q = m g at z = a

base_motion: {y: 5.0e-4, freq: 360}   # A (swept 0 .. 8e-4 m), ν = 360 rad/s

operating: {speed: 360}               # ω = 360 rad/s
