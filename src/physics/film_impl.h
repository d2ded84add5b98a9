/* whirl: private interface of the fluid-film module (include/whirl/fluid_film.h).
 * Not installed.
 *
 * Every model evaluates the force on the journal in the rotating frame from
 * the kinematic state
 *
 *     ε  eccentricity ratio,  u = ε' [1/s],  w = ε φ' [1/s],  ω [rad/s]
 *
 * (u and w are the radial and tangential journal velocity divided by c).
 * (ε, u, w) rather than (ε, ε', φ') keeps everything regular at the bearing
 * centre, where φ is undefined but ε φ' is the tangential velocity.  Only
 * ω - 2φ' enters the wedge term, as a = (ε ω - 2 w) / 2 [1/s].
 *
 * Inside central differences a model may be called with a small negative ε
 * (the same geometry mirrored: h = c (1 - ε cos θ) stays positive); the
 * closed forms are analytic there and the finite model does not care. */
#ifndef WHIRL_PHYSICS_FILM_IMPL_H
#define WHIRL_PHYSICS_FILM_IMPL_H

#include "whirl/error.h"
#include "whirl/fluid_film.h"

#define WHIRL_FILM_PI 3.14159265358979323846

/* Kinematic state (see above). */
typedef struct whirl_film_kin {
  double eps;   /* eccentricity ratio [-], |eps| < 1 */
  double u;     /* ε' [1/s] */
  double w;     /* ε φ' [1/s] */
  double omega; /* journal spin [rad/s] */
} whirl_film_kin;

/* Force in the rotating frame and its partial derivatives. */
typedef struct whirl_film_pf {
  double fr, ft;         /* force on the journal along e_r, e_t [N] */
  double dfr[3], dft[3]; /* ∂/∂(ε, u, w) at fixed others [N, N s, N s] */
} whirl_film_pf;

/* Derivative columns (bit mask). */
#define WHIRL_FILM_D_EPS 1u
#define WHIRL_FILM_D_U 2u
#define WHIRL_FILM_D_W 4u
#define WHIRL_FILM_D_ALL 7u

/* A model's evaluation.  `want`: derivative columns the caller needs; the
 * model sets *done to the columns it computed (analytically or otherwise);
 * the front end (film_element.c) fills the others by central differences of
 * this same function.  b is checked and prepared. */
typedef whirl_status (*whirl_film_eval_fn)(const whirl_film_bearing *b, const whirl_film_kin *k,
                                           unsigned want, unsigned *done, whirl_film_pf *out,
                                           whirl_error *err);

struct whirl_film_model {
  const char *name;
  unsigned cavitations; /* bit (1 << whirl_film_cavitation) per supported film region */
  whirl_film_eval_fn eval;
  int attitude_absolute; /* 1: the Cartesian force is projected with the attitude of the journal's
                            ABSOLUTE position (seed 002's printed eq. 19) instead of the relative
                            one; 0 for every consistent model */
};

/* The rows (film_short.c, film_long.c, film_finite.c, film_seed002_printed.c). */
extern const whirl_film_model whirl_film_short_type;
extern const whirl_film_model whirl_film_long_type;
extern const whirl_film_model whirl_film_finite_type;
extern const whirl_film_model whirl_film_seed002_printed_type; /* film_seed002_printed.c */

/* ---- shared numerics (film_element.c) ---------------------------------- */

/* Film integrals over θ in [θ1, θ2] with h̄ = 1 - ε cos θ:
 *     J_s = ∫ sin/h̄³, J_c = ∫ cos/h̄³, J_ss = ∫ sin²/h̄³, J_sc = ∫ sin cos/h̄³,
 *     J_cc = ∫ cos²/h̄³, and K_xyz = ∫ x y z/h̄⁴ (x, y, z ∈ {sin, cos}),
 * so that ∂J_xy/∂ε = 3 K_xyc at fixed limits.  Exact: the substitution
 * cos θ = (cos ψ + ε)/(1 + ε cos ψ) (Sommerfeld's; Kepler's eccentric ->
 * true anomaly) makes every integrand a trigonometric polynomial in ψ. */
typedef struct whirl_film_ints {
  double Js, Jc, Jss, Jsc, Jcc; /* [-] */
  double Kssc, Kscc, Kccc;      /* [-] (with_k only) */
} whirl_film_ints;

void whirl_film_integrals(double eps, double th1, double th2, int with_k, whirl_film_ints *J);

/* The half of the circle where α sin θ - β cos θ < 0 (the positive-pressure
 * region of a field p ∝ -(α sin θ - β cos θ)): [θ0 - π, θ0] with
 * θ0 = atan2(β, α).  Returns 0 (and leaves th unset) when α = β = 0. */
int whirl_film_negative_half(double alpha, double beta, double *th1, double *th2);

#endif
