/* whirl: the long-bearing film forces exactly as printed in seed 002
 * (fluid_film.h, docs/fluid-film.md §seed002_printed).  A labelled variant
 * for reproducing that paper, never a default: its printed equations are
 * inconsistent with its own polar forces (eq. 13) and with the Reynolds
 * equation (../shared/reference/seed-002-journal-sleeves.md).
 *
 * The paper's Cartesian forces, with Y, Z the journal-minus-sleeve position,
 * e = √(Y² + Z²), Δ the clearance (our c), are
 *   (15) F_α = 6πμR³L [ω e² + 2(Ẏ Z - Y Ż)] / ((2Δ² + e²) e √(Δ² - e²))
 *   (16) F_β = -12πμR³L { (Y Ẏ + Z Ż) / (Δ² (Δ² - e²))
 *                         - [ω e² - 2(Ẏ Z - Y Ż)] / ((2Δ² + e²)(Δ² - e²))
 *                         + 2 (Y Ẏ + Z Ż) / (e √((Δ² - e²)³)) arctan((Δ + e)/(Δ - e)) }
 *   (18) F_y = F_β cos α - F_α sin α,  F_z = F_β sin α + F_α cos α
 *   (19) cos α = y/√(y² + z²), sin α = z/√(y² + z²)   (ABSOLUTE journal position)
 * With Y Ẏ + Z Ż = c² ε u, Ẏ Z - Y Ż = -c² ε w (film_impl.h: u = ε', w = ε φ')
 * and K = 12 μ R³ L / c² [N s] this is, in the frame of the relative position,
 *   F_α = (π K / 2) (ε ω - 2 w) / ((2 + ε²) √(1 - ε²))          (= the long model's f_t)
 *   F_β = -π K [ ε u / (1 - ε²) - ε (ε ω + 2 w) / ((2 + ε²)(1 - ε²))
 *                + 2 u arctan((1 + ε)/(1 - ε)) / (1 - ε²)^{3/2} ]
 * against the consistent f_r = -K [ ε u/(1-ε²) + ε (ε ω - 2 w)/((2+ε²)(1-ε²))
 *                + 2 u arctan √((1+ε)/(1-ε)) / (1-ε²)^{3/2} ] of eq. 13:
 * an extra factor π, the wedge term's sign reversed, the whirl sign inside it
 * reversed, no square root in the arctangent.  Eq. 19 (the projection with
 * the absolute attitude) is the row's attitude_absolute flag, applied by the
 * Cartesian front end (film_element.c).  Taken literally for either spin
 * direction; analytic derivatives; π-film only (the printed formula's
 * region). */
#include "physics/film_impl.h"

#include <math.h>

static whirl_status printed_eval(const whirl_film_bearing *b, const whirl_film_kin *k, unsigned want,
                                 unsigned *done, whirl_film_pf *out, whirl_error *err) {
  (void)err;
  (void)want;
  const double K = 12.0 * b->mu * b->R * b->R * b->R * b->L / (b->c * b->c); /* [N s] */
  const double PI = WHIRL_FILM_PI;
  const double eps = k->eps, e2 = eps * eps, u = k->u, w = k->w, om = k->omega;
  const double s2 = 1.0 - e2, s = sqrt(s2), s3 = s2 * s, q = (2.0 + e2) * s2;
  const double A = atan((1.0 + eps) / (1.0 - eps)); /* printed: no square root */
  const double n2 = eps * (eps * om + 2.0 * w);      /* printed whirl sign */
  const double T1 = eps * u / s2, T2 = n2 / q, T3 = 2.0 * u * A / s3;
  *out = (whirl_film_pf){0};
  out->fr = -PI * K * (T1 - T2 + T3); /* printed: extra π, wedge term subtracted */
  const double m = eps * om - 2.0 * w, D = (2.0 + e2) * s;
  out->ft = 0.5 * PI * K * m / D;
  /* derivatives: dA/dε = 1/(1 + ε²) */
  const double dq = -2.0 * eps - 4.0 * eps * e2, dn2 = 2.0 * eps * om + 2.0 * w;
  const double dT1 = u * (1.0 + e2) / (s2 * s2);
  const double dT2 = (dn2 * q - n2 * dq) / (q * q);
  const double dT3 = 2.0 * u * (1.0 / ((1.0 + e2) * s3) + 3.0 * eps * A / (s3 * s2));
  out->dfr[0] = -PI * K * (dT1 - dT2 + dT3);
  out->dfr[1] = -PI * K * (eps / s2 + 2.0 * A / s3);
  out->dfr[2] = PI * K * 2.0 * eps / q;
  const double dD = -3.0 * eps * e2 / s;
  out->dft[0] = 0.5 * PI * K * (om / D - m * dD / (D * D));
  out->dft[1] = 0.0;
  out->dft[2] = -PI * K / D;
  *done = WHIRL_FILM_D_ALL;
  return WHIRL_OK;
}

const whirl_film_model whirl_film_seed002_printed_type = {"seed002_printed", 1u << WHIRL_FILM_PI_FILM,
                                                          printed_eval, 1};
