/* Seed 002's long-bearing forces: the consistent Cartesian form and the
 * printed variant (film model seed002_printed).  Independent results:
 *   - the consistent Cartesian forces written out here in the paper's
 *     variables (Y, Z, Ẏ, Ż, Δ) from its polar eq. 13, corrected as
 *     ../shared/reference/seed-002-journal-sleeves.md says (the square root
 *     in F_α over (1 - β²) only; the same derivation gives its eq. 15 for F_α
 *     and eq. 16 without the printed errors), projected with the attitude of
 *     the relative position: equal to the whirl_film_long π-film model (whose
 *     polar forces test_film_closed.c checks against quadrature of the
 *     pressure, and which test_film_closed.c also checks in this Cartesian
 *     form);
 *   - the printed variant against the printed eqs. 15, 16, 18, 19 evaluated
 *     here literally from the seed text (absolute attitude in eq. 19);
 *   - the printed F_β against the consistent f_r in exactly the documented
 *     ways: at ε' = 0 it is -π times the consistent wedge term with the
 *     whirl sign flipped (pushes outward); with squeeze only the difference is
 *     π and atan((1+ε)/(1-ε)) in place of atan √((1+ε)/(1-ε)); F_α agrees;
 *   - Jacobians (relative position, velocity, absolute position) against
 *     central differences of the force taken here. */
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

/* Seed 002's bearing: R = 0.1 m, L = 0.1 m, Δ = 1e-5 m, μ = 0.319 Pa s, ω = 360 rad/s. */
static const double R = 0.1, L = 0.1, DELTA = 1e-5, MU = 0.319, OMEGA = 360.0;

static whirl_film_bearing bearing(const whirl_film_model *m) {
  return (whirl_film_bearing){.model = m, .R = R, .L = L, .c = DELTA, .mu = MU, .cavitation = WHIRL_FILM_PI_FILM};
}

/* The states: relative position (Y, Z), velocity, absolute journal position (y, z). */
typedef struct st {
  double Y, Z, Yd, Zd, y, z;
} st;

static const st STATES[] = {
    {3e-6, -4e-6, 1e-4, 2e-4, 3.5e-6, -2e-6},  {-7e-6, 1e-6, -3e-4, 5e-5, -7e-6, 4e-6},
    {1e-6, 8.5e-6, 0.0, 0.0, 1e-6, 8e-6},       {-2e-6, -2e-6, 4e-4, -1e-4, 5e-6, 5e-6},
    {6e-6, 5e-6, -2e-4, -6e-4, -1e-6, 9e-6},
};
#define N_STATES (sizeof STATES / sizeof STATES[0])

/* Corrected eq. 15/16 (consistent), projected with the relative attitude. */
static void consistent_xy(const st *s, double f[2]) {
  const double e2 = s->Y * s->Y + s->Z * s->Z, e = sqrt(e2), D2 = DELTA * DELTA;
  const double rad = s->Y * s->Yd + s->Z * s->Zd, wh = s->Yd * s->Z - s->Y * s->Zd;
  const double Fa = 6 * PI * MU * pow(R, 3) * L * (OMEGA * e2 + 2 * wh) / ((2 * D2 + e2) * e * sqrt(D2 - e2));
  const double Fb = -12 * MU * pow(R, 3) * L *
                    (rad / (D2 * (D2 - e2)) + (OMEGA * e2 + 2 * wh) / ((2 * D2 + e2) * (D2 - e2)) +
                     2 * rad / (e * pow(D2 - e2, 1.5)) * atan(sqrt((DELTA + e) / (DELTA - e))));
  const double ca = s->Y / e, sa = s->Z / e;
  f[0] = Fb * ca - Fa * sa;
  f[1] = Fb * sa + Fa * ca;
}

/* The printed eqs. 15, 16 with 18, 19, literally. */
static void printed_xy(const st *s, double f[2]) {
  const double e2 = s->Y * s->Y + s->Z * s->Z, e = sqrt(e2), D2 = DELTA * DELTA;
  const double Fa = 6 * PI * MU * pow(R, 3) * L * (OMEGA * e2 + 2 * (s->Yd * s->Z - s->Y * s->Zd)) /
                    ((2 * D2 + e2) * e * sqrt(D2 - e2));
  const double Fb = -12 * PI * MU * pow(R, 3) * L *
                    ((s->Y * s->Yd + s->Z * s->Zd) / (D2 * (D2 - e2)) -
                     (OMEGA * e2 - 2 * (s->Yd * s->Z - s->Y * s->Zd)) / ((2 * D2 + e2) * (D2 - e2)) +
                     2 * (s->Y * s->Yd + s->Z * s->Zd) / (e * sqrt(pow(D2 - e2, 3))) * atan((DELTA + e) / (DELTA - e)));
  const double ra = hypot(s->y, s->z), ca = s->y / ra, sa = s->z / ra; /* eq. 19: absolute */
  f[0] = Fb * ca - Fa * sa;
  f[1] = Fb * sa + Fa * ca;
}

static void product_xy(const whirl_film_model *m, const st *s, double f[2], double Jd[4], double Jv[4], double Ja[4]) {
  whirl_film_bearing b = bearing(m);
  whirl_error err;
  const double d[2] = {s->Y, s->Z}, v[2] = {s->Yd, s->Zd}, a[2] = {s->y, s->z};
  assert_int_equal(whirl_film_force_xy_abs(&b, d, v, OMEGA, a, f, Jd, Jv, Ja, &err), WHIRL_OK);
}

static void test_consistent_cartesian_is_long(void **state) {
  (void)state;
  for (size_t i = 0; i < N_STATES; i++) {
    double ref[2], f[2], f2[2], Ja[4];
    consistent_xy(&STATES[i], ref);
    product_xy(whirl_film_long, &STATES[i], f, NULL, NULL, Ja);
    whirl_film_bearing b = bearing(whirl_film_long);
    whirl_error err;
    const double d[2] = {STATES[i].Y, STATES[i].Z}, v[2] = {STATES[i].Yd, STATES[i].Zd};
    assert_int_equal(whirl_film_force_xy(&b, d, v, OMEGA, f2, NULL, NULL, &err), WHIRL_OK);
    const double n = hypot(ref[0], ref[1]);
    printf("state %zu: |f| = %.6g N, consistent vs long %.2e\n", i, n, hypot(f[0] - ref[0], f[1] - ref[1]) / n);
    assert_true(hypot(f[0] - ref[0], f[1] - ref[1]) <= 1e-12 * n);
    assert_true(f2[0] == f[0] && f2[1] == f[1]); /* the absolute position plays no part */
    for (int k = 0; k < 4; k++) assert_true(Ja[k] == 0.0);
  }
}

static void test_printed_formula(void **state) {
  (void)state;
  for (size_t i = 0; i < N_STATES; i++) {
    double ref[2], f[2], fc[2];
    printed_xy(&STATES[i], ref);
    product_xy(whirl_film_seed002_printed, &STATES[i], f, NULL, NULL, NULL);
    consistent_xy(&STATES[i], fc);
    const double n = hypot(ref[0], ref[1]);
    printf("state %zu: printed (%.6g, %.6g) N, consistent (%.6g, %.6g) N, rel. error %.2e\n", i, ref[0], ref[1],
           fc[0], fc[1], hypot(f[0] - ref[0], f[1] - ref[1]) / n);
    assert_true(hypot(f[0] - ref[0], f[1] - ref[1]) <= 1e-12 * n);
  }
  /* a = NULL (whirl_film_force_xy): the absolute position is the relative one */
  whirl_film_bearing b = bearing(whirl_film_seed002_printed);
  whirl_error err;
  st s = STATES[0];
  s.y = s.Y;
  s.z = s.Z;
  double ref[2], f[2];
  printed_xy(&s, ref);
  const double d[2] = {s.Y, s.Z}, v[2] = {s.Yd, s.Zd};
  assert_int_equal(whirl_film_force_xy(&b, d, v, OMEGA, f, NULL, NULL, &err), WHIRL_OK);
  assert_true(hypot(f[0] - ref[0], f[1] - ref[1]) <= 1e-12 * hypot(ref[0], ref[1]));
  /* only the pi_film region */
  b.cavitation = WHIRL_FILM_POSITIVE_PRESSURE;
  assert_int_equal(whirl_film_bearing_check(&b, &err), WHIRL_EUNSUPPORTED);
  const whirl_film_model *m = NULL;
  assert_int_equal(whirl_film_model_find("seed002_printed", &m, &err), WHIRL_OK);
  assert_ptr_equal(m, whirl_film_seed002_printed);
  assert_string_equal(whirl_film_model_name(m), "seed002_printed");
}

/* Polar forces of a model at (ε, ε', φ'). */
static void polar(const whirl_film_model *m, double eps, double epsd, double phid, double omega, double *fr,
                  double *ft) {
  whirl_film_bearing b = bearing(m);
  whirl_film_polar_state s = {eps, epsd, phid, omega};
  whirl_film_polar_force f;
  whirl_error err;
  assert_int_equal(whirl_film_force_polar(&b, &s, 0, &f, &err), WHIRL_OK);
  *fr = f.fr;
  *ft = f.ft;
}

static void test_printed_differs_as_documented(void **state) {
  (void)state;
  const double K = 12 * MU * pow(R, 3) * L / (DELTA * DELTA);
  for (double eps = 0.1; eps < 0.95; eps += 0.2) {
    const double s2 = 1 - eps * eps;
    for (double phid = -100; phid <= 100; phid += 100) {
      /* no squeeze: printed F_β(φ') = -π f_r(-φ') (wedge sign and whirl sign reversed, extra π) */
      double pr, pt, cr, ct, cr2, ct2;
      polar(whirl_film_seed002_printed, eps, 0, phid, OMEGA, &pr, &pt);
      polar(whirl_film_long, eps, 0, -phid, OMEGA, &cr, &ct);
      polar(whirl_film_long, eps, 0, phid, OMEGA, &cr2, &ct2);
      assert_true(fabs(pr + PI * cr) <= 1e-12 * fabs(cr));
      assert_true(fabs(pt - ct2) <= 1e-12 * fabs(ct2)); /* F_α is consistent */
      if (phid == 0) assert_true(pr > 0 && cr < 0);    /* the printed wedge pushes the journal outward */
    }
    /* squeeze only (ω = 0, φ' = 0): π and the arctangent without square root */
    const double ed = 50.0;
    double pr, pt, cr, ct;
    polar(whirl_film_seed002_printed, eps, ed, 0, 0, &pr, &pt);
    polar(whirl_film_long, eps, ed, 0, 0, &cr, &ct);
    const double r = (1 + eps) / (1 - eps);
    const double expect = PI * cr - PI * K * 2 * ed * (atan(r) - atan(sqrt(r))) / pow(s2, 1.5);
    assert_true(fabs(pr - expect) <= 1e-12 * fabs(expect));
    assert_true(pt == 0.0 && ct == 0.0);
  }
}

/* Central differences of the printed variant's force in d, v and a. */
static void test_printed_jacobians(void **state) {
  (void)state;
  for (size_t i = 0; i < N_STATES; i++) {
    double f[2], Jd[4], Jv[4], Ja[4];
    product_xy(whirl_film_seed002_printed, &STATES[i], f, Jd, Jv, Ja);
    double *J[3] = {Jd, Jv, Ja};
    const double hstep[3] = {1e-6 * DELTA, 1e-6 * DELTA * OMEGA, 1e-6 * DELTA};
    const double scale[3] = {hypot(f[0], f[1]) / DELTA, hypot(f[0], f[1]) / (DELTA * OMEGA), hypot(f[0], f[1]) / DELTA};
    for (int which = 0; which < 3; which++)
      for (int j = 0; j < 2; j++) {
        st p = STATES[i], m = STATES[i];
        double *vp = which == 0 ? (j ? &p.Z : &p.Y) : which == 1 ? (j ? &p.Zd : &p.Yd) : (j ? &p.z : &p.y);
        double *vm = which == 0 ? (j ? &m.Z : &m.Y) : which == 1 ? (j ? &m.Zd : &m.Yd) : (j ? &m.z : &m.y);
        *vp += hstep[which];
        *vm -= hstep[which];
        double fp[2], fm[2];
        printed_xy(&p, fp);
        printed_xy(&m, fm);
        for (int k = 0; k < 2; k++) {
          const double fd = (fp[k] - fm[k]) / (2 * hstep[which]);
          assert_true(fabs(J[which][2 * k + j] - fd) <= 1e-6 * scale[which] + 1e-7 * fabs(fd));
        }
      }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_consistent_cartesian_is_long),
                                     cmocka_unit_test(test_printed_formula),
                                     cmocka_unit_test(test_printed_differs_as_documented),
                                     cmocka_unit_test(test_printed_jacobians)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
