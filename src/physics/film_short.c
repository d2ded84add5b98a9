/* whirl: Ocvirk short bearing (fluid_film.h, docs/fluid-film.md §short).
 *
 * Dropping the circumferential pressure flow from the Reynolds equation
 * leaves, with G = c (a sin θ - u cos θ) [m/s], a = (ε ω - 2 w)/2 [1/s]
 * (film_impl.h),
 *
 *     ∂/∂z (h³/(12μ) ∂p/∂z) = G   =>   p = (6 μ / h³) G (z² - L²/4)
 *
 * (p = 0 at z = ±L/2), positive where G < 0.  The axial integral is
 * ∫ p dz = -μ L³ G / h³, so over a film region Ω the force on the journal,
 * -∫∫ p (cos θ, sin θ) R dθ dz, is
 *
 *     f_r = k (a J_sc - u J_cc),   f_t = k (a J_ss - u J_sc),   k = μ R L³ / c² [N s]
 *
 * with the film integrals J of film_impl.h over Ω:
 *   pi_film            Ω = [-π, 0] for both the wedge and the squeeze part
 *                      (the converging half for ω - 2φ' > 0; [0, π] when the
 *                      journal spins the other way, ω < 0, the mirror image).
 *                      Then J_sc = -2ε/(1-ε²)², J_ss = π/(2 (1-ε²)^{3/2}),
 *                      J_cc = π (1+2ε²)/(2 (1-ε²)^{5/2}) and the forces are
 *                      the classical ones (fluid-film reference note):
 *                        f_r = -k [(ω-2φ') ε²/(1-ε²)² + (π/2) ε' (1+2ε²)/(1-ε²)^{5/2}]
 *                        f_t =  k [(π/4) (ω-2φ') ε/(1-ε²)^{3/2} + 2 ε ε'/(1-ε²)²]
 *   positive_pressure  Ω = where G < 0, exactly the half [θ0 - π, θ0],
 *                      θ0 = atan2(u, a): max(p, 0) is again a half film,
 *                      turned by the squeeze motion.
 *
 * Derivatives are analytic for both: the force is linear in (a, u) on a
 * fixed Ω, and where Ω moves (positive_pressure) it moves along zeros of
 * the integrand, so the Leibniz boundary terms vanish; ∂/∂ε at fixed Ω
 * brings in ∂J_xy/∂ε = 3 K_xyc. */
#include "physics/film_impl.h"

static whirl_status short_eval(const whirl_film_bearing *b, const whirl_film_kin *k, unsigned want,
                               unsigned *done, whirl_film_pf *out, whirl_error *err) {
  (void)err;
  const double kk = b->mu * b->R * b->L * b->L * b->L / (b->c * b->c); /* [N s] */
  const double eps = k->eps, u = k->u, a = 0.5 * (eps * k->omega - 2.0 * k->w);
  /* pi_film: the half ahead of the minimum film against the spin */
  double th1 = k->omega < 0 ? 0.0 : -WHIRL_FILM_PI, th2 = th1 + WHIRL_FILM_PI;
  *out = (whirl_film_pf){0};
  *done = WHIRL_FILM_D_ALL;
  if (b->cavitation == WHIRL_FILM_POSITIVE_PRESSURE && !whirl_film_negative_half(a, u, &th1, &th2)) {
    /* No wedge and no squeeze: the film carries no pressure.  The
     * derivatives there depend on the direction of approach (the region
     * turns with it); take the pi_film limit of a pure wedge (a -> 0+). */
    th1 = -WHIRL_FILM_PI;
    th2 = 0.0;
  }
  whirl_film_ints J;
  whirl_film_integrals(eps, th1, th2, (want & WHIRL_FILM_D_EPS) != 0, &J);
  out->fr = kk * (a * J.Jsc - u * J.Jcc);
  out->ft = kk * (a * J.Jss - u * J.Jsc);
  if (want & WHIRL_FILM_D_EPS) { /* ∂a/∂ε = ω/2 */
    out->dfr[0] = kk * (0.5 * k->omega * J.Jsc + 3.0 * (a * J.Kscc - u * J.Kccc));
    out->dft[0] = kk * (0.5 * k->omega * J.Jss + 3.0 * (a * J.Kssc - u * J.Kscc));
  }
  out->dfr[1] = -kk * J.Jcc; /* ∂/∂u */
  out->dft[1] = -kk * J.Jsc;
  out->dfr[2] = -kk * J.Jsc; /* ∂/∂w = -∂/∂a */
  out->dft[2] = -kk * J.Jss;
  return WHIRL_OK;
}

const whirl_film_model whirl_film_short_type = {
    "short", (1u << WHIRL_FILM_PI_FILM) | (1u << WHIRL_FILM_POSITIVE_PRESSURE), short_eval, 0};
