/* Closed-form oil-film forces (short: Ocvirk; long: Sommerfeld with Gümbel's
 * π-film) against independent results:
 *   - numerical integration of each model's own pressure field, built here
 *     from the Reynolds equation without the product's algebra: the short
 *     bearing's axial parabola p(θ, z) integrated by Gauss-Legendre in z and
 *     adaptive Gauss-Kronrod in θ; the long bearing's 1-D Reynolds equation
 *     solved by nested quadrature (p = ∫ p', constants from the boundary
 *     conditions) and then integrated.  ε in [0.05, 0.95], ε' and φ'
 *     non-zero (including ω - 2φ' < 0).  Agreement ~1e-10 expected
 *     (../shared/reference/fluid-film.md, "checked while preparing these
 *     notes");
 *   - max(p, 0) instead of the fixed π-film: must agree for ε' = 0 (same
 *     note); the differences with squeeze are printed, not asserted;
 *   - static load capacity and attitude of the short bearing: W = μ ω R L³ ε
 *     √(16ε² + π²(1-ε²)) / (4c²(1-ε²)²), tan ψ = π √(1-ε²)/(4ε) (same note)
 *     and the classical short-bearing Sommerfeld number
 *     S (L/D)² = (1-ε²)² / (π ε √(π²(1-ε²) + 16ε²)) (Ocvirk's short-bearing
 *     theory, e.g. Hamrock, Fundamentals of Fluid Film Lubrication, 1994;
 *     it also follows from W with S = (R/c)² μ N / P); the long
 *     bearing's static forces of the same note;
 *   - the static equilibrium solver inverting those load formulas. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "whirl/fluid_film.h"

#define PI 3.14159265358979323846

/* ---- independent quadrature (adaptive Gauss-Kronrod 7/15) -------------- */

typedef double (*fn1)(double x, void *ctx);

static const double xgk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                              0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                              0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                              0.207784955007898467600689403773245, 0.0};
static const double wgk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                              0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                              0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                              0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                             0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

static double gk15(fn1 f, void *ctx, double a, double b, double *err, double *rabs) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(c, ctx);
  double rk = wgk[7] * fc, rg = wg[3] * fc, ra = wgk[7] * fabs(fc);
  for (int k = 0; k < 7; k++) {
    const double f1 = f(c - h * xgk[k], ctx), f2 = f(c + h * xgk[k], ctx);
    rk += wgk[k] * (f1 + f2);
    ra += wgk[k] * (fabs(f1) + fabs(f2));
    if (k & 1) rg += wg[k / 2] * (f1 + f2);
  }
  *err = fabs(h * (rk - rg));
  *rabs = fabs(h) * ra;
  return h * rk;
}

/* Adaptive bisection until the Kronrod-Gauss difference is below tol (split
 * in proportion) or at the rounding level of the interval (QUADPACK's
 * roundoff test, 50 eps of ∫|f|). */
static double quad(fn1 f, void *ctx, double a, double b, double tol, int depth) {
  double e, ra, r = gk15(f, ctx, a, b, &e, &ra);
  if (e <= tol || e <= 50 * 2.2e-16 * ra || depth >= 40) return r;
  const double m = 0.5 * (a + b);
  return quad(f, ctx, a, m, 0.5 * tol, depth + 1) + quad(f, ctx, m, b, 0.5 * tol, depth + 1);
}

/* ∫ f over [a, b] split at the sign changes of g (the edges of max(p, 0),
 * where the Gauss-Kronrod error estimate is unreliable): located by
 * sampling g at 4096 points and bisecting each sign change to rounding. */
static double quad_split(fn1 f, void *fctx, fn1 g, void *gctx, double a, double b, double tol) {
  enum { NS = 256 };
  double br[64];
  int nb = 0;
  br[nb++] = a;
  double x0 = a, g0 = g(a, gctx);
  for (int k = 1; k <= NS && nb < 62; k++) {
    const double x1 = a + (b - a) * k / NS, g1 = g(x1, gctx);
    if ((g0 < 0) != (g1 < 0)) {
      double lo = x0, hi = x1, glo = g0;
      for (int it = 0; it < 100 && hi - lo > 1e-15 * (1 + fabs(lo)); it++) {
        const double m = 0.5 * (lo + hi), gm = g(m, gctx);
        if ((gm < 0) == (glo < 0)) {
          lo = m;
          glo = gm;
        } else {
          hi = m;
        }
      }
      br[nb++] = 0.5 * (lo + hi);
    }
    x0 = x1;
    g0 = g1;
  }
  br[nb++] = b;
  double r = 0.0;
  for (int k = 0; k + 1 < nb; k++) r += quad(f, fctx, br[k], br[k + 1], tol / (nb - 1), 0);
  return r;
}

/* ---- bearing data ---------------------------------------------------------- */

typedef struct state {
  double eps, eps_dot, phi_dot, omega;
} state;

static const double R = 0.05, C = 5e-5, MU = 0.02, OMEGA = 300.0;
static const double L_SHORT = 0.02, L_LONG = 0.4;

static whirl_film_bearing bearing(const whirl_film_model *m, double L, whirl_film_cavitation cav) {
  return (whirl_film_bearing){.model = m, .R = R, .L = L, .c = C, .mu = MU, .cavitation = cav};
}

static void product_force(const whirl_film_bearing *b, const state *s, double *fr, double *ft) {
  whirl_film_polar_state ps = {s->eps, s->eps_dot, s->phi_dot, s->omega};
  whirl_film_polar_force f;
  whirl_error err;
  assert_int_equal(whirl_film_force_polar(b, &ps, 0, &f, &err), WHIRL_OK);
  *fr = f.fr;
  *ft = f.ft;
}

/* Test states: ε over [0.05, 0.95], (ε'/ω, φ'/ω) with squeeze and whirl,
 * one with ω - 2φ' < 0, and the static case last. */
static const double EPS[] = {0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95};
static const double MOTION[][2] = {{0.2, 0.15}, {-0.1, -0.3}, {0.05, 0.6}, {0.0, 0.0}};
#define N_EPS (sizeof EPS / sizeof EPS[0])
#define N_MOTION (sizeof MOTION / sizeof MOTION[0])

/* ---- short bearing: p(θ, z) = (6 μ / h³) G(θ) (z² - L²/4) -------------- */

typedef struct short_ctx {
  state s;
  double L;
  int positive; /* 1: max(p, 0) */
  int comp;     /* 0: radial (cos θ), 1: tangential (sin θ) */
} short_ctx;

/* G = (ω/2) ∂h/∂θ + ∂h/∂t at fixed θ, h = c - e cos θ (θ from the
 * eccentricity), so ∂h/∂θ = e sin θ, ∂h/∂t = -e' cos θ - e φ' sin θ. */
static double short_G(const state *s, double th) {
  const double e = s->eps * C, ed = s->eps_dot * C;
  return 0.5 * s->omega * e * sin(th) - ed * cos(th) - e * s->phi_dot * sin(th);
}

static double short_integrand(double th, void *vctx) {
  const short_ctx *x = vctx;
  const double h = C - x->s.eps * C * cos(th), G = short_G(&x->s, th);
  /* 3-point Gauss-Legendre over z in [-L/2, L/2] (exact for the parabola) */
  static const double gx[3] = {-0.774596669241483377035853079956, 0.0, 0.774596669241483377035853079956};
  static const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double pz = 0.0;
  for (int k = 0; k < 3; k++) {
    const double z = 0.5 * x->L * gx[k];
    double p = 6.0 * MU / (h * h * h) * G * (z * z - 0.25 * x->L * x->L);
    if (x->positive) p = fmax(p, 0.0);
    pz += 0.5 * x->L * gw[k] * p;
  }
  return -R * pz * (x->comp ? sin(th) : cos(th)); /* force ON the journal: -p n dA */
}

/* The sign of p is that of -G. */
static double short_sign(double th, void *vctx) { return -short_G(&((short_ctx *)vctx)->s, th); }

static void short_reference(const state *s, int positive, double *fr, double *ft) {
  short_ctx x = {*s, L_SHORT, positive, 0};
  /* pi_film: the fixed half [-π, 0]; max(p, 0): the whole circle */
  const double a = -PI, b = positive ? PI : 0.0;
  /* force scale for the absolute tolerance */
  const double scale = MU * R * pow(L_SHORT, 3) / (C * C) * OMEGA / pow(1 - s->eps * s->eps, 2.5);
  *fr = quad_split(short_integrand, &x, short_sign, &x, a, b, 1e-14 * scale);
  x.comp = 1;
  *ft = quad_split(short_integrand, &x, short_sign, &x, a, b, 1e-14 * scale);
}

/* ---- long bearing: h³ p' = 12 μ R² (Gint(θ) + C), Gint' = G ------------- */

/* 16-point Gauss-Legendre on [-1, 1] (nodes ±x, weights w). */
static const double gl16x[8] = {0.0950125098376374401853193354250, 0.281603550779258913230460501460,
                                0.458016777657227386342419442984, 0.617876244402643748446671764049,
                                0.755404408355003033895101194847, 0.865631202387831743880467897712,
                                0.944575023073232576077988415535, 0.989400934991649932596154173450};
static const double gl16w[8] = {0.189450610455068496285396723208, 0.182603415044923588866763667969,
                                0.169156519395002538189312079030, 0.149595988816576732081501730547,
                                0.124628971255533872052476282192, 0.0951585116824927848099251076022,
                                0.0622535239386478928628438369944, 0.0271524594117540948517805724560};

#define LONG_PANELS 512

typedef struct long_field {
  state s;
  int squeeze;                 /* 0: wedge + whirl field, 1: squeeze field */
  double th0, span;            /* p(th0) = 0, tabulated over [th0, th0 + span] */
  double Cconst;               /* integration constant [m/s] */
  double pb[LONG_PANELS + 1];  /* p at the panel ends [Pa] */
} long_field;

/* Antiderivatives of the wedge + whirl and the squeeze parts of G (short_G):
 * d/dθ [(ω/2)(c - e cos θ) + e φ' cos θ] = (ω/2) e sin θ - e φ' sin θ,
 * d/dθ [-e' sin θ] = -e' cos θ. */
static double long_Gint(const long_field *f, double th) {
  const double e = f->s.eps * C, ed = f->s.eps_dot * C;
  if (f->squeeze) return -ed * sin(th);
  return 0.5 * f->s.omega * (C - e * cos(th)) + e * f->s.phi_dot * cos(th);
}

static double long_h3(const long_field *f, double th) {
  const double h = C - f->s.eps * C * cos(th);
  return h * h * h;
}

/* ∫ g over [a, b] by 16-point Gauss-Legendre, g = (Gint + C0)/h³ (with_g) or 1/h³ */
static double long_gl(const long_field *f, double a, double b, int with_g, double C0) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  double r = 0.0;
  for (int k = 0; k < 8; k++)
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const double th = c + sgn * h * gl16x[k];
      r += gl16w[k] * (with_g ? long_Gint(f, th) + C0 : 1.0) / long_h3(f, th);
    }
  return h * r;
}

/* Field with p(ta) = p(ta + span) = 0 (span = 2π: periodic). */
static void long_field_init(long_field *f, const state *s, int squeeze, double ta, double span) {
  f->s = *s;
  f->squeeze = squeeze;
  f->th0 = ta;
  f->span = span;
  const double d = span / LONG_PANELS;
  double Ig = 0.0, I1 = 0.0;
  for (int k = 0; k < LONG_PANELS; k++) {
    Ig += long_gl(f, ta + k * d, ta + (k + 1) * d, 1, 0.0);
    I1 += long_gl(f, ta + k * d, ta + (k + 1) * d, 0, 0.0);
  }
  f->Cconst = -Ig / I1;
  f->pb[0] = 0.0;
  for (int k = 0; k < LONG_PANELS; k++)
    f->pb[k + 1] = f->pb[k] + 12.0 * MU * R * R * long_gl(f, ta + k * d, ta + (k + 1) * d, 1, f->Cconst);
}

static double long_p(const long_field *f, double th) {
  if (f->span > 6.0) th = f->th0 + fmod(fmod(th - f->th0, 2 * PI) + 2 * PI, 2 * PI); /* periodic */
  const double d = f->span / LONG_PANELS;
  int k = (int)floor((th - f->th0) / d);
  if (k < 0) k = 0;
  if (k >= LONG_PANELS) k = LONG_PANELS - 1;
  const double t0 = f->th0 + k * d;
  return f->pb[k] + 12.0 * MU * R * R * long_gl(f, t0, th, 1, f->Cconst);
}

typedef struct long_ctx {
  long_field w, s;           /* wedge, squeeze */
  int positive, comp, which; /* which: 0 wedge only, 1 squeeze only, 2 sum */
} long_ctx;

static double long_integrand(double th, void *vx) {
  const long_ctx *x = vx;
  double p = 0.0;
  if (x->which != 1) p += long_p(&x->w, th);
  if (x->which != 0) p += long_p(&x->s, th);
  if (x->positive) p = fmax(p, 0.0);
  return -R * L_LONG * p * (x->comp ? sin(th) : cos(th));
}

static double long_ptotal(double th, void *vx) {
  const long_ctx *x = vx;
  return long_p(&x->w, th) + long_p(&x->s, th);
}

static void long_reference(const state *s, int positive, double *fr, double *ft) {
  static long_ctx x; /* large tables */
  x.positive = positive;
  const double scale = 12.0 * MU * pow(R, 3) * L_LONG / (C * C) * OMEGA / pow(1 - s->eps, 1.5);
  const double tol = 1e-14 * scale;
  if (!positive) {
    /* π-film: each field on its own half with p = 0 at both ends */
    long_field_init(&x.w, s, 0, -PI, PI);
    long_field_init(&x.s, s, 1, -0.5 * PI, PI);
    double f[2][2];
    for (int comp = 0; comp < 2; comp++) {
      x.comp = comp;
      x.which = 0;
      f[comp][0] = quad(long_integrand, &x, -PI, 0.0, tol, 0);
      x.which = 1;
      f[comp][1] = quad(long_integrand, &x, -0.5 * PI, 0.5 * PI, tol, 0);
    }
    *fr = f[0][0] + f[0][1];
    *ft = f[1][0] + f[1][1];
    return;
  }
  /* max(p, 0) of the periodic Sommerfeld wedge field (p = 0 at θ = 0) plus
   * the squeeze field (p = 0 at -π/2, periodic), over the whole circle */
  long_field_init(&x.w, s, 0, 0.0, 2 * PI);
  long_field_init(&x.s, s, 1, -0.5 * PI, 2 * PI);
  x.which = 2;
  x.comp = 0;
  *fr = quad_split(long_integrand, &x, long_ptotal, &x, -PI, PI, tol);
  x.comp = 1;
  *ft = quad_split(long_integrand, &x, long_ptotal, &x, -PI, PI, tol);
}

/* ---- tests ------------------------------------------------------------------ */

typedef void (*ref_fn)(const state *s, int positive, double *fr, double *ft);

static void check_against_quadrature(const whirl_film_model *m, double L, ref_fn ref, const char *name) {
  double worst[2] = {0, 0};
  printf("%s bearing: |product - quadrature| / |f|; pi_film vs max(p,0) difference\n", name);
  printf("   eps   eps'/w  phi'/w   err pi_film  err max(p,0)  |f_pos - f_pi|/|f_pi|\n");
  for (size_t i = 0; i < N_EPS; i++)
    for (size_t j = 0; j < N_MOTION; j++) {
      const state s = {EPS[i], MOTION[j][0] * OMEGA, MOTION[j][1] * OMEGA, OMEGA};
      double fr[2], ft[2], rr[2], rt[2];
      for (int pos = 0; pos < 2; pos++) {
        whirl_film_bearing b = bearing(m, L, pos ? WHIRL_FILM_POSITIVE_PRESSURE : WHIRL_FILM_PI_FILM);
        product_force(&b, &s, &fr[pos], &ft[pos]);
        ref(&s, pos, &rr[pos], &rt[pos]);
      }
      double e[2];
      for (int pos = 0; pos < 2; pos++) {
        e[pos] = hypot(fr[pos] - rr[pos], ft[pos] - rt[pos]) / hypot(rr[pos], rt[pos]);
        worst[pos] = fmax(worst[pos], e[pos]);
        assert_true(e[pos] < 1e-10);
      }
      const double diff = hypot(fr[1] - fr[0], ft[1] - ft[0]) / hypot(fr[0], ft[0]);
      printf("  %.2f  %6.2f  %6.2f   %10.2e   %10.2e     %8.4f\n", EPS[i], MOTION[j][0], MOTION[j][1],
             e[0], e[1], diff);
      /* the film regions coincide without squeeze (ω - 2φ' > 0 here) */
      if (MOTION[j][0] == 0.0) assert_true(diff < 1e-12);
    }
  printf("  worst: pi_film %.2e, max(p,0) %.2e\n", worst[0], worst[1]);
}

static void test_short_vs_quadrature(void **st) {
  (void)st;
  check_against_quadrature(whirl_film_short, L_SHORT, short_reference, "short");
}

static void test_long_vs_quadrature(void **st) {
  (void)st;
  check_against_quadrature(whirl_film_long, L_LONG, long_reference, "long");
}

/* The reference note's closed forms, written out independently. */
static void test_closed_forms_of_the_note(void **st) {
  (void)st;
  whirl_film_bearing bs = bearing(whirl_film_short, L_SHORT, WHIRL_FILM_PI_FILM);
  whirl_film_bearing bl = bearing(whirl_film_long, L_LONG, WHIRL_FILM_PI_FILM);
  for (size_t i = 0; i < N_EPS; i++)
    for (size_t j = 0; j < N_MOTION; j++) {
      const double e = EPS[i], ed = MOTION[j][0] * OMEGA, pd = MOTION[j][1] * OMEGA, w = OMEGA - 2 * pd;
      const state s = {e, ed, pd, OMEGA};
      const double s2 = 1 - e * e, k = MU * R * pow(L_SHORT, 3) / (C * C);
      const double fr = -k * (w * e * e / (s2 * s2) + 0.5 * PI * ed * (1 + 2 * e * e) / pow(s2, 2.5));
      const double ft = k * (0.25 * PI * w * e / pow(s2, 1.5) + 2 * e * ed / (s2 * s2));
      double pr, pt;
      product_force(&bs, &s, &pr, &pt);
      assert_true(hypot(pr - fr, pt - ft) <= 1e-12 * hypot(fr, ft));
      if (ed == 0.0) { /* long: the note gives the static case */
        const double K = 12 * MU * pow(R, 3) * L_LONG / (C * C);
        const double lr = -K * w * e * e / ((2 + e * e) * s2), lt = 0.5 * PI * K * w * e / ((2 + e * e) * sqrt(s2));
        product_force(&bl, &s, &pr, &pt);
        assert_true(hypot(pr - lr, pt - lt) <= 1e-12 * hypot(lr, lt));
      }
    }
}

/* Seed 002's Cartesian long-bearing forces, derived here from its polar
 * eq. 13 (corrected as ../shared/reference/seed-002-journal-sleeves.md says;
 * the printed eq. 16 has an extra π, the wedge sign and the whirl sign
 * reversed, no square root in the arctangent) in the paper's variables Y, Z,
 * Ẏ, Ż, Δ, against quadrature of the long-bearing π-film pressure.  The
 * printed variant itself is tested in test_film_seed002.c. */
static void test_seed002_cartesian_vs_quadrature(void **st) {
  (void)st;
  const double phis[3] = {0.3, 2.0, -1.2};
  for (size_t i = 0; i < N_EPS; i += 2)
    for (size_t j = 0; j < N_MOTION; j++) {
      const double phi = phis[(i + j) % 3], e = EPS[i] * C, D2 = C * C, e2 = e * e;
      const double ed = MOTION[j][0] * OMEGA * C, pd = MOTION[j][1] * OMEGA; /* ė [m/s], φ' [rad/s] */
      const double Y = e * cos(phi), Z = e * sin(phi);
      const double Yd = ed * cos(phi) - e * pd * sin(phi), Zd = ed * sin(phi) + e * pd * cos(phi);
      const double rad = Y * Yd + Z * Zd, wh = Yd * Z - Y * Zd;
      const double Fa = 6 * PI * MU * pow(R, 3) * L_LONG * (OMEGA * e2 + 2 * wh) / ((2 * D2 + e2) * e * sqrt(D2 - e2));
      const double Fb = -12 * MU * pow(R, 3) * L_LONG *
                        (rad / (D2 * (D2 - e2)) + (OMEGA * e2 + 2 * wh) / ((2 * D2 + e2) * (D2 - e2)) +
                         2 * rad / (e * pow(D2 - e2, 1.5)) * atan(sqrt((C + e) / (C - e))));
      const state s = {EPS[i], MOTION[j][0] * OMEGA, pd, OMEGA};
      double rr, rt;
      long_reference(&s, 0, &rr, &rt);
      assert_true(hypot(Fb - rr, Fa - rt) <= 1e-10 * hypot(rr, rt));
      /* and the product's Cartesian force there */
      whirl_film_bearing b = bearing(whirl_film_long, L_LONG, WHIRL_FILM_PI_FILM);
      const double d[2] = {Y, Z}, v[2] = {Yd, Zd};
      double f[2];
      whirl_error err;
      assert_int_equal(whirl_film_force_xy(&b, d, v, OMEGA, f, NULL, NULL, &err), WHIRL_OK);
      const double fy = Fb * cos(phi) - Fa * sin(phi), fz = Fb * sin(phi) + Fa * cos(phi);
      assert_true(hypot(f[0] - fy, f[1] - fz) <= 1e-12 * hypot(fy, fz));
    }
}

static void test_short_static_load_and_equilibrium(void **st) {
  (void)st;
  whirl_film_bearing b = bearing(whirl_film_short, L_SHORT, WHIRL_FILM_PI_FILM);
  whirl_error err;
  printf("short bearing statics: eps, W [N], psi [deg], S, iterations\n");
  for (double e = 0.05; e < 0.96; e += 0.05) {
    const double s2 = 1 - e * e;
    const double W = MU * OMEGA * R * pow(L_SHORT, 3) * e * sqrt(16 * e * e + PI * PI * s2) / (4 * C * C * s2 * s2);
    const double psi = atan(PI * sqrt(s2) / (4 * e));
    const double S = pow(L_SHORT / (2 * R), -2) * s2 * s2 / (PI * e * sqrt(PI * PI * s2 + 16 * e * e));
    double fr, ft;
    const state s = {e, 0, 0, OMEGA};
    product_force(&b, &s, &fr, &ft);
    assert_true(fabs(hypot(fr, ft) - W) <= 1e-12 * W);
    assert_true(fabs(atan2(ft, -fr) - psi) <= 1e-12);
    /* inverse: load W straight down (-y) */
    whirl_film_equilibrium eq;
    assert_int_equal(whirl_film_static_equilibrium(&b, W, -0.5 * PI, OMEGA, &eq, &err), WHIRL_OK);
    printf("  %.2f  %12.6g  %8.4f  %10.5g  %d\n", e, W, psi * 180 / PI, eq.sommerfeld, eq.iterations);
    assert_true(fabs(eq.eps - e) <= 1e-11);
    assert_true(fabs(eq.attitude - psi) <= 1e-10);
    assert_true(fabs(eq.sommerfeld - S) <= 1e-10 * S);
    /* the film force at the equilibrium position carries the load: f = (0, W) */
    const double v[2] = {0, 0};
    double f[2];
    assert_int_equal(whirl_film_force_xy(&b, eq.d, v, OMEGA, f, NULL, NULL, &err), WHIRL_OK);
    assert_true(fabs(f[0]) <= 1e-9 * W && fabs(f[1] - W) <= 1e-9 * W);
    /* the eccentricity leads the load direction by ψ in the spin sense */
    assert_true(fabs(atan2(eq.d[1], eq.d[0]) - (-0.5 * PI + psi)) <= 1e-10);
    /* reversed spin mirrors the attitude */
    assert_int_equal(whirl_film_static_equilibrium(&b, W, -0.5 * PI, -OMEGA, &eq, &err), WHIRL_OK);
    assert_true(fabs(eq.eps - e) <= 1e-11 && fabs(eq.attitude + psi) <= 1e-10);
  }
}

static void test_long_static_equilibrium(void **st) {
  (void)st;
  whirl_film_bearing b = bearing(whirl_film_long, L_LONG, WHIRL_FILM_PI_FILM);
  whirl_error err;
  const double K = 12 * MU * pow(R, 3) * L_LONG / (C * C);
  for (double e = 1e-6; e < 0.99; e = e < 0.01 ? 0.05 : e + 0.1) {
    const double s2 = 1 - e * e;
    const double fr = -K * OMEGA * e * e / ((2 + e * e) * s2), ft = 0.5 * PI * K * OMEGA * e / ((2 + e * e) * sqrt(s2));
    whirl_film_equilibrium eq;
    assert_int_equal(whirl_film_static_equilibrium(&b, hypot(fr, ft), 0.3, OMEGA, &eq, &err), WHIRL_OK);
    assert_true(fabs(eq.eps - e) <= 1e-11 * fmax(e, 1e-3));
    assert_true(fabs(eq.attitude - atan2(ft, -fr)) <= 1e-10);
  }
  /* loads beyond any film: reported, not clamped */
  whirl_film_equilibrium eq;
  assert_int_equal(whirl_film_static_equilibrium(&b, 1e30, 0.0, OMEGA, &eq, &err), WHIRL_ENOCONV);
  assert_int_equal(whirl_film_static_equilibrium(&b, 1.0, 0.0, 0.0, &eq, &err), WHIRL_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_closed_forms_of_the_note),
                                     cmocka_unit_test(test_short_vs_quadrature),
                                     cmocka_unit_test(test_long_vs_quadrature),
                                     cmocka_unit_test(test_seed002_cartesian_vs_quadrature),
                                     cmocka_unit_test(test_short_static_load_and_equilibrium),
                                     cmocka_unit_test(test_long_static_equilibrium)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
