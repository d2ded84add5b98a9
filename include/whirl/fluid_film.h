/* whirl: plain journal bearing oil-film forces (issue 5), docs/fluid-film.md.
 *
 * Model.  A rigid, aligned journal of radius R spins at ω inside a bearing of
 * length L and radial clearance c filled with an isoviscous lubricant
 * (viscosity μ).  The journal centre sits at d = (X, Y) relative to the
 * bearing centre, moving at v = (Ẋ, Ẏ); the bearing (housing, sleeve) does
 * not spin.  The Reynolds equation
 *
 *     (1/R²) ∂/∂θ (h³/(12μ) ∂p/∂θ) + ∂/∂z (h³/(12μ) ∂p/∂z) = (ω/2) ∂h/∂θ + ∂h/∂t
 *
 * with h = c (1 - ε cos θ) gives the film pressure p [Pa]; its resultant is
 * the force on the journal.
 *
 * Conventions (fixed for every model and function below).
 *   - Global frame x, y (the rotor's lateral axes), spin about +z: ω > 0
 *     turns the journal surface from +x towards +y.
 *   - Eccentricity e = |d| = ε c, attitude φ = atan2(Y, X).  The rotating
 *     frame has e_r = (cos φ, sin φ) along the eccentricity (towards the
 *     minimum film) and e_t = (-sin φ, cos φ), at +90° in the spin sense.
 *   - θ is measured from e_r in the spin sense: minimum film at θ = 0,
 *     maximum at θ = π.
 *   - Forces are the forces ON THE JOURNAL [N] (the housing receives the
 *     opposite): f_r along e_r (negative = pushes the journal back towards
 *     the centre), f_t along e_t.  Cartesian: f = f_r e_r + f_t e_t, i.e.
 *         f_x = f_r cos φ - f_t sin φ,   f_y = f_r sin φ + f_t cos φ.
 *   - Linearised coefficients are K_ij = -∂f_i/∂d_j [N/m] and
 *     C_ij = -∂f_i/∂v_j [N s/m] (positive direct terms restore and damp),
 *     as the nonlinear-element interface adds them (include/whirl/nonlinear.h).
 *
 * Models (GSL-style rows of a type table):
 *   whirl_film_short   Ocvirk short bearing (L/D ≲ 0.25): axial pressure
 *                      flow only, closed form.
 *   whirl_film_long    Sommerfeld long bearing (L/D ≳ 4): circumferential
 *                      flow only, closed form.
 *   whirl_film_finite  the 2-D Reynolds equation over θ and z by finite
 *                      differences (any L/D), with the squeeze and whirl
 *                      terms; slow (a sparse solve per evaluation, see
 *                      docs/fluid-film.md for timings).
 *   whirl_film_seed002_printed
 *                      the long-bearing Cartesian forces exactly as printed
 *                      in seed 002 (its eqs. 15, 16 and 19: an extra π, the
 *                      wedge term's sign and the whirl sign inside it
 *                      reversed, no square root in the arctangent, the
 *                      attitude from the ABSOLUTE journal position).  A
 *                      labelled variant for reproducing that paper, never
 *                      the default; pi_film only.  Its force depends on the
 *                      journal's absolute position as well as the relative
 *                      one (whirl_film_force_xy_abs).
 *
 * Film regions (cavitation), whirl_film_cavitation:
 *   pi_film            the classical fixed half film: short and finite
 *                      models integrate the full-film pressure over θ in
 *                      [-π, 0] (the converging half for ω - 2φ' > 0); the
 *                      long model cuts its wedge field to [-π, 0] and its
 *                      squeeze field to [-π/2, π/2] (Gümbel), each with
 *                      p = 0 at its ends.  This is what the closed forms in
 *                      the literature assume; the force is linear in
 *                      (ω - 2φ', ε').  For a journal spinning the other way
 *                      (ω < 0) the wedge half is [0, π] (the mirror image).
 *                      Whirl faster than half the spin (ω - 2φ' < 0 for
 *                      ω > 0) makes the fixed-half wedge pressure negative:
 *                      the classical forms' known artefact, kept as is.
 *   positive_pressure  the same full-film fields summed, negative
 *                      pressures discarded (integrate max(p, 0)).  Agrees
 *                      with pi_film without squeeze motion (ε' = 0,
 *                      ω - 2φ' > 0) and differs by tens of per cent with it.
 *   reynolds           finite model only: Swift-Stieber / Christopherson
 *                      complementarity (p >= 0 and the Reynolds equation
 *                      where p > 0), the condition of the Raimondi & Boyd
 *                      design tables.
 *
 * Near ε -> 1 the forces diverge.  Nothing is clamped: the nonlinear element
 * raises an event when ε passes eps_max, and every evaluation at ε >= 1
 * returns WHIRL_EINVAL ("contact"). */
#ifndef WHIRL_FLUID_FILM_H
#define WHIRL_FLUID_FILM_H

#include <stddef.h>

#include "whirl/error.h"
#include "whirl/nonlinear.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default event threshold on the eccentricity ratio. */
#define WHIRL_FILM_DEFAULT_EPS_MAX 0.95
/* Default relative force accuracy the finite model's grid is chosen for. */
#define WHIRL_FILM_DEFAULT_TOL 1e-3

/* A film model (row of the type table; opaque). */
typedef struct whirl_film_model whirl_film_model;

extern const whirl_film_model *const whirl_film_short;
extern const whirl_film_model *const whirl_film_long;
extern const whirl_film_model *const whirl_film_finite;
extern const whirl_film_model *const whirl_film_seed002_printed;
/* All models, NULL-terminated: {short, long, finite, seed002_printed, NULL}. */
extern const whirl_film_model *const whirl_film_models[];

/* "short", "long", "finite" or "seed002_printed".  Never NULL. */
const char *whirl_film_model_name(const whirl_film_model *model);
/* Look a model up by name; WHIRL_EINVAL (listing the names) if unknown. */
whirl_status whirl_film_model_find(const char *name, const whirl_film_model **model,
                                   whirl_error *err);

typedef enum whirl_film_cavitation {
  WHIRL_FILM_PI_FILM = 0,
  WHIRL_FILM_POSITIVE_PRESSURE = 1,
  WHIRL_FILM_REYNOLDS = 2
} whirl_film_cavitation;

/* "pi_film", "positive_pressure", "reynolds". */
const char *whirl_film_cavitation_name(whirl_film_cavitation cav);
whirl_status whirl_film_cavitation_find(const char *name, whirl_film_cavitation *cav,
                                        whirl_error *err);

/* A plain journal bearing. */
typedef struct whirl_film_bearing {
  const whirl_film_model *model;     /* NULL = whirl_film_short */
  double R;                          /* journal radius [m] */
  double L;                          /* bearing length [m] */
  double c;                          /* radial clearance [m] */
  double mu;                         /* dynamic viscosity [Pa s] */
  whirl_film_cavitation cavitation;  /* film region (default pi_film) */
  double eps_max;                    /* event threshold on ε, 0 < eps_max < 1; 0 = default 0.95 */
  /* finite model only */
  int n_theta;          /* circumferential intervals over 2π (even, >= 8); 0 = from tol */
  int n_axial;          /* axial intervals over the half length L/2 (even, >= 2); 0 = from tol */
  double tol;           /* relative force accuracy for the grid choice; 0 = default 1e-3 */
  int feed_at_max_film; /* 1: p = 0 on the line of maximum film (θ = π), the 360° boundary
                           condition of Raimondi & Boyd's tables (an axial groove there) */
} whirl_film_bearing;

/* Check a bearing (positive finite R, L, c, μ; eps_max; model and cavitation
 * supported together; finite grid given or 0).  WHIRL_EINVAL /
 * WHIRL_EUNSUPPORTED (reynolds with a closed-form model) with a message. */
whirl_status whirl_film_bearing_check(const whirl_film_bearing *b, whirl_error *err);

/* Finite model: smallest grid (doubling n_theta and n_axial from 24 x 4)
 * whose Richardson estimate of the static force error at eccentricity ratio
 * eps is below tol (relative to |f|), for b's L/D and film region.  The force
 * error grows with ε, so call it at the largest ε of interest (eps_max).
 * On input, *n_theta or *n_axial > 0 fixes that direction.  WHIRL_ENOCONV
 * when n_theta would exceed 4096 or n_axial 512, WHIRL_ELIMIT when a grid
 * needs more than 240 MB of band storage. */
whirl_status whirl_film_finite_grid(const whirl_film_bearing *b, double eps, double tol,
                                    int *n_theta, int *n_axial, whirl_error *err);

/* Copy of *b with defaults filled in (eps_max, tol) and, for the finite model
 * with a zero grid, the grid from whirl_film_finite_grid at eps_max. */
whirl_status whirl_film_bearing_prepare(const whirl_film_bearing *b, whirl_film_bearing *out,
                                        whirl_error *err);

/* ---- forces in the rotating frame ------------------------------------- */

typedef struct whirl_film_polar_state {
  double eps;     /* eccentricity ratio e / c [-], 0 <= eps < 1 */
  double eps_dot; /* dε/dt [1/s] */
  double phi_dot; /* attitude rate dφ/dt [rad/s] */
  double omega;   /* journal spin speed [rad/s] */
} whirl_film_polar_state;

typedef struct whirl_film_polar_force {
  double fr, ft;  /* force on the journal along e_r, e_t [N] */
  /* ∂f/∂(ε, ε', φ') at fixed others [N, N s, N s/rad]; with want_jac only */
  double dfr[3], dft[3];
} whirl_film_polar_force;

/* Force on the journal in the rotating frame.  want_jac: also the partial
 * derivatives (analytic for the closed forms with pi_film and the short
 * model, otherwise central differences, docs/fluid-film.md).  The finite
 * model needs a grid (whirl_film_bearing_prepare). */
whirl_status whirl_film_force_polar(const whirl_film_bearing *b, const whirl_film_polar_state *s,
                                    int want_jac, whirl_film_polar_force *out, whirl_error *err);

/* ---- Cartesian forces -------------------------------------------------- */

/* Force on the journal f [N] at journal-minus-bearing position d [m] and
 * velocity v [m/s], spin omega [rad/s].  dfdd, dfdv (NULL when not needed):
 * ∂f_i/∂d_j and ∂f_i/∂v_j, row-major 2 x 2 ([2 i + j]) [N/m, N s/m]. */
whirl_status whirl_film_force_xy(const whirl_film_bearing *b, const double d[2],
                                 const double v[2], double omega, double f[2], double dfdd[4],
                                 double dfdv[4], whirl_error *err);

/* The same when the model may also depend on the journal's absolute position
 * a [m] (seed002_printed projects with its attitude atan2(a_y, a_x)); dfda
 * (NULL when not needed) = ∂f_i/∂a_j at fixed d, row-major [N/m], zero for
 * every consistent model.  a = NULL means a = d (bearing at the origin);
 * whirl_film_force_xy is that case.  At a = 0 the printed variant takes the
 * attitude 0 and dfda = 0 (its formula is undefined there). */
whirl_status whirl_film_force_xy_abs(const whirl_film_bearing *b, const double d[2], const double v[2],
                                     double omega, const double a[2], double f[2], double dfdd[4],
                                     double dfdv[4], double dfda[4], whirl_error *err);

/* ---- static operating point and linearised coefficients -------------- */

typedef struct whirl_film_equilibrium {
  double eps;        /* eccentricity ratio [-] */
  double attitude;   /* ψ: angle from the load direction to the eccentricity, spin sense [rad] */
  double d[2];       /* journal position relative to the bearing [m] */
  double sommerfeld; /* S = (R/c)² μ N / P, N = |ω|/2π [rev/s], P = W/(2RL) [Pa] */
  int iterations;    /* root-finder iterations */
} whirl_film_equilibrium;

/* Where the journal settles under a constant load of magnitude W [N] acting
 * on it along the direction load_angle [rad] (from +x; -π/2 = along -y):
 * solves |f(ε)| = W (safeguarded Newton on ln|f| with a bisection bracket;
 * |f| grows monotonically from 0 to ∞ with ε), then φ = load_angle + ψ,
 * ψ = atan2(f_t, -f_r).  WHIRL_EINVAL for W <= 0 or omega = 0 (no static
 * film force); WHIRL_ENOCONV if the load needs ε > 1 - 1e-9. */
whirl_status whirl_film_static_equilibrium(const whirl_film_bearing *b, double W, double load_angle,
                                           double omega, whirl_film_equilibrium *eq,
                                           whirl_error *err);

/* Linearised stiffness and damping at position d (velocity 0), global x, y. */
typedef struct whirl_film_coefficients {
  double kxx, kxy, kyx, kyy; /* K_ij = -∂f_i/∂d_j [N/m] */
  double cxx, cxy, cyx, cyy; /* C_ij = -∂f_i/∂v_j [N s/m] */
} whirl_film_coefficients;

whirl_status whirl_film_linearize(const whirl_film_bearing *b, const double d[2], double omega,
                                  whirl_film_coefficients *k, whirl_error *err);

/* ---- the nonlinear element --------------------------------------------- */

/* The oil film as a nonlinear element (include/whirl/nonlinear.h): element
 * DOFs x, y of the journal node (and of the bearing node when it has two),
 * force on the journal from the relative position and velocity, spin from
 * whirl_nl_point.phid, the opposite force on the bearing node; no internal
 * states; margin = (eps_max - ε) c [m], "film rupture / contact".  The
 * seed002_printed model also sees the journal node's own displacement as its
 * absolute position (to ground with base motion: relative to the moving
 * ground). */
extern const whirl_nl_type whirl_film_nl_type;

/* Fill *e with a film element between FE node `node` (journal) and `to`
 * (bearing node, or WHIRL_GROUND).  The bearing is prepared
 * (whirl_film_bearing_prepare) and owned by the element. */
whirl_status whirl_film_element_init(const whirl_film_bearing *b, size_t node, long to,
                                     whirl_nl_element *e, whirl_error *err);

#ifdef __cplusplus
}
#endif
#endif
