/* whirl: Sommerfeld long bearing with Gümbel's π-film (fluid_film.h,
 * docs/fluid-film.md §long).
 *
 * Dropping the axial pressure flow leaves the ordinary differential equation
 *
 *     d/dθ (h̄³ dp/dθ) = P (a sin θ - u cos θ),   P = 12 μ R² / c² [Pa s]
 *
 * (h̄ = 1 - ε cos θ, a = (ε ω - 2 w)/2, film_impl.h), two independent
 * fields:
 *   wedge    h̄³ p_w' = P a (C1 - cos θ), p_w = 0 at θ = 0 and ±π (the
 *            periodic Sommerfeld field; C1 = 3ε/(2+ε²)):
 *              p_w = -P a sin θ (2 - ε cos θ) / ((2+ε²) h̄²)
 *   squeeze  h̄³ p_s' = -P u sin θ, p_s = 0 at θ = ±π/2:
 *              p_s = (P u / 2) cos θ (2 - ε cos θ) / h̄²
 * The force on the journal is f = -R L ∫ p (cos θ, sin θ) dθ, with
 * K = R L P = 12 μ R³ L / c² [N s]:
 *   pi_film            wedge over [-π, 0], squeeze over [-π/2, π/2] (each
 *                      field over its own positive half, Gümbel; for ω < 0
 *                      the wedge half is [0, π], which turns the sign of its
 *                      radial term: σ = sign(ω) below, σ = 1 for ω >= 0):
 *                        f_r = -K [σ ε² (ω-2φ')/((2+ε²)(1-ε²))
 *                                  + ε' (ε/(1-ε²) + (π/2 + asin ε)/(1-ε²)^{3/2})]
 *                        f_t = (π K / 2) ε (ω-2φ') / ((2+ε²) √(1-ε²))
 *                      (the static terms are those of the reference note;
 *                      π/2 + asin ε = 2 atan √((1+ε)/(1-ε)), the form of
 *                      seed 002).  Analytic derivatives.
 *   positive_pressure  max(p_w + p_s, 0).  p_w + p_s = (2 - ε cos θ)/h̄² ·
 *                      P (u/2 cos θ - a/(2+ε²) sin θ) is positive on exactly
 *                      one half [θ0 - π, θ0], θ0 = atan2(u/2, a/(2+ε²)); on
 *                      it (p = 0 at both ends) integration by parts gives
 *                        f_r =  R L ∫ p' sin θ,   f_t = -R L ∫ p' cos θ
 *                      with p' = P (C1 a - a cos θ - u sin θ)/h̄³, i.e. the
 *                      film integrals J.  Derivatives by central differences
 *                      (film_element.c). */
#include "physics/film_impl.h"

#include <math.h>

static whirl_status long_eval(const whirl_film_bearing *b, const whirl_film_kin *k, unsigned want,
                              unsigned *done, whirl_film_pf *out, whirl_error *err) {
  (void)err;
  (void)want;
  const double K = 12.0 * b->mu * b->R * b->R * b->R * b->L / (b->c * b->c); /* [N s] */
  const double eps = k->eps, e2 = eps * eps, u = k->u, om = k->omega;
  const double m = eps * om - 2.0 * k->w; /* 2a = ε (ω - 2φ') [1/s] */
  *out = (whirl_film_pf){0};
  if (b->cavitation == WHIRL_FILM_PI_FILM) {
    const double s2 = 1.0 - e2, s = sqrt(s2), q = (2.0 + e2) * s2, D = (2.0 + e2) * s;
    const double Phi = 0.5 * WHIRL_FILM_PI + asin(eps);
    const double Sq = eps / s2 + Phi / (s2 * s); /* squeeze factor [-] */
    const double sig = om < 0 ? -1.0 : 1.0;       /* wedge half [-π, 0] or, for ω < 0, [0, π] */
    const double n = sig * eps * m;              /* σ ε² (ω - 2φ') [1/s] */
    out->fr = -K * (n / q + u * Sq);
    out->ft = 0.5 * WHIRL_FILM_PI * K * m / D;
    const double dn = sig * (2.0 * eps * om - 2.0 * k->w), dq = -2.0 * eps - 4.0 * eps * e2;
    const double dSq = (2.0 + e2) / (s2 * s2) + 3.0 * eps * Phi / (s2 * s2 * s);
    const double dD = -3.0 * eps * e2 / s;
    out->dfr[0] = -K * ((dn * q - n * dq) / (q * q) + u * dSq);
    out->dfr[1] = -K * Sq;
    out->dfr[2] = 2.0 * sig * K * eps / q;
    out->dft[0] = 0.5 * WHIRL_FILM_PI * K * (om / D - m * dD / (D * D));
    out->dft[1] = 0.0;
    out->dft[2] = -WHIRL_FILM_PI * K / D;
    *done = WHIRL_FILM_D_ALL;
    return WHIRL_OK;
  }
  /* positive_pressure */
  *done = 0;
  const double a = 0.5 * m, C1 = 3.0 * eps / (2.0 + e2);
  double th1, th2;
  if (!whirl_film_negative_half(a / (2.0 + e2), 0.5 * u, &th1, &th2)) return WHIRL_OK; /* no film pressure */
  whirl_film_ints J;
  whirl_film_integrals(eps, th1, th2, 0, &J);
  out->fr = K * (C1 * a * J.Js - a * J.Jsc - u * J.Jss);
  out->ft = -K * (C1 * a * J.Jc - a * J.Jcc - u * J.Jsc);
  return WHIRL_OK;
}

const whirl_film_model whirl_film_long_type = {
    "long", (1u << WHIRL_FILM_PI_FILM) | (1u << WHIRL_FILM_POSITIVE_PRESSURE), long_eval, 0};
