/* whirl: the fluid-film front end (include/whirl/fluid_film.h): model table,
 * checks, derivative completion by central differences, the polar -> Cartesian
 * transformation, static equilibrium, linearised coefficients, the
 * nonlinear-element row, and the film integrals shared by the closed forms.
 *
 * Polar -> Cartesian (docs/fluid-film.md §frames).  With d = (X, Y) the
 * journal position relative to the bearing and v its velocity,
 *     ε = |d|/c,  e_r = d/|d|,  e_t = ẑ × e_r,
 *     u = ε' = v·e_r / c,  w = ε φ' = v·e_t / c,
 *     f = f_r e_r + f_t e_t.
 * Differentiating, with Q = [e_r e_t] and de_r/dφ = e_t, de_t/dφ = -e_r,
 * du/dφ = w, dw/dφ = -u, dε/dd = e_r/c, dφ/dd = e_t/(c ε):
 *     ∂f/∂v = Q [f_r,u  f_r,w; f_t,u  f_t,w] Q^T / c
 *     ∂f/∂d = Q [f_r,ε  g_r/ε; f_t,ε  g_t/ε] Q^T / c,
 *     g_r = -f_t + f_r,u w - f_r,w u,   g_t = f_r + f_t,u w - f_t,w u,
 * (g = ∂f/∂φ in the rotating frame).  Rotation invariance makes g = O(ε)
 * at the centre, so g/ε has a finite limit; below ε = 1e-7 (1e-5 when the
 * model's derivatives are differenced) g/ε is taken at that ε along the same
 * direction (the force and every other derivative at the true position). */
#include "physics/film_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Central-difference step relative to the variable's scale (docs: truncation
 * ~(1e-5)² times the relative third derivative, rounding ~1e-16/1e-5). */
#define FILM_FD_REL 1e-5
/* Below this ε the position Jacobian is evaluated at this ε: g/ε (see the
 * top) loses the digits g cancels, 1e-16 with analytic derivatives and
 * ~1e-10 with differenced ones, against an O(ε) error of the shifted point;
 * balanced at 1e-7 and 1e-5. */
#define WHIRL_FILM_EPS_TINY 1e-7
#define WHIRL_FILM_EPS_TINY_FD 1e-5

/* ---- model table ------------------------------------------------------- */

const whirl_film_model *const whirl_film_short = &whirl_film_short_type;
const whirl_film_model *const whirl_film_long = &whirl_film_long_type;
const whirl_film_model *const whirl_film_finite = &whirl_film_finite_type;
const whirl_film_model *const whirl_film_seed002_printed = &whirl_film_seed002_printed_type;
const whirl_film_model *const whirl_film_models[] = {&whirl_film_short_type, &whirl_film_long_type,
                                                     &whirl_film_finite_type, &whirl_film_seed002_printed_type,
                                                     NULL};

static const whirl_film_model *model_of(const whirl_film_bearing *b) {
  return b->model ? b->model : &whirl_film_short_type;
}

const char *whirl_film_model_name(const whirl_film_model *model) {
  return model ? model->name : whirl_film_short_type.name;
}

whirl_status whirl_film_model_find(const char *name, const whirl_film_model **model,
                                   whirl_error *err) {
  for (size_t i = 0; whirl_film_models[i]; i++)
    if (name && strcmp(name, whirl_film_models[i]->name) == 0) {
      *model = whirl_film_models[i];
      return WHIRL_OK;
    }
  return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                         "unknown film model '%s' (expected short, long, finite or seed002_printed)",
                         name ? name : "(null)");
}

static const char *const cav_names[] = {"pi_film", "positive_pressure", "reynolds"};

const char *whirl_film_cavitation_name(whirl_film_cavitation cav) {
  return (unsigned)cav < 3 ? cav_names[cav] : "unknown";
}

whirl_status whirl_film_cavitation_find(const char *name, whirl_film_cavitation *cav,
                                        whirl_error *err) {
  for (int i = 0; i < 3; i++)
    if (name && strcmp(name, cav_names[i]) == 0) {
      *cav = (whirl_film_cavitation)i;
      return WHIRL_OK;
    }
  return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                         "unknown film region '%s' (expected pi_film, positive_pressure or reynolds)",
                         name ? name : "(null)");
}

/* ---- checks ------------------------------------------------------------ */

static int positive(double x) { return isfinite(x) && x > 0; }

whirl_status whirl_film_bearing_check(const whirl_film_bearing *b, whirl_error *err) {
  if (!b) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "fluid film: no bearing given");
  const whirl_film_model *m = model_of(b);
  if (!positive(b->R) || !positive(b->L) || !positive(b->c) || !positive(b->mu))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film: R, L, c and mu must be positive and finite "
                           "(R = %g m, L = %g m, c = %g m, mu = %g Pa s)",
                           b->R, b->L, b->c, b->mu);
  if (!(b->c < b->R))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film: clearance c = %g m must be smaller than R = %g m", b->c, b->R);
  if ((unsigned)b->cavitation > WHIRL_FILM_REYNOLDS)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "fluid film: unknown film region %d",
                           (int)b->cavitation);
  if (!(m->cavitations & (1u << b->cavitation)))
    return whirl_error_set(err, WHIRL_EUNSUPPORTED, NULL, 0, 0,
                           "fluid film: the %s model has no '%s' film region (use the finite model)",
                           m->name, whirl_film_cavitation_name(b->cavitation));
  if (!(b->eps_max == 0.0 || (b->eps_max > 0 && b->eps_max < 1)))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film: eps_max = %g must lie in (0, 1)", b->eps_max);
  if (m != &whirl_film_finite_type) {
    if (b->feed_at_max_film)
      return whirl_error_set(err, WHIRL_EUNSUPPORTED, NULL, 0, 0,
                             "fluid film: feed_at_max_film needs the finite model");
    return WHIRL_OK;
  }
  if (b->n_theta < 0 || (b->n_theta > 0 && (b->n_theta < 8 || b->n_theta % 2 || b->n_theta > 4096)))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film: n_theta = %d must be 0 or even in [8, 4096]", b->n_theta);
  if (b->n_axial < 0 || (b->n_axial > 0 && (b->n_axial < 2 || b->n_axial % 2 || b->n_axial > 512)))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film: n_axial = %d must be 0 or even in [2, 512]", b->n_axial);
  if (!(b->tol == 0.0 || (b->tol >= 1e-8 && b->tol <= 0.5)))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film: tol = %g must be 0 or in [1e-8, 0.5]", b->tol);
  if (b->feed_at_max_film != 0 && b->feed_at_max_film != 1)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "fluid film: feed_at_max_film must be 0 or 1");
  return WHIRL_OK;
}

/* Checked and ready to evaluate (the finite model needs its grid). */
static whirl_status ready(const whirl_film_bearing *b, whirl_error *err) {
  whirl_status s = whirl_film_bearing_check(b, err);
  if (s) return s;
  if (model_of(b) == &whirl_film_finite_type && (b->n_theta == 0 || b->n_axial == 0))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film: the finite model needs a grid (n_theta, n_axial); "
                           "see whirl_film_bearing_prepare");
  return WHIRL_OK;
}

whirl_status whirl_film_bearing_prepare(const whirl_film_bearing *b, whirl_film_bearing *out,
                                        whirl_error *err) {
  whirl_status s = whirl_film_bearing_check(b, err);
  if (s) return s;
  whirl_film_bearing r = *b;
  r.model = model_of(b);
  if (r.eps_max == 0.0) r.eps_max = WHIRL_FILM_DEFAULT_EPS_MAX;
  if (r.tol == 0.0) r.tol = WHIRL_FILM_DEFAULT_TOL;
  if (r.model == &whirl_film_finite_type && (r.n_theta == 0 || r.n_axial == 0)) {
    int nt = r.n_theta, nz = r.n_axial;
    if ((s = whirl_film_finite_grid(&r, r.eps_max, r.tol, &nt, &nz, err))) return s;
    r.n_theta = nt;
    r.n_axial = nz;
  }
  *out = r;
  return WHIRL_OK;
}

/* ---- shared numerics ----------------------------------------------------- */

/* ψ(θ) of the substitution cos θ = (cos ψ + ε)/(1 + ε cos ψ), continued
 * monotonically over all θ (ψ(θ + 2π) = ψ(θ) + 2π, ψ(0) = 0, ψ(±π) = ±π). */
static double film_psi(double eps, double th) {
  const double twopi = 2.0 * WHIRL_FILM_PI;
  double k = nearbyint(th / twopi), tr = th - twopi * k;
  if (tr > WHIRL_FILM_PI) {
    tr -= twopi;
    k += 1.0;
  } else if (tr < -WHIRL_FILM_PI) {
    tr += twopi;
    k -= 1.0;
  }
  return atan2(sqrt(1.0 - eps * eps) * sin(tr), cos(tr) - eps) + twopi * k;
}

/* Antiderivatives in ψ of the film integrands times s^n (s = √(1-ε²)); see
 * whirl_film_integrals.  Order: Js, Jc, Jss, Jsc, Jcc, Kssc, Kscc, Kccc. */
#define FILM_N_PRIM 8
static void film_prim(double e, double psi, double *P) {
  const double sp = sin(psi), cp = cos(psi), s2 = 2.0 * sp * cp, sp3 = sp * sp * sp;
  P[0] = -cp + 0.5 * e * sp * sp;                                   /* ∫ sin ψ (1 + e cos ψ) */
  P[1] = (1.0 + e * e) * sp + e * (0.5 * psi + 0.25 * s2) + e * psi; /* ∫ (cos ψ + e)(1 + e cos ψ) */
  P[2] = 0.5 * psi - 0.25 * s2;                                     /* ∫ sin² ψ */
  P[3] = 0.5 * sp * sp - e * cp;                                    /* ∫ sin ψ (cos ψ + e) */
  P[4] = 0.5 * psi + 0.25 * s2 + 2.0 * e * sp + e * e * psi;        /* ∫ (cos ψ + e)² */
  P[5] = sp3 / 3.0 + e * (0.5 * psi - 0.25 * s2);                   /* ∫ sin² ψ (cos ψ + e) */
  const double ce = cp + e;
  P[6] = -ce * ce * ce / 3.0; /* ∫ sin ψ (cos ψ + e)² */
  P[7] = sp - sp3 / 3.0 + 3.0 * e * (0.5 * psi + 0.25 * s2) + 3.0 * e * e * sp + e * e * e * psi;
}

void whirl_film_integrals(double eps, double th1, double th2, int with_k, whirl_film_ints *J) {
  /* With dθ = s dψ/(1 + ε cos ψ), h̄ = s²/(1 + ε cos ψ), sin θ = s sin ψ/(1 + ε cos ψ):
   * ∫ g/h̄³ dθ = s^-5 ∫ g (1 + ε cos ψ)² dψ, ∫ g/h̄⁴ dθ = s^-7 ∫ g (1 + ε cos ψ)³ dψ. */
  const double s2 = 1.0 - eps * eps, s = sqrt(s2);
  const double s3 = s2 * s, s4 = s2 * s2, s5 = s4 * s, s6 = s4 * s2, s7 = s6 * s;
  double P1[FILM_N_PRIM], P2[FILM_N_PRIM], d[FILM_N_PRIM];
  film_prim(eps, film_psi(eps, th1), P1);
  film_prim(eps, film_psi(eps, th2), P2);
  for (int i = 0; i < FILM_N_PRIM; i++) d[i] = P2[i] - P1[i];
  J->Js = d[0] / s4;
  J->Jc = d[1] / s5;
  J->Jss = d[2] / s3;
  J->Jsc = d[3] / s4;
  J->Jcc = d[4] / s5;
  if (with_k) {
    J->Kssc = d[5] / s5;
    J->Kscc = d[6] / s6;
    J->Kccc = d[7] / s7;
  } else {
    J->Kssc = J->Kscc = J->Kccc = 0.0;
  }
}

int whirl_film_negative_half(double alpha, double beta, double *th1, double *th2) {
  if (alpha == 0.0 && beta == 0.0) return 0;
  double th0 = atan2(beta, alpha);
  *th1 = th0 - WHIRL_FILM_PI;
  *th2 = th0;
  return 1;
}

/* ---- evaluation with derivative completion ------------------------------ */

/* Force and the `want` derivative columns: the model's own, the rest by
 * central differences of the model with steps FILM_FD_REL (1 - |ε|) in ε and
 * FILM_FD_REL V in u, w, V = |u| + |w| + |ω| (|ε| + 1e-3)/2 (the size of
 * (a, u), on which the force depends; V = 1 s^-1 at rest). */
static whirl_status film_eval_fd(const whirl_film_bearing *b, const whirl_film_kin *k, unsigned want,
                                 whirl_film_pf *out, unsigned *differenced, whirl_error *err) {
  const whirl_film_model *m = model_of(b);
  unsigned done = 0;
  whirl_status s = m->eval(b, k, want, &done, out, err);
  if (s) return s;
  unsigned miss = want & ~done;
  if (differenced) *differenced = miss;
  if (!miss) return WHIRL_OK;
  double V = fabs(k->u) + fabs(k->w) + 0.5 * fabs(k->omega) * (fabs(k->eps) + 1e-3);
  if (!(V > 0)) V = 1.0;
  for (int col = 0; col < 3; col++) {
    if (!(miss & (1u << col))) continue;
    double h = col == 0 ? FILM_FD_REL * (1.0 - fabs(k->eps)) : FILM_FD_REL * V;
    whirl_film_kin kp = *k, km = *k;
    double *vp = col == 0 ? &kp.eps : col == 1 ? &kp.u : &kp.w;
    double *vm = col == 0 ? &km.eps : col == 1 ? &km.u : &km.w;
    *vp += h;
    *vm -= h;
    whirl_film_pf fp, fm;
    unsigned dummy;
    if ((s = m->eval(b, &kp, 0, &dummy, &fp, err)) || (s = m->eval(b, &km, 0, &dummy, &fm, err)))
      return s;
    out->dfr[col] = (fp.fr - fm.fr) / (2.0 * h);
    out->dft[col] = (fp.ft - fm.ft) / (2.0 * h);
  }
  return WHIRL_OK;
}

static whirl_status film_eval(const whirl_film_bearing *b, const whirl_film_kin *k, unsigned want,
                              whirl_film_pf *out, whirl_error *err) {
  return film_eval_fd(b, k, want, out, NULL, err);
}

static whirl_status contact(double eps, whirl_error *err) {
  return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                         "fluid film: journal at eccentricity ratio %.6g >= 1 (contact with the bearing)",
                         eps);
}

whirl_status whirl_film_force_polar(const whirl_film_bearing *b, const whirl_film_polar_state *st,
                                    int want_jac, whirl_film_polar_force *out, whirl_error *err) {
  whirl_status s = ready(b, err);
  if (s) return s;
  if (!st || !isfinite(st->eps) || !isfinite(st->eps_dot) || !isfinite(st->phi_dot) ||
      !isfinite(st->omega) || st->eps < 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film: state must be finite with eps >= 0");
  if (!(st->eps < 1)) return contact(st->eps, err);
  whirl_film_kin k = {st->eps, st->eps_dot, st->eps * st->phi_dot, st->omega};
  whirl_film_pf pf;
  if ((s = film_eval(b, &k, want_jac ? WHIRL_FILM_D_ALL : 0, &pf, err))) return s;
  *out = (whirl_film_polar_force){.fr = pf.fr, .ft = pf.ft};
  if (want_jac) { /* (ε, u, w) -> (ε, ε', φ'): u = ε', w = ε φ' */
    out->dfr[0] = pf.dfr[0] + st->phi_dot * pf.dfr[2];
    out->dft[0] = pf.dft[0] + st->phi_dot * pf.dft[2];
    out->dfr[1] = pf.dfr[1];
    out->dft[1] = pf.dft[1];
    out->dfr[2] = st->eps * pf.dfr[2];
    out->dft[2] = st->eps * pf.dft[2];
  }
  return WHIRL_OK;
}

/* ---- Cartesian ------------------------------------------------------------ */

/* out = P M Q^T / c, row-major 2 x 2, P = [e_r e_t] at the projection angle
 * (cpa, spa), Q at the attitude (cph, sph) of the relative position (P = Q
 * for every consistent model). */
static void rotate2(double cpa, double spa, double cph, double sph, const double M[4], double c, double out[4]) {
  const double P[4] = {cpa, -spa, spa, cpa}, Q[4] = {cph, -sph, sph, cph};
  double T[4];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) T[2 * i + j] = P[2 * i] * M[j] + P[2 * i + 1] * M[2 + j];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) out[2 * i + j] = (T[2 * i] * Q[2 * j] + T[2 * i + 1] * Q[2 * j + 1]) / c;
}

/* b ready; no argument checks beyond finiteness (the hot path of the element).
 * a: the journal's absolute position, used only by a model with
 * attitude_absolute (NULL = d); dfda likewise (zeroed otherwise).
 *
 * attitude_absolute (seed 002's eq. 19): f = P p(ε, u, w) with P the frame at
 * the absolute attitude φ_a and (ε, u, w) from the relative d, v.  Then
 *     ∂f/∂v = P [p_u p_w] Q^T / c,
 *     ∂f/∂d = P [p_ε  g'/ε] Q^T / c,  g' = p_u w - p_w u
 * (only u and w turn with the relative attitude; the frame P does not), and
 *     ∂f/∂a = (∂P/∂φ_a p) (e_t(φ_a))^T / |a|,  ∂P/∂φ_a p = (-f_r s_a - f_t c_a, f_r c_a - f_t s_a). */
static whirl_status film_xy(const whirl_film_bearing *b, const double d[2], const double v[2],
                            double omega, const double *a, double f[2], double *dfdd, double *dfdv,
                            double *dfda, whirl_error *err) {
  const double c = b->c, e = hypot(d[0], d[1]), eps = e / c;
  if (!isfinite(e) || !isfinite(v[0]) || !isfinite(v[1]) || !isfinite(omega))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film: non-finite journal position, velocity or spin");
  if (!(eps < 1)) return contact(eps, err);
  double cph = 1.0, sph = 0.0;
  if (e > 0) {
    cph = d[0] / e;
    sph = d[1] / e;
  }
  whirl_film_kin k = {eps, (v[0] * cph + v[1] * sph) / c, (-v[0] * sph + v[1] * cph) / c, omega};
  const int absolute = model_of(b)->attitude_absolute;
  double cpa = cph, spa = sph, ra = 0.0; /* projection frame and |a| */
  if (dfda) memset(dfda, 0, 4 * sizeof *dfda);
  if (absolute && a) {
    if (!isfinite(a[0]) || !isfinite(a[1]))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "fluid film: non-finite absolute journal position");
    ra = hypot(a[0], a[1]);
    cpa = ra > 0 ? a[0] / ra : 1.0;
    spa = ra > 0 ? a[1] / ra : 0.0;
  }
  const int jac = dfdd || dfdv || dfda;
  whirl_film_pf pf;
  unsigned differenced = 0;
  whirl_status s = film_eval_fd(b, &k, jac ? WHIRL_FILM_D_ALL : 0, &pf, &differenced, err);
  if (s) return s;
  f[0] = pf.fr * cpa - pf.ft * spa;
  f[1] = pf.fr * spa + pf.ft * cpa;
  if (!jac) return WHIRL_OK;
  if (dfda && absolute && a && ra > 0) {
    const double fp[2] = {-pf.fr * spa - pf.ft * cpa, pf.fr * cpa - pf.ft * spa}, tp[2] = {-spa / ra, cpa / ra};
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) dfda[2 * i + j] = fp[i] * tp[j];
  }
  if (dfdv) {
    const double Mv[4] = {pf.dfr[1], pf.dfr[2], pf.dft[1], pf.dft[2]};
    rotate2(cpa, spa, cph, sph, Mv, c, dfdv);
  }
  if (dfdd) {
    /* g/ε from the point shifted to ε = tiny near the centre (top comment) */
    whirl_film_kin kj = k;
    whirl_film_pf pj = pf;
    const double tiny = differenced ? WHIRL_FILM_EPS_TINY_FD : WHIRL_FILM_EPS_TINY;
    if (eps < tiny) {
      kj.eps = tiny;
      if ((s = film_eval(b, &kj, WHIRL_FILM_D_U | WHIRL_FILM_D_W, &pj, err))) return s;
    }
    /* the frame's own turn (-f_t, f_r) only when it follows the relative attitude */
    const double turn = absolute ? 0.0 : 1.0;
    const double gr = -turn * pj.ft + pj.dfr[1] * kj.w - pj.dfr[2] * kj.u;
    const double gt = turn * pj.fr + pj.dft[1] * kj.w - pj.dft[2] * kj.u;
    const double Md[4] = {pf.dfr[0], gr / kj.eps, pf.dft[0], gt / kj.eps};
    rotate2(cpa, spa, cph, sph, Md, c, dfdd);
  }
  return WHIRL_OK;
}

whirl_status whirl_film_force_xy(const whirl_film_bearing *b, const double d[2], const double v[2],
                                 double omega, double f[2], double dfdd[4], double dfdv[4],
                                 whirl_error *err) {
  whirl_status s = ready(b, err);
  if (s) return s;
  if (!d || !v || !f) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "fluid film: NULL argument");
  return film_xy(b, d, v, omega, NULL, f, dfdd, dfdv, NULL, err);
}

whirl_status whirl_film_force_xy_abs(const whirl_film_bearing *b, const double d[2], const double v[2],
                                     double omega, const double a[2], double f[2], double dfdd[4],
                                     double dfdv[4], double dfda[4], whirl_error *err) {
  whirl_status s = ready(b, err);
  if (s) return s;
  if (!d || !v || !f) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "fluid film: NULL argument");
  return film_xy(b, d, v, omega, a ? a : d, f, dfdd, dfdv, dfda, err);
}

/* ---- static equilibrium and coefficients -------------------------------- */

/* Bracket of t = ln ε searched for the equilibrium. */
#define FILM_EQ_T_MIN (-40.0) /* ε = 4e-18 */
#define FILM_EQ_EPS_MAX (1.0 - 1e-9)
#define FILM_EQ_MAX_IT 200

whirl_status whirl_film_static_equilibrium(const whirl_film_bearing *b, double W, double load_angle,
                                           double omega, whirl_film_equilibrium *eq,
                                           whirl_error *err) {
  whirl_status s = ready(b, err);
  if (s) return s;
  if (!positive(W) || !isfinite(load_angle) || !isfinite(omega) || omega == 0.0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film equilibrium: need a load W > 0 (got %g N) and a spin "
                           "omega != 0 (got %g rad/s)",
                           W, omega);
  /* Newton on g(t) = ln|f(ε = e^t)| - ln W, safeguarded by the bracket
   * [t_lo, t_hi] it keeps (|f| grows monotonically with ε). */
  const double lnW = log(W);
  double t_lo = FILM_EQ_T_MIN, t_hi = log(FILM_EQ_EPS_MAX), t = log(0.5), g = 0.0;
  whirl_film_pf pf = {0};
  int it, conv = 0;
  for (it = 1; it <= FILM_EQ_MAX_IT; it++) {
    const double eps = exp(t);
    whirl_film_kin k = {eps, 0.0, 0.0, omega};
    if ((s = film_eval(b, &k, WHIRL_FILM_D_EPS, &pf, err))) return s;
    const double F2 = pf.fr * pf.fr + pf.ft * pf.ft;
    g = 0.5 * log(F2) - lnW;
    const double dg = eps * (pf.fr * pf.dfr[0] + pf.ft * pf.dft[0]) / F2; /* dg/dt */
    if (g > 0) t_hi = t;
    else t_lo = t;
    if (fabs(g) < 1e-13) {
      conv = 1;
      break;
    }
    double tn = t - g / dg;
    if (!(tn > t_lo && tn < t_hi)) tn = 0.5 * (t_lo + t_hi);
    if (fabs(tn - t) < 1e-15 * (1.0 + fabs(t))) {
      conv = 1;
      break;
    }
    t = tn;
  }
  const double eps = exp(t);
  if (!conv || (g < 0 && t >= log(FILM_EQ_EPS_MAX) - 1e-12))
    return whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                           "fluid film equilibrium: no eccentricity below %g carries W = %g N at "
                           "omega = %g rad/s (reached eps = %.9g)",
                           FILM_EQ_EPS_MAX, W, omega, eps);
  eq->eps = eps;
  eq->attitude = atan2(pf.ft, -pf.fr);
  const double phi = load_angle + eq->attitude;
  eq->d[0] = eps * b->c * cos(phi);
  eq->d[1] = eps * b->c * sin(phi);
  eq->sommerfeld = (b->R / b->c) * (b->R / b->c) * b->mu * fabs(omega) / (2.0 * WHIRL_FILM_PI) /
                   (W / (2.0 * b->R * b->L));
  eq->iterations = it;
  return WHIRL_OK;
}

whirl_status whirl_film_linearize(const whirl_film_bearing *b, const double d[2], double omega,
                                  whirl_film_coefficients *k, whirl_error *err) {
  whirl_status s = ready(b, err);
  if (s) return s;
  const double v[2] = {0.0, 0.0};
  double f[2], Jd[4], Jv[4];
  if ((s = film_xy(b, d, v, omega, NULL, f, Jd, Jv, NULL, err))) return s;
  *k = (whirl_film_coefficients){-Jd[0], -Jd[1], -Jd[2], -Jd[3], -Jv[0], -Jv[1], -Jv[2], -Jv[3]};
  return WHIRL_OK;
}

/* ---- the nonlinear element ----------------------------------------------- */

typedef struct film_element {
  whirl_film_bearing b; /* prepared */
  size_t n_nodes;       /* 1: journal to ground, 2: journal (DOFs 0..5) and bearing (6..11) */
} film_element;

static size_t elem_states(const void *params) {
  (void)params;
  return 0;
}

/* Journal-minus-bearing position and velocity. */
static void elem_relative(const film_element *p, const whirl_nl_point *x, double d[2], double v[2]) {
  d[0] = x->q[0];
  d[1] = x->q[1];
  v[0] = x->qd ? x->qd[0] : 0.0;
  v[1] = x->qd ? x->qd[1] : 0.0;
  if (p->n_nodes == 2) {
    d[0] -= x->q[6];
    d[1] -= x->q[7];
    if (x->qd) {
      v[0] -= x->qd[6];
      v[1] -= x->qd[7];
    }
  }
}

/* Scatter the 2 x 2 block J (row-major, ∂f_journal/∂(journal)) into the
 * nd x nd column-major element Jacobian: + on the journal-journal and
 * bearing-bearing blocks, - on the cross blocks.  Ja (NULL: none) is the
 * extra dependence on the journal's own (absolute) position: added to the
 * journal columns (with - on the bearing rows). */
static void elem_scatter(const double J[4], const double *Ja, size_t n_nodes, double *out) {
  const size_t nd = 6 * n_nodes;
  memset(out, 0, nd * nd * sizeof *out);
  for (size_t bi = 0; bi < n_nodes; bi++)
    for (size_t bj = 0; bj < n_nodes; bj++) {
      const double sign = bi == bj ? 1.0 : -1.0, rsign = bi == 0 ? 1.0 : -1.0;
      for (size_t i = 0; i < 2; i++)
        for (size_t j = 0; j < 2; j++)
          out[(6 * bj + j) * nd + 6 * bi + i] = sign * J[2 * i + j] + (Ja && bj == 0 ? rsign * Ja[2 * i + j] : 0.0);
    }
}

static whirl_status elem_force(const void *params, const whirl_nl_point *x, double *f, double *dfdq,
                               double *dfdqd, whirl_error *err) {
  const film_element *p = params;
  double d[2], v[2], F[2], Jd[4], Jv[4], Ja[4];
  elem_relative(p, x, d, v);
  const int absolute = p->b.model->attitude_absolute;
  whirl_status s = film_xy(&p->b, d, v, x->phid, x->q, F, dfdq ? Jd : NULL, dfdqd ? Jv : NULL,
                           dfdq && absolute ? Ja : NULL, err);
  if (s) return s;
  memset(f, 0, 6 * p->n_nodes * sizeof *f);
  f[0] = F[0];
  f[1] = F[1];
  if (p->n_nodes == 2) {
    f[6] = -F[0];
    f[7] = -F[1];
  }
  if (dfdq) elem_scatter(Jd, absolute ? Ja : NULL, p->n_nodes, dfdq);
  if (dfdqd) elem_scatter(Jv, NULL, p->n_nodes, dfdqd);
  return WHIRL_OK;
}

static double elem_margin(const void *params, const whirl_nl_point *x, const char **what) {
  const film_element *p = params;
  double d[2], v[2];
  elem_relative(p, x, d, v);
  if (what) *what = "oil-film rupture / journal contact: eps reached eps_max" /* fits whirl_event.what[64] */;
  return (p->b.eps_max - hypot(d[0], d[1]) / p->b.c) * p->b.c;
}

const whirl_nl_type whirl_film_nl_type = {"fluid_film", elem_states, elem_force, NULL, elem_margin, free};

whirl_status whirl_film_element_init(const whirl_film_bearing *b, size_t node, long to,
                                     whirl_nl_element *e, whirl_error *err) {
  if (!e) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "fluid film: NULL element");
  if (to != WHIRL_GROUND && (to < 0 || (size_t)to == node))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "fluid film element: bearing node %ld must differ from journal node %zu "
                           "(or be ground)",
                           to, node);
  film_element *p = malloc(sizeof *p);
  if (!p) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (fluid-film element)");
  whirl_status s = whirl_film_bearing_prepare(b, &p->b, err);
  if (s) {
    free(p);
    return s;
  }
  p->n_nodes = to == WHIRL_GROUND ? 1 : 2;
  *e = (whirl_nl_element){.type = &whirl_film_nl_type,
                          .params = p,
                          .n_nodes = p->n_nodes,
                          .node = {node, to == WHIRL_GROUND ? node : (size_t)to},
                          .dof_mask = p->n_nodes == 2 ? 0xC3u : 0x3u,
                          .pos = {0, 0}};
  return WHIRL_OK;
}
