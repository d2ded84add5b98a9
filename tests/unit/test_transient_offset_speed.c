/* Initial offsets of a rotor on oil films (whirl_transient_static_offset_at):
 * the push is the static deflection of the system linearised at the
 * operating point at the initial spin speed, not at rest (where a film has
 * neither load capacity nor stiffness).  Model: tests/models/
 * rigid_rotor_journals.yaml, a rigid body midway between two identical short
 * journal bearings, so each film carries W = m g / 2 and a push at the centre
 * loads both alike.  Independent results:
 *   - the static eccentricity ratio ε from the short-bearing Sommerfeld
 *     relation S (L/D)² = (1-ε²)² / (π ε √(π² (1-ε²) + 16 ε²)),
 *     S = (R/c)² μ N / (W / (L D)), N = ω / 2π, inverted by bisection
 *     (Ocvirk; Hamrock, Fundamentals of Fluid Film Lubrication, 1994);
 *   - the film stiffness at that ε from the closed-form short-bearing
 *     coefficients (Childs, Turbomachinery Rotordynamics, 1993, §3; in the
 *     form of Friswell, Penny, Garvey & Lees, Dynamics of Rotating Machines,
 *     2010, ch. 5): K = (W/c) [a_uu a_uv; a_vu a_vv], u horizontal (x),
 *     v along the load line (y, gravity −y), h0 = (π²(1-ε²) + 16ε²)^{-3/2},
 *       a_uu = 4 h0 (π²(2-ε²) + 16ε²)
 *       a_uv = π h0 (π²(1-ε²)² - 16ε⁴) / (ε √(1-ε²))
 *       a_vu = -π h0 (π²(1-ε²)(1+2ε²) + 32ε²(1+ε²)) / (ε √(1-ε²))
 *       a_vv = 4 h0 (π²(1+2ε²) + 32ε²(1+ε²)/(1-ε²));
 *   - a force (F, 0) at the centre gives each journal d = K⁻¹ (F/2, 0), so
 *     the pushed state has d_y / d_x = -a_vu / a_vv (an x push moves y by
 *     more than x at ε = 0.46: the film's cross-coupling); a y push gives
 *     d_x / d_y = -a_uv / a_uu; a moment about y gives the journals ±a θ with
 *     f_y = 0 at each, so θx / θy = a_vu / a_vv (u_s = u_m + θ × (0, 0, z)).
 *   - the transient started with that offset starts from the operating
 *     point at speed plus the offset. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "transient_test_util.h"
#include "whirl/static.h"

#define PI 3.14159265358979323846

static const double M = 20.0, G = 9.81, D = 0.05, L = 0.02, C = 5e-5, MU = 0.02, A = 0.2, OMEGA = 100.0;

/* ε from the short-bearing Sommerfeld relation by bisection (S falls with ε). */
static double ocvirk_eps(double S, double LD) {
  double lo = 1e-9, hi = 1 - 1e-12;
  for (int it = 0; it < 200; it++) {
    const double e = 0.5 * (lo + hi), s2 = 1 - e * e;
    const double Se = s2 * s2 / (PI * e * sqrt(PI * PI * s2 + 16 * e * e)) / (LD * LD);
    if (Se > S) lo = e;
    else hi = e;
  }
  return 0.5 * (lo + hi);
}

/* K c / W of the short bearing at ε (u = x horizontal, v = y along the load). */
static void short_stiffness(double e, double a[4]) {
  const double s2 = 1 - e * e, q = sqrt(s2), pi2 = PI * PI, h0 = 1 / pow(pi2 * s2 + 16 * e * e, 1.5);
  a[0] = h0 * 4 * (pi2 * (2 - e * e) + 16 * e * e);
  a[1] = h0 * PI * (pi2 * s2 * s2 - 16 * pow(e, 4)) / (e * q);
  a[2] = -h0 * PI * (pi2 * s2 * (1 + 2 * e * e) + 32 * e * e * (1 + e * e)) / (e * q);
  a[3] = h0 * 4 * (pi2 * (1 + 2 * e * e) + 32 * e * e * (1 + e * e) / s2);
}

static whirl_model *load(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/tests/models/rigid_rotor_journals.yaml", WHIRL_SOURCE_DIR);
  whirl_model *md = NULL;
  whirl_error err;
  if (whirl_model_load(path, &md, &err)) fail_msg("%s: %s", path, err.message);
  return md;
}

static double rel(double got, double want) { return fabs(got - want) / fabs(want); }

static void test_offset_at_speed(void **state) {
  (void)state;
  whirl_model *md = load();
  whirl_system *sys = tt_assemble(md);
  assert_non_null(sys);
  assert_int_equal(sys->n_nl, 2);
  const long n1 = whirl_model_find_node(md, 1), n2 = whirl_model_find_node(md, 2), n3 = whirl_model_find_node(md, 3);
  assert_true(n1 >= 0 && n2 >= 0 && n3 >= 0);
  whirl_error err;
  whirl_error_clear(&err);

  /* the operating point at speed against Ocvirk's ε */
  const double W = 0.5 * M * G, R = 0.5 * D;
  const double S = (R / C) * (R / C) * MU * (OMEGA / (2 * PI)) / (W / (L * D));
  const double e_ref = ocvirk_eps(S, L / D);
  whirl_static_result *op = NULL;
  assert_int_equal(whirl_static_solve_nonlinear_at(sys, NULL, OMEGA, &op, NULL, &err), WHIRL_OK);
  const double e = hypot(op->q[6 * n2 + WHIRL_DOF_X], op->q[6 * n2 + WHIRL_DOF_Y]) / C;
  double a[4];
  short_stiffness(e_ref, a);
  printf("S %.6f: eps %.12f (Ocvirk %.12f); K c/W = [%.6f %.6f; %.6f %.6f]\n", S, e, e_ref, a[0], a[1], a[2], a[3]);
  assert_true(fabs(e - e_ref) <= 1e-9);

  /* at rest: no operating point, so no push (the old behaviour of --offset) */
  double *off = calloc(sys->n_full, sizeof *off);
  whirl_offset px = {(size_t)n2, WHIRL_DOF_X, 5e-6};
  assert_int_not_equal(whirl_transient_static_offset(sys, &px, 1, off, &err), WHIRL_OK);
  printf("at rest: %s\n", err.message);

  /* x push at the centre: both journals move alike, d_y/d_x = -a_vu/a_vv */
  memset(off, 0, sys->n_full * sizeof *off);
  whirl_error_clear(&err);
  assert_int_equal(whirl_transient_static_offset_at(sys, OMEGA, &px, 1, off, &err), WHIRL_OK);
  const double rx = off[6 * n2 + WHIRL_DOF_Y] / off[6 * n2 + WHIRL_DOF_X], rx_ref = -a[2] / a[3];
  printf("x push: x %.6e m, y/x %.12f (closed form %.12f, dev %.1e)\n", off[6 * n2 + WHIRL_DOF_X], rx, rx_ref,
         rel(rx, rx_ref));
  assert_true(fabs(off[6 * n2 + WHIRL_DOF_X] - 5e-6) <= 1e-18);
  assert_true(rel(rx, rx_ref) <= 1e-8);
  for (int d = 0; d < 2; d++) /* the journals (rigid-link slaves) move with the centre */
    for (long nj = n1; nj <= n3; nj += n3 - n1)
      assert_true(fabs(off[6 * nj + d] - off[6 * n2 + d]) <= 1e-12 * 5e-6);
  assert_true(fabs(off[6 * n2 + WHIRL_DOF_TX]) <= 1e-12 * 5e-6 / A && fabs(off[6 * n2 + WHIRL_DOF_TY]) <= 1e-12 * 5e-6 / A);

  /* y push: d_x/d_y = -a_uv/a_uu */
  double *offy = calloc(sys->n_full, sizeof *offy);
  whirl_offset py = {(size_t)n2, WHIRL_DOF_Y, 5e-6};
  assert_int_equal(whirl_transient_static_offset_at(sys, OMEGA, &py, 1, offy, &err), WHIRL_OK);
  const double ry = offy[6 * n2 + WHIRL_DOF_X] / offy[6 * n2 + WHIRL_DOF_Y], ry_ref = -a[1] / a[0];
  printf("y push: x/y %.12f (closed form %.12f, dev %.1e)\n", ry, ry_ref, rel(ry, ry_ref));
  assert_true(rel(ry, ry_ref) <= 1e-8);

  /* x and y pushed together: both listed DOFs take exactly their values.
   * Linear superposition of the two unit-load shapes solves
   * [1 ry; rx 1] (ax, ay) = (X, Y) in closed form with rx, ry above. */
  {
    double *offxy = calloc(sys->n_full, sizeof *offxy);
    whirl_offset pxy[2] = {{(size_t)n2, WHIRL_DOF_X, 5e-6}, {(size_t)n2, WHIRL_DOF_Y, -3e-6}};
    assert_int_equal(whirl_transient_static_offset_at(sys, OMEGA, pxy, 2, offxy, &err), WHIRL_OK);
    printf("x and y push: x %.9e m, y %.9e m (prescribed 5e-6, -3e-6)\n", offxy[6 * n2 + WHIRL_DOF_X],
           offxy[6 * n2 + WHIRL_DOF_Y]);
    assert_true(fabs(offxy[6 * n2 + WHIRL_DOF_X] - 5e-6) <= 1e-12 * 5e-6);
    assert_true(fabs(offxy[6 * n2 + WHIRL_DOF_Y] + 3e-6) <= 1e-12 * 5e-6);
    /* the shape is the combination of the single pushes' shapes */
    double det = 1.0 - rx_ref * ry_ref, ax = (5e-6 - ry_ref * -3e-6) / det, ay = (-3e-6 - rx_ref * 5e-6) / det;
    double tx_xy = offxy[6 * n2 + WHIRL_DOF_TX];
    double tx_ref = ax / 5e-6 * off[6 * n2 + WHIRL_DOF_TX] + ay / 5e-6 * offy[6 * n2 + WHIRL_DOF_TX];
    assert_true(fabs(tx_xy - tx_ref) <= 1e-9 * 5e-6 / A + 1e-12 * fabs(tx_ref));
    /* the same DOF twice is not a push */
    whirl_offset twice[2] = {{(size_t)n2, WHIRL_DOF_X, 5e-6}, {(size_t)n2, WHIRL_DOF_X, 1e-6}};
    memset(offxy, 0, sys->n_full * sizeof *offxy);
    assert_int_equal(whirl_transient_static_offset_at(sys, OMEGA, twice, 2, offxy, &err), WHIRL_ESINGULAR);
    printf("same DOF twice: %s\n", err.message);
    free(offxy);
  }

  /* tilt push about y: θx/θy = a_vu/a_vv, journals at ±A θ */
  double *offt = calloc(sys->n_full, sizeof *offt);
  whirl_offset pt = {(size_t)n2, WHIRL_DOF_TY, 2e-5};
  assert_int_equal(whirl_transient_static_offset_at(sys, OMEGA, &pt, 1, offt, &err), WHIRL_OK);
  const double ty = offt[6 * n2 + WHIRL_DOF_TY], tx = offt[6 * n2 + WHIRL_DOF_TX], rt_ref = a[2] / a[3];
  printf("tilt push: thx/thy %.12f (closed form %.12f, dev %.1e); journal B x %.6e m (A thy %.6e)\n", tx / ty, rt_ref,
         rel(tx / ty, rt_ref), offt[6 * n3 + WHIRL_DOF_X], A * ty);
  assert_true(rel(tx / ty, rt_ref) <= 1e-8);
  assert_true(fabs(offt[6 * n3 + WHIRL_DOF_X] - A * ty) <= 1e-12 * A * ty);
  assert_true(fabs(offt[6 * n1 + WHIRL_DOF_X] + A * ty) <= 1e-12 * A * ty);
  assert_true(fabs(offt[6 * n3 + WHIRL_DOF_Y] + A * tx) <= 1e-12 * A * fabs(ty));
  assert_true(fabs(offt[6 * n2 + WHIRL_DOF_X]) <= 1e-12 * A * ty && fabs(offt[6 * n2 + WHIRL_DOF_Y]) <= 1e-12 * A * ty);

  /* the transient at speed starts from the operating point plus the x push */
  whirl_transient_opts o = whirl_transient_opts_default();
  o.t_end = 2e-3;
  o.dt_out = 1e-4;
  o.speed0 = OMEGA;
  o.spin = WHIRL_SPIN_PRESCRIBED;
  o.q_offset = off;
  size_t probe = (size_t)n2;
  o.probes = &probe;
  o.n_probes = 1;
  whirl_trajectory *tr = NULL;
  assert_int_equal(tt_run(sys, &o, &tr), WHIRL_OK);
  for (int d = 0; d < 2; d++) {
    const double want = op->q[6 * n2 + d] + off[6 * n2 + d];
    printf("start %c: %.9e m (operating point + push %.9e m)\n", "xy"[d], tt_q(tr, 0, 0, d), want);
    assert_true(fabs(tt_q(tr, 0, 0, d) - want) <= 1e-12 * C);
    assert_true(fabs(tr->q_operating[d] - op->q[6 * n2 + d]) <= 1e-12 * C);
  }
  /* and moves: released from the push, the centre accelerates back */
  assert_true(fabs(tt_q(tr, tr->n_samples - 1, 0, WHIRL_DOF_X) - tt_q(tr, 0, 0, WHIRL_DOF_X)) > 1e-3 * 5e-6);
  tt_print_stats("offset run", tr);
  whirl_trajectory_free(tr);
  free(off);
  free(offy);
  free(offt);
  whirl_static_result_free(op);
  whirl_system_free(sys);
  whirl_model_free(md);
}

static void test_bad_arguments(void **state) {
  (void)state;
  whirl_model *md = load();
  whirl_system *sys = tt_assemble(md);
  assert_non_null(sys);
  whirl_error err;
  double *off = calloc(sys->n_full, sizeof *off);
  whirl_offset p = {1, WHIRL_DOF_X, 5e-6};
  assert_int_equal(whirl_transient_static_offset_at(sys, NAN, &p, 1, off, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_transient_static_offset_at(NULL, OMEGA, &p, 1, off, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_transient_static_offset_at(sys, OMEGA, NULL, 1, off, &err), WHIRL_EINVAL);
  whirl_offset bad = {1, 7, 5e-6};
  assert_int_equal(whirl_transient_static_offset_at(sys, OMEGA, &bad, 1, off, &err), WHIRL_EINVAL);
  for (size_t i = 0; i < sys->n_full; i++) assert_true(off[i] == 0.0);
  free(off);
  whirl_system_free(sys);
  whirl_model_free(md);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_offset_at_speed), cmocka_unit_test(test_bad_arguments)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
