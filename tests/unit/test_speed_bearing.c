/* Speed-dependent bearing coefficients (model.h whirl_bearing tables,
 * system.h whirl_system_set_speed / views, include/whirl/interp.h).
 *
 * The rotor is a Jeffcott point mass m on an isotropic grounded bearing,
 * k_xx = k_yy = k(Ω), c_xx = c_yy = c(Ω) (a "point mass on a bearing").
 * Independent results:
 *   - modal at Ω: ω_n = sqrt(k(Ω)/m), ζ = c(Ω) / (2 sqrt(k(Ω) m));
 *   - the 1X critical speed solves m Ω² = k(Ω): the table is chosen so
 *     that the root is the table point Ω = 150 rad/s (k(150) = m 150²), where
 *     the interpolant equals the data exactly;
 *   - unbalance response (Jeffcott, x complex amplitude, y = -i x):
 *     x = me Ω² / (k(Ω) - m Ω² + i c(Ω) Ω);
 *   - the transient at constant speed tends to the same steady orbit;
 *   - the monotone cubic: no overshoot on a step-like table (every value on
 *     an interval within its two end points), linear data reproduced exactly
 *     (Fritsch-Butland slopes of equal secants are that secant), end values
 *     held outside. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "whirl/campbell.h"
#include "whirl/interp.h"
#include "whirl/modal.h"
#include "whirl/model.h"
#include "whirl/response.h"
#include "whirl/system.h"
#include "whirl/transient.h"

#define PI 3.14159265358979323846
static const double M_KG = 10.0;                                 /* [kg] */
static const double SPEEDS[6] = {0.0, 50.0, 100.0, 150.0, 200.0, 300.0}; /* [rad/s] */
static const double KTAB[6] = {1.0e5, 1.1e5, 1.5e5, 2.25e5, 3.2e5, 4.0e5}; /* [N/m]; k(150) = m 150² */
static const double CTAB[6] = {1500.0, 1800.0, 2000.0, 2200.0, 2500.0, 3000.0}; /* [N s/m] */
static const double KZZ = 1.225e6; /* axial [N/m]: axial 1X critical sqrt(KZZ/m) = 350 rad/s, outside the tables */

static const char *MODEL =
    "whirl: 1\n"
    "nodes:\n"
    "  - {id: 1, z: 0.0}\n"
    "masses:\n"
    "  - {node: 1, m: 10.0}\n"
    "bearings:\n"
    "  - node: 1\n"
    "    speeds: [0, 50, 100, 150, 200, 300]\n"
    "    kxx: [1.0e5, 1.1e5, 1.5e5, 2.25e5, 3.2e5, 4.0e5]\n"
    "    kyy: [1.0e5, 1.1e5, 1.5e5, 2.25e5, 3.2e5, 4.0e5]\n"
    "    cxx: [1500, 1800, 2000, 2200, 2500, 3000]\n"
    "    cyy: [1500, 1800, 2000, 2200, 2500, 3000]\n"
    "    kzz: 1.225e6\n"
    "unbalance:\n"
    "  - {node: 1, me: 1.0e-4}\n";

static const char *MODEL_UNDAMPED =
    "whirl: 1\n"
    "nodes:\n"
    "  - {id: 1, z: 0.0}\n"
    "masses:\n"
    "  - {node: 1, m: 10.0}\n"
    "bearings:\n"
    "  - node: 1\n"
    "    speeds: [0, 50, 100, 150, 200, 300]\n"
    "    kxx: [1.0e5, 1.1e5, 1.5e5, 2.25e5, 3.2e5, 4.0e5]\n"
    "    kyy: [1.0e5, 1.1e5, 1.5e5, 2.25e5, 3.2e5, 4.0e5]\n"
    "    kzz: 1.225e6\n";

static double k_of(double w) { return whirl_interp_monotone(SPEEDS, KTAB, 6, w, NULL); }
static double c_of(double w) { return whirl_interp_monotone(SPEEDS, CTAB, 6, w, NULL); }

static whirl_system *load(const char *text, whirl_model **md) {
  whirl_error err;
  whirl_error_clear(&err);
  whirl_status s = whirl_model_parse(text, strlen(text), "jeffcott.yaml", md, &err);
  if (s) fprintf(stderr, "%s:%d:%d: %s\n", err.file, err.line, err.col, err.message);
  assert_int_equal(s, WHIRL_OK);
  whirl_system *sys = NULL;
  s = whirl_system_assemble(*md, &sys, &err);
  if (s) fprintf(stderr, "%s\n", err.message);
  assert_int_equal(s, WHIRL_OK);
  return sys;
}

static void test_interp_no_overshoot(void **state) {
  (void)state;
  const double x[7] = {0, 1, 2, 3, 4, 5, 6}, y[7] = {0, 0, 0, 1, 1, 1, 0.5}; /* a step, then a drop */
  double worst = 0.0;
  for (int i = 0; i < 6; i++)
    for (int k = 0; k <= 100; k++) {
      double s = x[i] + (x[i + 1] - x[i]) * k / 100.0, v = whirl_interp_monotone(x, y, 7, s, NULL);
      double lo = fmin(y[i], y[i + 1]), hi = fmax(y[i], y[i + 1]);
      worst = fmax(worst, fmax(lo - v, v - hi));
    }
  printf("  step table: largest excursion outside the neighbouring points %.3g\n", worst);
  assert_true(worst <= 0.0);
  for (int i = 0; i < 7; i++) assert_true(whirl_interp_monotone(x, y, 7, x[i], NULL) == y[i]);
  /* linear data: the interpolant is that line (closed form), derivative its slope */
  const double yl[4] = {1.0, 3.0, 5.0, 7.0}, xl[4] = {0.0, 1.0, 2.0, 3.0};
  for (int k = 0; k <= 30; k++) {
    double s = 0.1 * k, d, v = whirl_interp_monotone(xl, yl, 4, s, &d);
    assert_true(fabs(v - (1.0 + 2.0 * s)) <= 1e-14);
    if (s > 0.0 && s < 3.0) assert_true(fabs(d - 2.0) <= 1e-13);
  }
  /* end values held outside, derivative 0 */
  double d = 1.0;
  assert_true(whirl_interp_monotone(x, y, 7, -5.0, &d) == 0.0 && d == 0.0);
  assert_true(whirl_interp_monotone(x, y, 7, 9.0, &d) == 0.5 && d == 0.0);
}

/* modal at several speeds: ω_n = sqrt(k(Ω)/m), ζ = c/(2 sqrt(k m)); the
 * range and the outside count. */
static void test_modal_at_speed(void **state) {
  (void)state;
  whirl_model *md = NULL;
  whirl_system *sys = load(MODEL, &md);
  double lo, hi;
  assert_int_equal(whirl_system_speed_range(sys, &lo, &hi), 4);
  assert_true(lo == 0.0 && hi == 300.0);
  assert_int_equal(whirl_system_speed_outside(sys, 350.0), 4);
  assert_int_equal(whirl_system_speed_outside(sys, 120.0), 0);
  const double w[5] = {0.0, 75.0, 150.0, 260.0, 400.0};
  double worst = 0.0;
  for (int i = 0; i < 5; i++) {
    whirl_system_set_speed(sys, w[i]);
    whirl_modal_opts mo = {.speed = w[i], .n_modes = 0, .method = WHIRL_MODAL_DENSE};
    whirl_modes *m = NULL;
    whirl_error err;
    assert_int_equal(whirl_modal_solve(sys, &mo, &m, &err), WHIRL_OK);
    double k = w[i] <= 300.0 ? k_of(w[i]) : KTAB[5], c = w[i] <= 300.0 ? c_of(w[i]) : CTAB[5];
    double wn = sqrt(k / M_KG), zeta = c / (2.0 * sqrt(k * M_KG));
    int lateral = 0;
    for (size_t j = 0; j < m->n_modes; j++) {
      if (m->mode[j].type != WHIRL_MODE_LATERAL) continue;
      lateral++;
      worst = fmax(worst, fmax(fabs(m->mode[j].wn - wn) / wn, fabs(m->mode[j].zeta - zeta) / zeta));
    }
    assert_int_equal(lateral, 2);
    whirl_modes_free(m);
  }
  printf("  modal: largest relative error of ω_n, ζ vs sqrt(k(Ω)/m), c/(2 sqrt(k m)): %.3g\n", worst);
  assert_true(worst < 1e-10);
  /* views give the same values as set_speed, and leave the system alone */
  whirl_system_set_speed(sys, 0.0);
  whirl_system_view v;
  assert_int_equal(whirl_system_view_at_speed(sys, 150.0, &v), WHIRL_OK);
  long dx = whirl_system_dof(sys, 0, WHIRL_DOF_X);
  assert_true(whirl_csc_get(&v.sys.K, (size_t)dx, (size_t)dx) == KTAB[3]);
  assert_true(whirl_csc_get(&sys->K, (size_t)dx, (size_t)dx) == KTAB[0]);
  whirl_system_view_free(&v);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* Campbell of the undamped rotor: the 1X forward critical speed at the
 * table point 150 rad/s (m Ω² = k(Ω)), inside the data; the axial 1X
 * critical at sqrt(kzz/m) = 350 rad/s outside the tables, flagged. */
static void test_campbell_critical(void **state) {
  (void)state;
  whirl_model *md = NULL;
  whirl_system *sys = load(MODEL_UNDAMPED, &md);
  double speeds[41];
  for (int i = 0; i < 41; i++) speeds[i] = 10.0 * i + 3.0; /* 3..403 rad/s, no grid point on 150 */
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = speeds;
  o.n_speeds = 41;
  o.n_modes = 3;
  o.method = WHIRL_MODAL_DENSE;
  o.n_threads = 2;
  whirl_campbell *c = NULL;
  whirl_error err;
  whirl_status s = whirl_campbell_solve(sys, &o, &c, &err);
  if (s) fprintf(stderr, "%s\n", err.message);
  assert_int_equal(s, WHIRL_OK);
  const double one = 1.0;
  whirl_campbell_critical *cr = NULL;
  size_t n = 0;
  assert_int_equal(whirl_campbell_critical_speeds(c, &one, 1, ~0u, NULL, 0.0, 0.0, &cr, &n, &err), WHIRL_OK);
  int found_fwd = 0, found_axial = 0;
  for (size_t i = 0; i < n; i++) {
    printf("  critical %.9g rad/s %s %s%s\n", cr[i].speed, whirl_whirl_name(cr[i].whirl),
           whirl_mode_type_name(cr[i].type), cr[i].outside_bearing_data ? " (outside the bearing data)" : "");
    if (cr[i].type == WHIRL_MODE_LATERAL && cr[i].whirl == WHIRL_WHIRL_FORWARD) {
      assert_true(fabs(cr[i].speed - 150.0) < 1e-6 * 150.0);
      assert_false(cr[i].outside_bearing_data);
      found_fwd++;
    }
    if (cr[i].type == WHIRL_MODE_AXIAL) {
      assert_true(fabs(cr[i].speed - sqrt(KZZ / M_KG)) < 1e-6 * 350.0);
      assert_true(cr[i].outside_bearing_data);
      found_axial++;
    }
  }
  assert_int_equal(found_fwd, 1);
  assert_int_equal(found_axial, 1);
  free(cr);
  whirl_campbell_free(c);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* Unbalance response at each speed vs the closed-form Jeffcott response
 * with k(Ω), c(Ω). */
static void test_unbalance_response(void **state) {
  (void)state;
  whirl_model *md = NULL;
  whirl_system *sys = load(MODEL, &md);
  double w[13];
  for (int i = 0; i < 13; i++) w[i] = 25.0 * i; /* table points and midpoints, 0..300 */
  const size_t probe = 0;
  whirl_unbalance ub = {.node = 0, .me = 1e-4, .phase = 0.0};
  whirl_response_opts o = {.speeds = w, .n_speeds = 13, .probes = &probe, .n_probes = 1, .unbalances = &ub,
                           .n_unbalances = 1, .n_threads = 2};
  whirl_response *r = NULL;
  whirl_error err;
  assert_int_equal(whirl_response_solve(sys, &o, &r, &err), WHIRL_OK);
  double worst = 0.0;
  for (int i = 1; i < 13; i++) {
    double complex x = ub.me * w[i] * w[i] / (k_of(w[i]) - M_KG * w[i] * w[i] + I * c_of(w[i]) * w[i]);
    worst = fmax(worst, cabs(r->x[i] - x) / cabs(x));
    worst = fmax(worst, cabs(r->y[i] - (-I * x)) / cabs(x));
  }
  printf("  unbalance response: largest relative error vs the Jeffcott closed form with k(Ω), c(Ω): %.3g\n", worst);
  assert_true(worst < 1e-12);
  whirl_response_free(r);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* Transient at constant speed 250 rad/s (between table points): the orbit
 * settles to the closed-form Jeffcott steady state with k(250), c(250).
 * Decay rate c/(2m) >= 75 1/s, so after 0.3 s the start-up transient is
 * below e^-22 of the amplitude; bound 100 rtol. */
static void test_transient_steady(void **state) {
  (void)state;
  whirl_model *md = NULL;
  whirl_system *sys = load(MODEL, &md);
  whirl_system_set_speed(sys, 0.0); /* the transient must set the speed itself */
  const double W = 250.0, Trev = 2 * PI / W, rtol = 1e-9;
  whirl_unbalance ub = {.node = 0, .me = 1e-4, .phase = 0.0};
  const size_t probes[1] = {0};
  whirl_transient_opts o = whirl_transient_opts_default();
  o.spin = WHIRL_SPIN_PRESCRIBED;
  o.speed0 = W;
  o.unbalances = &ub;
  o.n_unbalances = 1;
  o.probes = probes;
  o.n_probes = 1;
  o.t_end = 0.3 + Trev;
  o.dt_out = Trev / 50.0;
  o.rtol = rtol;
  o.atol_q = 1e-16;
  o.atol_v = 1e-13;
  whirl_trajectory *tr = NULL;
  whirl_error err;
  whirl_status s = whirl_transient_solve(sys, &o, &tr, &err);
  if (s) fprintf(stderr, "transient: %s\n", err.message);
  assert_int_equal(s, WHIRL_OK);
  double complex x = ub.me * W * W / (k_of(W) - M_KG * W * W + I * c_of(W) * W);
  double emax = 0.0;
  for (size_t k = 0; k < tr->n_samples; k++) {
    double t = tr->t[k];
    if (t < o.t_end - Trev) continue;
    double complex e = cexp(I * W * t);
    emax = fmax(emax, fmax(fabs(tr->q[6 * k] - creal(x * e)), fabs(tr->q[6 * k + 1] - creal(-I * x * e))));
  }
  printf("  transient at %g rad/s: |x| closed form %.6g m, max error over the last revolution %.3g\n", W, cabs(x),
         emax);
  assert_true(emax < 100.0 * rtol * cabs(x));
  whirl_trajectory_free(tr);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* Parameter paths, copies, refusals. */
static void test_model_tables(void **state) {
  (void)state;
  whirl_model *md = NULL;
  whirl_system *sys = load(MODEL, &md);
  whirl_error err;
  double v;
  assert_int_equal(whirl_model_get_number(md, "bearings[0].kxx[3]", &v, &err), WHIRL_OK);
  assert_true(v == 2.25e5);
  assert_int_equal(whirl_model_get_number(md, "bearings[0].speeds[5]", &v, &err), WHIRL_OK);
  assert_true(v == 300.0);
  assert_int_equal(whirl_model_get_number(md, "bearings[0].kxx", &v, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "table of 6 values"));
  assert_int_equal(whirl_model_get_number(md, "bearings[0].kxx[6]", &v, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_model_get_number(md, "bearings[0].kxy", &v, &err), WHIRL_OK);
  assert_int_equal(whirl_model_get_number(md, "bearings[0].kxy[0]", &v, &err), WHIRL_EINVAL);
  whirl_model *cp = whirl_model_copy(md);
  assert_non_null(cp);
  assert_int_equal(whirl_model_set_number(cp, "bearings[0].kxx[0]", 7.0, &err), WHIRL_OK);
  assert_true(md->bearings[0].table[WHIRL_BRG_TABLE_KXX][0] == 1.0e5); /* deep copy */
  assert_int_equal(whirl_model_set_number(cp, "bearings[0].speeds[1]", 0.0, &err), WHIRL_OK);
  assert_int_equal(whirl_model_validate(cp, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "increase strictly"));
  whirl_model_free(cp);
  whirl_system_free(sys);
  whirl_model_free(md);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_interp_no_overshoot), cmocka_unit_test(test_modal_at_speed),
      cmocka_unit_test(test_campbell_critical),   cmocka_unit_test(test_unbalance_response),
      cmocka_unit_test(test_transient_steady),    cmocka_unit_test(test_model_tables),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
