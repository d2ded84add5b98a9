/* Tabulated magnet-stack force (include/whirl/magnet_table.h).
 *
 * Independent references:
 *   - the direct stack evaluation (whirl_magnet_stack_eval, circular rings:
 *     itself verified against a 4-D quadrature and a Hankel-transform
 *     integral in test_magnet_ring.c) at random points of the envelope, at
 *     random angles, i.e. without the axisymmetry the table assumes;
 *   - Laplace / Earnshaw: the force of static magnets in free space is the
 *     gradient of a harmonic potential, so trace(dF/du) = 0 (test_magnet_ring.c
 *     checks it for the direct stiffness); the table's Jacobian must satisfy it
 *     to its interpolation accuracy;
 *   - central differences of the table itself for its Jacobian (consistency:
 *     the Jacobian the transient's Newton iteration uses is the derivative of
 *     the force it integrates);
 *   - symmetry: F_x = F_y = 0 exactly at r = 0;
 *   - the envelope boundary: no value outside; the element falls back to the
 *     direct force (bit for bit) or raises an event at r = r_max, located by
 *     the transient's root finding (a mass on the bearing thrown outwards).
 *
 * Geometry: the seed-001 bearings (../shared/reference/seed-001-magnetic-rotor.md):
 * rotor rings 29.5/24.5 mm, stator 37/32 mm, 2 mm high, Br 1.2 T, same
 * direction, rotor stack 1 mm above the stator stack, 2 + 2 and 4 + 4 rings. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "transient_test_util.h"
#include "whirl/magnet_table.h"
#include "whirl/nl_elements.h"

static whirl_magnet_stack_spec seed_spec(int n) {
  whirl_magnet_stack_spec s = {{29.5e-3, 24.5e-3, 2e-3}, {37e-3, 32e-3, 2e-3}, n, 0.0, 1.2, 0, 1e-3, NULL, 0.0};
  return s;
}

static whirl_magnet_table *build(const whirl_magnet_stack_spec *s, const whirl_magnet_table_opts *o) {
  whirl_magnet_table *t = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_status st = whirl_magnet_table_build(s, o, &t, &err);
  if (st) fprintf(stderr, "table: %s\n", err.message);
  assert_int_equal(st, WHIRL_OK);
  return t;
}

/* Deterministic uniform numbers in [0, 1) (64-bit LCG, Knuth MMIX). */
static double uniform(uint64_t *state) {
  *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*state >> 11) * 0x1.0p-53;
}

/* Random points (r, θ, z) of the envelope against the direct force: each
 * component within tol of its envelope scale, for both bearings and two
 * requested accuracies. */
static void test_table_vs_direct(void **state) {
  (void)state;
  const double tols[2] = {1e-4, 1e-6};
  for (int nb = 2; nb <= 4; nb += 2)
    for (int k = 0; k < 2; k++) {
      whirl_magnet_stack_spec s = seed_spec(nb);
      whirl_magnet_table_opts o = whirl_magnet_table_opts_default();
      o.tol = tols[k];
      whirl_magnet_table *t = build(&s, &o);
      const whirl_magnet_table_info *in = whirl_magnet_table_get_info(t);
      assert_true(in->err <= o.tol);
      assert_true(fabs(in->r_max - 1.25e-3) < 1e-15); /* default: the radial gap */
      uint64_t rng = 12345u + (uint64_t)(10 * nb + k);
      double worst = 0.0, worst_vec = 0.0;
      for (int p = 0; p < 60; p++) {
        double r = in->r_max * sqrt(uniform(&rng)), th = 2 * 3.14159265358979323846 * uniform(&rng);
        double z = in->z_min + (in->z_max - in->z_min) * uniform(&rng);
        double d[3] = {r * cos(th), r * sin(th), z}, f[3];
        assert_int_equal(whirl_magnet_table_eval(t, d, f, NULL), 0);
        whirl_magnet_eval ev;
        whirl_error err;
        assert_int_equal(whirl_magnet_stack_eval(&s, d, WHIRL_MAGNET_FORCE, &ev, &err), WHIRL_OK);
        double er = hypot(f[0] - ev.f[0], f[1] - ev.f[1]) / in->s_fr, ez = fabs(f[2] - ev.f[2]) / in->s_fz;
        worst = fmax(worst, fmax(er, ez));
        double nf = sqrt(ev.f[0] * ev.f[0] + ev.f[1] * ev.f[1] + ev.f[2] * ev.f[2]);
        worst_vec = fmax(worst_vec, sqrt(pow(f[0] - ev.f[0], 2) + pow(f[1] - ev.f[1], 2) + pow(f[2] - ev.f[2], 2)) / nf);
      }
      printf("  %d+%d rings, tol %.0e: %d x %d intervals over r <= %.4g mm, z %+.3g..%+.3g mm; measured at the "
             "midpoints %.3g (F_r %.3g, F_z %.3g, stiffness %.3g); 60 random points: %.3g (bound %.0e), "
             "|dF|/|F| %.3g; %ld direct evaluations\n",
             nb, nb, o.tol, in->n_r, in->n_z, 1e3 * in->r_max, 1e3 * in->z_min, 1e3 * in->z_max, in->err,
             in->err_fr, in->err_fz, in->err_k, worst, o.tol, worst_vec, in->n_direct);
      assert_true(worst <= o.tol);
      whirl_magnet_table_free(t);
    }
}

/* Jacobian against central differences of the table; trace ≈ 0 (Laplace). */
static void test_table_jacobian(void **state) {
  (void)state;
  whirl_magnet_stack_spec s = seed_spec(4);
  whirl_magnet_table *t = build(&s, NULL);
  const whirl_magnet_table_info *in = whirl_magnet_table_get_info(t);
  uint64_t rng = 777u;
  double worst = 0.0, worst_trace = 0.0, kscale = 0.0;
  for (int p = 0; p < 200; p++) {
    /* keep the difference points inside the envelope */
    double r = (in->r_max - 2e-8) * sqrt(uniform(&rng)), th = 2 * 3.14159265358979323846 * uniform(&rng);
    double z = in->z_min + 2e-8 + (in->z_max - in->z_min - 4e-8) * uniform(&rng);
    if (p == 0) r = 0.0; /* the axis */
    if (p == 1) r = 3e-9; /* next to it: the differences straddle r = 0 */
    double d[3] = {r * cos(th), r * sin(th), z}, f[3], J[9];
    assert_int_equal(whirl_magnet_table_eval(t, d, f, J), 0);
    const double h = 1e-8; /* [m]: truncation ~ h² F''' ~ 1e-7 N/m, rounding ~ eps F / h ~ 1e-7 N/m */
    double jd[9];
    for (int j = 0; j < 3; j++) {
      double dp[3] = {d[0], d[1], d[2]}, dm[3] = {d[0], d[1], d[2]}, fp[3], fm[3];
      dp[j] += h;
      dm[j] -= h;
      assert_int_equal(whirl_magnet_table_eval(t, dp, fp, NULL), 0);
      assert_int_equal(whirl_magnet_table_eval(t, dm, fm, NULL), 0);
      for (int i = 0; i < 3; i++) jd[3 * i + j] = (fp[i] - fm[i]) / (2 * h);
    }
    for (int q = 0; q < 9; q++) {
      worst = fmax(worst, fabs(J[q] - jd[q]));
      kscale = fmax(kscale, fabs(J[q]));
    }
    worst_trace = fmax(worst_trace, fabs(J[0] + J[4] + J[8]));
  }
  printf("  Jacobian vs central differences of the table: max %.3g N/m (%.3g of max |K| = %.4g N/m); "
         "|trace| max %.3g N/m (%.3g of max |K|; table stiffness error %.3g)\n",
         worst, worst / kscale, kscale, worst_trace, worst_trace / kscale, in->err_k);
  assert_true(worst <= 1e-6 * kscale);
  /* Laplace holds for the direct stiffness to 1e-6 of kzz (README); the
   * table's Jacobian adds its own stiffness error, measured at the centres */
  assert_true(worst_trace <= 3.0 * fmax(in->err_k, 1e-6) * kscale);
  whirl_magnet_table_free(t);
}

/* r = 0: no radial force, exactly; the axial force and the isotropic radial
 * stiffness agree with the direct values. */
static void test_table_axis(void **state) {
  (void)state;
  whirl_magnet_stack_spec s = seed_spec(2);
  whirl_magnet_table *t = build(&s, NULL);
  const whirl_magnet_table_info *in = whirl_magnet_table_get_info(t);
  for (int k = 0; k <= 4; k++) {
    double z = in->z_min + 0.25 * k * (in->z_max - in->z_min);
    double d[3] = {0.0, 0.0, z}, f[3], J[9];
    assert_int_equal(whirl_magnet_table_eval(t, d, f, J), 0);
    assert_true(f[0] == 0.0 && f[1] == 0.0);
    assert_true(J[1] == 0.0 && J[3] == 0.0 && J[2] == 0.0 && J[5] == 0.0 && J[6] == 0.0 && J[7] == 0.0);
    assert_true(J[0] == J[4]);
    whirl_magnet_eval ev;
    whirl_error err;
    assert_int_equal(whirl_magnet_stack_eval(&s, d, WHIRL_MAGNET_STIFFNESS, &ev, &err), WHIRL_OK);
    /* nodes carry the exact data (grid nodes at z_min, z_max; the others between) */
    assert_true(fabs(f[2] - ev.f[2]) <= in->tol * in->s_fz);
    assert_true(fabs(-J[0] - ev.K[0]) <= 1e-4 * fabs(ev.K[0]));
  }
  whirl_magnet_table_free(t);
}

/* Outside the envelope: no value, margin < 0; bad options; square rings. */
static void test_table_outside_and_errors(void **state) {
  (void)state;
  whirl_magnet_stack_spec s = seed_spec(2);
  whirl_magnet_table_opts o = whirl_magnet_table_opts_default();
  o.tol = 1e-4;
  o.r_max = 0.5e-3;
  o.z_min = -1e-4;
  o.z_max = 2e-4;
  whirl_magnet_table *t = build(&s, &o);
  double f[3] = {7, 7, 7}, J[9];
  const double out_pts[4][3] = {{0.4e-3, 0.31e-3, 0.0}, {0.0, 0.0, -1.01e-4}, {0.1e-3, 0.0, 2.01e-4}, {NAN, 0.0, 0.0}};
  for (int k = 0; k < 4; k++) {
    assert_int_equal(whirl_magnet_table_eval(t, out_pts[k], f, J), 1);
    assert_true(f[0] == 7 && f[2] == 7); /* nothing written */
    if (k < 3) assert_true(whirl_magnet_table_margin(t, out_pts[k]) < 0.0);
  }
  const double in_pt[3] = {0.3e-3, 0.4e-3, 2e-4}; /* on the boundary: inside */
  assert_int_equal(whirl_magnet_table_eval(t, in_pt, f, J), 0);
  assert_true(fabs(whirl_magnet_table_margin(t, in_pt)) < 1e-18);
  whirl_magnet_table_free(t);

  whirl_error err;
  whirl_magnet_table *bad = NULL;
  whirl_magnet_stack_spec sq = s;
  sq.model = whirl_magnet_ring_square;
  assert_int_equal(whirl_magnet_table_build(&sq, NULL, &bad, &err), WHIRL_EUNSUPPORTED);
  assert_null(bad);
  o = whirl_magnet_table_opts_default();
  o.tol = 1e-12; /* below 10 x the stack's own accuracy */
  assert_int_equal(whirl_magnet_table_build(&s, &o, &bad, &err), WHIRL_EINVAL);
  o = whirl_magnet_table_opts_default();
  o.r_max = 1.5e-3; /* past contact (gap 1.25 mm): rings would intersect */
  o.tol = 1e-3;
  assert_int_equal(whirl_magnet_table_build(&s, &o, &bad, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "cannot be evaluated"));
  o = whirl_magnet_table_opts_default();
  o.z_min = 1e-4;
  o.z_max = -1e-4;
  assert_int_equal(whirl_magnet_table_build(&s, &o, &bad, &err), WHIRL_EINVAL);
  o = whirl_magnet_table_opts_default();
  o.n_r = 1;
  assert_int_equal(whirl_magnet_table_build(&s, &o, &bad, &err), WHIRL_EINVAL);
  assert_null(bad);
}

/* A point mass (m = 0.3 kg, free laterally, held axially) on a 2+2 bearing. */
static whirl_system *mass_on_bearing(whirl_model **md_out) {
  tt_rigid rr = {.m = 0.3, .Jt = 1e-4, .Jp = 1e-4, .kzz = 1e7, .ktt = 1e3};
  whirl_model *md = tt_rigid_model(&rr);
  whirl_magnet_bearing mb = {.node = 0, .to = WHIRL_GROUND, .rings = 2, .rotor_od = 29.5e-3, .rotor_id = 24.5e-3,
                             .rotor_h = 2e-3, .stator_od = 37e-3, .stator_id = 32e-3, .stator_h = 2e-3,
                             .Br = 1.2, .offset = 1e-3};
  assert_int_equal(whirl_model_add_magnet_bearing(md, &mb, NULL), WHIRL_OK);
  whirl_system *sys = tt_assemble(md);
  assert_non_null(sys);
  assert_int_equal(sys->n_nl, 1);
  *md_out = md;
  return sys;
}

/* The element: fallback gives the direct force bit for bit and is counted;
 * the EVENT policy stops a transient where the orbit crosses r_max. */
static void test_element_outside(void **state) {
  (void)state;
  whirl_model *md = NULL;
  whirl_system *sys = mass_on_bearing(&md);
  whirl_nl_element *e = &sys->nl[0];
  whirl_error err;
  whirl_magnet_table_opts o = whirl_magnet_table_opts_default();
  o.r_max = 0.5e-3;
  whirl_magnet_table_info info;
  assert_int_equal(whirl_nl_magnet_stack_set_table(e, &o, &info, &err), WHIRL_OK);
  assert_non_null(whirl_nl_magnet_stack_table(e));
  assert_true(info.err <= WHIRL_MAGNET_TABLE_DEFAULT_TOL);

  /* outside (r = 0.6 mm): the direct force, exactly */
  double q[6] = {0.6e-3, 0.0, 1e-5, 0, 0, 0}, qd[6] = {0}, f[6], J[36];
  whirl_nl_point pt = {.q = q, .qd = qd};
  assert_int_equal(e->type->force(e->params, &pt, f, J, NULL, &err), WHIRL_OK);
  whirl_magnet_stack_spec s = seed_spec(2);
  whirl_magnet_eval ev;
  assert_int_equal(whirl_magnet_stack_eval(&s, q, WHIRL_MAGNET_STIFFNESS, &ev, &err), WHIRL_OK);
  for (int d = 0; d < 3; d++) assert_true(f[d] == ev.f[d]);
  assert_int_equal(whirl_nl_magnet_stack_table_fallbacks(e), 1);
  const char *what = NULL;
  assert_true(e->type->margin(e->params, &pt, &what) > 0.0); /* fallback policy: only contact counts */
  assert_non_null(strstr(what, "contact"));
  /* inside: table values, no new fallback */
  q[0] = 0.3e-3;
  assert_int_equal(e->type->force(e->params, &pt, f, J, NULL, &err), WHIRL_OK);
  assert_int_equal(whirl_nl_magnet_stack_table_fallbacks(e), 1);

  /* thrown outwards from the operating point at 0.1 m/s: amplitude ~ v / ω =
   * 0.1 / sqrt(7270 / 0.3) ≈ 0.64 mm > r_max: the event at r = r_max */
  o.outside = WHIRL_MAGNET_TABLE_EVENT;
  assert_int_equal(whirl_nl_magnet_stack_set_table(e, &o, NULL, &err), WHIRL_OK);
  whirl_transient_opts to = whirl_transient_opts_default();
  to.t_end = 0.05;
  to.dt_out = 1e-4;
  to.spin = WHIRL_SPIN_PRESCRIBED;
  double *v0 = tt_full(sys, 0, WHIRL_DOF_X, 0.1);
  to.qd_init = v0;
  whirl_trajectory *tr = NULL;
  assert_int_equal(tt_run(sys, &to, &tr), WHIRL_OK);
  assert_int_equal(tr->event.kind, WHIRL_EVENT_ELEMENT);
  assert_non_null(strstr(tr->event.what, "magnet-table envelope"));
  size_t last = tr->n_samples - 1;
  double r_end = hypot(tt_q(tr, last, 0, WHIRL_DOF_X), tt_q(tr, last, 0, WHIRL_DOF_Y));
  printf("  event '%s' at t = %.6g s, r = %.9g mm (r_max 0.5 mm); fallbacks %ld\n", tr->event.what, tr->event.t,
         1e3 * r_end, whirl_nl_magnet_stack_table_fallbacks(e));
  assert_true(fabs(r_end - 0.5e-3) < 1e-6 * 0.5e-3);
  /* a quarter period of ω ≈ 156 rad/s is 10 ms: the crossing comes before it */
  assert_true(tr->event.t > 1e-3 && tr->event.t < 10.1e-3);
  whirl_trajectory_free(tr);
  tr = NULL;

  /* fallback policy: the same run goes on past r_max, on direct evaluations */
  o.outside = WHIRL_MAGNET_TABLE_FALLBACK;
  assert_int_equal(whirl_nl_magnet_stack_set_table(e, &o, NULL, &err), WHIRL_OK);
  to.t_end = 0.02;
  assert_int_equal(tt_run(sys, &to, &tr), WHIRL_OK);
  assert_int_equal(tr->event.kind, WHIRL_EVENT_NONE);
  assert_true(whirl_nl_magnet_stack_table_fallbacks(e) > 0);
  whirl_trajectory_free(tr);

  /* removing the table: direct again; a non-magnet element is refused */
  assert_int_equal(whirl_nl_magnet_stack_set_table(e, NULL, NULL, &err), WHIRL_OK);
  assert_null(whirl_nl_magnet_stack_table(e));
  static const whirl_nl_type not_a_magnet = {"not_a_magnet", NULL, NULL, NULL, NULL, NULL};
  whirl_nl_element other = *e;
  other.type = &not_a_magnet;
  assert_int_equal(whirl_nl_magnet_stack_set_table(&other, &o, NULL, &err), WHIRL_EINVAL);
  free(v0);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* Rayleigh β multiplies the model's own stiffness in both readings: here
 * that is the axial and tilt bearing only, so the lateral oscillation on the
 * magnets stays undamped (closed form: x0 cos ωt, amplitude x0) with and
 * without opts.linearize.  (Before the linearised run took β times its K
 * with the magnets' stiffness in it and decayed as exp(-β ω² t / 2), here
 * by a factor 11 in 0.2 s, while the nonlinear run did not.) */
static void test_rayleigh_beta_linear_vs_nonlinear(void **state) {
  (void)state;
  whirl_model *md = NULL;
  whirl_system *sys = mass_on_bearing(&md);
  whirl_error err;
  assert_int_equal(whirl_nl_magnet_stack_set_table(&sys->nl[0], NULL, NULL, &err), WHIRL_OK); /* direct */
  const double x0 = 1e-5;
  double *off = tt_full(sys, 0, WHIRL_DOF_X, x0);
  whirl_transient_opts o = whirl_transient_opts_default();
  o.t_end = 0.2;
  o.dt_out = 1e-4;
  o.spin = WHIRL_SPIN_PRESCRIBED;
  o.q_offset = off;
  o.rayleigh_beta = 1e-3;
  for (int lin = 0; lin < 2; lin++) {
    o.linearize = lin;
    whirl_trajectory *tr = NULL;
    assert_int_equal(tt_run(sys, &o, &tr), WHIRL_OK);
    double amp = 0.0; /* over the last 40 ms, > one period 2π/156 s */
    for (size_t k = 0; k < tr->n_samples; k++)
      if (tr->t[k] >= o.t_end - 0.04) amp = fmax(amp, fabs(tt_q(tr, k, 0, WHIRL_DOF_X) - tr->q_operating[WHIRL_DOF_X]));
    printf("  beta = 1 ms, %s: lateral amplitude after 0.2 s %.6g x0 (undamped: 1)\n", lin ? "linearised" : "nonlinear",
           amp / x0);
    assert_true(fabs(amp / x0 - 1.0) < 1e-3);
    whirl_trajectory_free(tr);
  }
  free(off);
  whirl_system_free(sys);
  whirl_model_free(md);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_table_vs_direct),
      cmocka_unit_test(test_table_jacobian),
      cmocka_unit_test(test_table_axis),
      cmocka_unit_test(test_table_outside_and_errors),
      cmocka_unit_test(test_element_outside),
      cmocka_unit_test(test_rayleigh_beta_linear_vs_nonlinear),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
