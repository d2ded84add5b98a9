/* whirl: private interface between the Campbell driver (src/solve/campbell.c:
 * modal solves per speed, refinement rounds) and the tracking pass
 * (src/post/campbell_track.c: MAC, assignment, events, result).  Not
 * installed.
 *
 * The sweep is the set of solved speeds, kept sorted.  Each point keeps its
 * modes (frequencies, damping, whirl, type) and its mode shapes over the live
 * DOFs in single precision, split into real and imaginary parts so the MAC
 * inner products vectorise; single precision bounds the MAC error by ~1e-6,
 * five orders below the tracking thresholds (0.5 .. 0.9).  The MAC matrix of
 * each interval is cached on its left point and recomputed only when the
 * right neighbour changes (a speed was inserted).
 *
 * Weighting.  Shapes are stored multiplied by sqrt(M_ii), so the plain MAC
 * of the stored vectors is the MAC in the metric diag(M):
 *     MAC(a, b) = |a^H W b|² / ((a^H W a)(b^H W b)),  W = diag(M).
 * An unweighted MAC adds metres to radians: with a translation-tilt coupling
 * a translation mode carries ~1 rad of tilt per metre of translation and
 * looks like a tilt mode (MAC 0.8 between the two branches of the veering
 * test, tests/unit/test_campbell.c, far from the veering); weighting by
 * mass [kg] and inertia [kg m²] makes every term an energy and the two
 * families separate (MAC 0.2).  For a lumped model with equal masses it is
 * the plain MAC. */
#ifndef WHIRL_SOLVE_CAMPBELL_IMPL_H
#define WHIRL_SOLVE_CAMPBELL_IMPL_H

#include <stddef.h>

#include "whirl/campbell.h"
#include "whirl/modal.h"
#include "solve/modal_impl.h"

/* |λ_i - λ_j| <= max(WHIRL_CAMPBELL_DEGENERATE_REL |λ_i|, error bound below):
 * the two modes belong to one eigenvalue (a double eigenvalue of an
 * axisymmetric rotor).  QZ returns such a pair to ~1e-14 relative on a
 * well-scaled model; genuine close pairs at a veering are separated by the
 * coupling, far above 1e-7. */
#define WHIRL_CAMPBELL_DEGENERATE_REL 1e-7

/* Error estimate of each eigenvalue: to first order a simple eigenvalue of
 * P(λ) = λ² M + λ D + K computed with residual r = P(λ) u moves by
 *     |δλ| <= ‖r‖ / |y^H P'(λ) u| ‖y‖ ... ≈ ‖r‖ / |u^H P'(λ) u|,  P'(λ) = 2λ M + D,
 * taking the left eigenvector y = u, exact for undamped gyroscopic systems
 * (P(iω)^H = P(iω) when M, K are symmetric and G skew) and close for light
 * damping (Tisseur, "Backward error and condition of polynomial eigenvalue
 * problems", Linear Algebra Appl. 309 (2000) 339-361, Thm 5).  A model with
 * a very stiff part resolves its low modes only to ~eps ω_s / |λ| relative,
 * ω_s² = ‖K‖/‖M‖: 1e-6 for the rigid-shaft rotor of
 * tests/models/campbell_rigid_veering.yaml, comparable to the forward/
 * backward split of its cylindrical mode.  Two eigenvalues closer than
 * WHIRL_CAMPBELL_CLUSTER_FACTOR times the sum of their error estimates have
 * unreliable individual eigenvectors (the eigenvector error is the
 * eigenvalue error over the gap) and are one cluster; a frequency difference
 * below that never makes a crossing. */
#define WHIRL_CAMPBELL_CLUSTER_FACTOR 10.0

/* A degenerate lateral pair is put into the circular basis (one purely
 * forward, one purely backward combination) when the backward content of
 * the forward combination, ‖B‖/‖F‖ with F = (X + iY)/2, B = (X - iY)/2 per
 * node (and likewise for the tilts), is below this (and vice versa).  For an
 * axisymmetric rotor it is the relative accuracy of the eigenvectors: ~1e-13
 * for a well-scaled model, ~1e-6 for the rigid-shaft rotor of
 * tests/models/campbell_rigid_veering.yaml.  An accidental double eigenvalue
 * of elliptical modes (axis ratio r) has ‖B‖/‖F‖ = (1 - r)/(1 + r), above
 * 1e-3 unless the orbits are circular to 0.2 %, and is left alone. */
#define WHIRL_CAMPBELL_CIRCULAR_TOL 1e-3

/* Two branches cross where f_p - f_q changes sign between values larger than
 * WHIRL_CAMPBELL_ZERO_REL times the frequency scale of the sweep (largest
 * |f| solved); a polished crossing has a point within that of zero. */
#define WHIRL_CAMPBELL_ZERO_REL 1e-9

/* Polishing of a crossing or critical speed stops when a sample has
 * |f_p - f_q| (or |f_p - n Ω/2π|) below WHIRL_CAMPBELL_CONV_REL times the
 * frequency scale: the located speed is then within that over the slope of
 * the difference, 100 times above the dense solver's eigenvalue accuracy
 * (~1e-14 relative) and at the ARPACK tolerance (1e-12). */
#define WHIRL_CAMPBELL_CONV_REL 1e-12

/* Polishing stops when the new speed would be within this fraction of the
 * bracketing interval from an existing speed. */
#define WHIRL_CAMPBELL_POLISH_REL 1e-6

/* A veering minimum is fitted (parabola through the squared gap at three
 * samples) on a stencil of at most ±WHIRL_CAMPBELL_STENCIL_REL times the
 * veering half-width h (the least distance from the minimum at which the
 * sampled gap doubles).  For two branches of slope
 * difference s and curvature difference κ the vertex is then off by at most
 * κ δ² / (2 s) with δ = 1e-2 h (the cubic term of d² = (s u + κ u²/2)² + 4c²),
 * i.e. 1e-4 of κ h² / s: below 1e-6 of the speed for the seed-size rotors of
 * the tests. */
#define WHIRL_CAMPBELL_STENCIL_REL 1e-2

/* Allocation count that is never 0 (malloc(0) may return NULL). */
static inline size_t campbell_nz(size_t n) { return n ? n : 1; }

typedef struct campbell_pt {
  double speed;          /* Ω [rad/s] */
  int depth;             /* bisection level: 0 user speed, max(neighbours) + 1 when inserted */
  int polish;            /* polishing level: 0, or max(neighbours) + 1 for a polishing solve */
  unsigned char inserted; /* 0 user speed, 1 bisection, 2 polishing */
  size_t n;              /* modes at this speed */
  whirl_mode *mode;      /* n modes, ascending by frequency (owned) */
  float *re, *im;        /* n_dof x n shapes over the live DOFs (column-major, owned) */
  double *norm2;         /* n: a^H a of each shape */
  double *err_hz;        /* n: error estimate of each frequency (see above) [Hz] */
  unsigned char *wanted; /* n: |λ| among the n_modes smallest at this speed */
  int *cluster;          /* n: first mode index of the degenerate cluster of each mode */
  double mac_speed;      /* speed of the right neighbour the cached MAC refers to; NAN none */
  size_t mac_nr;         /* columns of mac */
  double *mac;           /* n x mac_nr MAC to the right neighbour (row-major: mac[i nr + j]) */
  whirl_modal_stats stats;
  unsigned char full;    /* 1: solved by the full eigensolver, 0: by the reduced basis */
  double cert;           /* reduced solves: max over the wanted modes of |δλ| / |λ| (error
                            estimate above, before the circular-basis averaging) [-]; 0 full */
  whirl_modes *keep;     /* anchor solves: the double-precision modes until added to the basis */
  size_t n_circ;         /* degenerate pairs put into the circular basis at this point */
  whirl_status status;   /* solve result */
  whirl_error err;       /* when status != WHIRL_OK */
} campbell_pt;

typedef struct campbell_sweep {
  size_t n_dof;          /* live DOFs (shape rows) */
  size_t n_want;         /* modes wanted per speed */
  size_t n, cap;
  campbell_pt **pt;      /* n points, ascending by speed */
} campbell_sweep;

/* Tracking parameters (from whirl_campbell_opts). */
typedef struct campbell_params {
  double mac_min, mac_margin, mac_break;
  int refine_depth, polish_iter;
  const double *orders;
  size_t n_orders;
  unsigned polish_whirl;
} campbell_params;

/* Branches over the current sweep. */
typedef struct campbell_tracks {
  size_t n_pts;          /* sweep points when built */
  size_t n_br, cap_br;
  long *mode;            /* n_br x n_pts (branch-major): mode index at each point, -1 absent */
  unsigned char *ambiguous; /* n_pts - 1: interval still ambiguous after assignment */
  size_t n_ambiguous;
} campbell_tracks;

void campbell_pt_free(campbell_pt *p);

/* ---- reduced basis (src/solve/campbell_reduced.c) ----------------------- */

typedef struct campbell_rb {
  size_t n, r, cap;      /* live DOFs, basis vectors, allocated columns */
  double *V;             /* n x cap: M-orthonormal basis (first r columns) */
  double *AV;            /* 4 blocks n x cap: M V, C V, G V, K V */
  double *Ar;            /* 4 blocks cap x cap (ld cap): Vᵀ A V for M, C, G, K */
  double *packed;        /* 4 blocks r x r: the same, packed (whirl_modal_basis) */
  const double *kval, *cval, *gval, *mval; /* the system's value arrays the projections are of */
} campbell_rb;

void campbell_rb_free(campbell_rb *rb);
/* Add the real and imaginary parts of m's shapes (a full solve of sys). */
whirl_status campbell_rb_add(campbell_rb *rb, const whirl_system *sys, const whirl_modes *m);
/* whirl_modal_solve_projected on the basis; sys may be a per-speed view
 * (other value arrays: projected afresh). */
whirl_status campbell_rb_solve(const campbell_rb *rb, const whirl_system *sys, const whirl_modal_opts *mo,
                               whirl_modes **out, whirl_error *err);
void campbell_tracks_free(campbell_tracks *t);

/* Compute missing or stale interval MACs (OpenMP over intervals). */
whirl_status campbell_sweep_mac(campbell_sweep *sw, int n_threads);

/* Assign modes between neighbours and build branches. */
whirl_status campbell_track(const campbell_sweep *sw, const campbell_params *par,
                            campbell_tracks *tr);

/* New speeds for the next round: midpoints of ambiguous intervals (within
 * the depth limit) first, then polishing speeds for crossings, critical
 * speeds and veering minima.  *speeds (malloc'd, ascending, distinct and not
 * already in the sweep) with the kind of each (1 bisection, 2 polishing) and
 * the depth/polish level the new point gets. */
whirl_status campbell_suggest(const campbell_sweep *sw, const campbell_tracks *tr,
                              const campbell_params *par, double **speeds, unsigned char **kind,
                              size_t *n);

/* Fill the public result (speeds, branches, veerings, crossings). */
whirl_status campbell_result(const campbell_sweep *sw, const campbell_tracks *tr,
                             const campbell_params *par, whirl_campbell *c);

/* MAC between mode i of point a and mode j of point b. */
double campbell_mac(const campbell_sweep *sw, const campbell_pt *a, size_t i, const campbell_pt *b,
                    size_t j);

/* Optimal assignment maximising Σ w[i][row_to_col[i]] for an n x n weight
 * matrix (row-major); O(n³) (Kuhn-Munkres with potentials and shortest
 * augmenting paths; Jonker & Volgenant, Computing 38 (1987) 325-340). */
whirl_status campbell_hungarian(size_t n, const double *w, long *row_to_col);

#endif
