/* Sweeps (include/whirl/sweep.h) against closed forms:
 *  - bifurcation of a linear damped oscillator under harmonic base motion:
 *    one Poincaré point per value, equal to the steady state
 *    Y = A (k + i c ν) / (k - m ν² + i c ν) (transmissibility, e.g. Rao,
 *    Mechanical Vibrations, 5th ed., §3.6.2) at the strobe phase;
 *  - its largest Lyapunov exponent = -ζ ω_n (the decay rate of the free
 *    response of a linear damped oscillator, for which every tangent
 *    vector decays at that rate);
 *  - the wandering-trajectories criterion (seed 000 eq. 29) on hand-made
 *    pairs, and "not chaotic" for the linear oscillator;
 *  - serial vs OpenMP identity, point text round trip, bad options. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "whirl/sweep.h"

/* Unit mass on k = 1 N/m, c = 2 ζ sqrt(k m) (ζ = 0.05) to a moving ground
 * u_y = A sin(ν t), ν = 0.8 rad/s: ω_n = 1 rad/s.  (Dimensionless numbers
 * keep the runs short: 64 periods in 500 s.) */
#define OSC_M 1.0
#define OSC_K 1.0
#define OSC_ZETA 0.05
#define OSC_NU 0.8

static whirl_model *oscillator(double A) {
  whirl_model *md = whirl_model_new("sweep-test");
  whirl_node nd = {.id = 7, .z = 0.0};
  whirl_mass ms = {.node = 0, .m = OSC_M};
  double c = 2.0 * OSC_ZETA * sqrt(OSC_K * OSC_M);
  whirl_bearing b = {.node = 0, .to = WHIRL_GROUND, .kxx = OSC_K, .kyy = OSC_K, .cxx = c, .cyy = c, .kzz = 4.0};
  whirl_model_add_node(md, &nd, NULL);
  whirl_model_add_mass(md, &ms, NULL);
  whirl_model_add_bearing(md, &b, NULL);
  md->base_motion.present = 1;
  md->base_motion.amp[WHIRL_DOF_Y] = A;
  md->base_motion.freq = OSC_NU;
  whirl_error err;
  assert_int_equal(whirl_model_validate(md, &err), WHIRL_OK);
  return md;
}

static whirl_sweep_opts bif_opts(size_t n) {
  whirl_sweep_opts o = whirl_sweep_opts_default();
  snprintf(o.p1.path, sizeof o.p1.path, "base_motion.y");
  o.p1.from = 0.0;
  o.p1.to = 8e-4;
  o.p1.n = n;
  o.t_end = 500.0;
  o.discard = 0.7;
  o.samples_per_period = 8;
  o.coord = WHIRL_SWEEP_COORD_Y;
  o.rtol = 1e-9;
  o.threads = 1;
  return o;
}

static whirl_sweep *run(const whirl_model *md, const whirl_sweep_opts *o) {
  whirl_sweep *sw = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_status s = whirl_sweep_new(o, &sw, &err);
  if (!s) s = whirl_sweep_run(md, o, sw, &err);
  if (s) fprintf(stderr, "sweep: %s\n", err.message);
  assert_int_equal(s, WHIRL_OK);
  return sw;
}

/* Steady state y = Im(Y e^{i(ν t)}) sampled at ν t = ψ (mod 2π). */
static void closed_form(double A, double psi, double *y, double *vy) {
  double c = 2.0 * OSC_ZETA * sqrt(OSC_K * OSC_M), nu = OSC_NU;
  double nr = OSC_K, ni = c * nu, dr = OSC_K - OSC_M * nu * nu, di = c * nu;
  double den = dr * dr + di * di;
  double yr = A * (nr * dr + ni * di) / den, yi = A * (ni * dr - nr * di) / den; /* Y = A (n / d) */
  double er = cos(psi), ei = sin(psi);
  *y = yr * ei + yi * er;         /* Im(Y e^{iψ}) */
  *vy = nu * (yr * er - yi * ei); /* d/dt: Im(i ν Y e^{iψ}) = ν Re(Y e^{iψ}) */
}

static void check_bifurcation(double psi) {
  whirl_model *md = oscillator(0.0);
  whirl_sweep_opts o = bif_opts(5);
  o.strobe_phase = psi;
  whirl_sweep *sw = run(md, &o);
  assert_int_equal(sw->n1, 5);
  assert_int_equal(sw->stats.n_ok, 5);
  double worst = 0.0;
  for (size_t i = 0; i < sw->n1; i++) {
    const whirl_sweep_point *p = &sw->pt[i];
    double A = 8e-4 * (double)i / 4.0, y, vy;
    closed_form(A, psi, &y, &vy);
    assert_true(p->n_sec > 10);
    /* every kept section point is the same steady-state point: period 1.
     * Bound: 100 rtol per period over 64 periods (docs/transient.md) plus
     * the decayed start transient e^{-ζ ω t1} = 2.5e-8, relative to |Y|. */
    double bound = 1e-9 * 100 * 64 + 3e-8;

    double scale = A > 0 ? hypot(y, vy / OSC_NU) : 1.0;
    for (size_t k = 0; k < p->n_sec; k++) {
      double ey = fabs(p->sec[4 * k + 1] - y), ev = fabs(p->sec[4 * k + 3] - vy) / OSC_NU;
      double e = fmax(ey, ev) / scale;
      if (A == 0.0) e = fmax(fabs(p->sec[4 * k + 1]), fabs(p->sec[4 * k + 3]));
      worst = fmax(worst, e);
      assert_true(e <= (A == 0.0 ? 1e-15 : bound));
      assert_true(fabs(p->sec[4 * k + 0]) < 1e-15); /* x is not excited */
    }
  }
  printf("bifurcation, strobe phase %.3f rad: worst relative error %.2e (bound %.2e)\n", psi, worst,
         1e-9 * 100 * 64 + 3e-8);
  whirl_sweep_free(sw);
  whirl_model_free(md);
}

static void test_bifurcation_linear(void **state) {
  (void)state;
  check_bifurcation(0.0);
  check_bifurcation(1.234);
}

/* λ = -ζ ω_n.  For ω_n = 1 the state norm sqrt(q² + v²) of the free decay
 * varies by at most a factor 1 ± ζ within a cycle about C e^{-ζ t}, so the
 * estimate over a span S is within 2ζ/S: 5e-4 for S = 200 s. */
static void test_lyapunov_linear(void **state) {
  (void)state;
  whirl_model *md = oscillator(0.0);
  whirl_system *sys = NULL;
  whirl_error err;
  assert_int_equal(whirl_system_assemble(md, &sys, &err), WHIRL_OK);
  double *off = calloc(sys->n_full, sizeof *off);
  off[WHIRL_DOF_Y] = 1e-3;
  whirl_sweep_opts o = bif_opts(1);
  o.t_end = 400.0;
  o.discard = 0.5;
  o.q_offset = off;
  o.lyapunov_every = 1;
  o.lyap_d0 = 1e-7;
  o.rtol = 1e-8;
  whirl_sweep *sw = run(md, &o);
  double lam = sw->pt[0].lyapunov, want = -OSC_ZETA * 1.0;
  double bound = 2 * OSC_ZETA / (0.5 * 400.0 - 2.0 * 3.141592653589793 / OSC_NU);
  printf("lyapunov: %.6f, closed form %.6f, error %.2e (bound %.2e)\n", lam, want, fabs(lam - want), bound);
  assert_true(fabs(lam - want) <= bound);
  assert_int_equal(sw->stats.n_lyapunov, 1);
  whirl_sweep_free(sw);
  free(off);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* Internal element states carried across the Lyapunov segments.  A unit
 * mass under a magnetic control with a Bouc-Wen part that is a pure
 * integrator (beta = sigma = 0: z' = kz u'), f = -kd u' - eta kp u - (1 -
 * eta) z, is the linear system (u, u', z) with eigenvalues
 * {0, roots of s² + kd s + (eta kp + (1 - eta) kz)} = {0, -1, -3} for kd = 4,
 * eta kp = 2, (1 - eta) kz = 1: z - kz u is conserved, so a perturbation of u
 * alone keeps a constant part along the neutral direction and the largest
 * exponent is exactly 0.  Were the states reset at each restart (both runs
 * z = 0), the neutral part would be lost and the estimate fall below 0
 * (measured: -0.14 with the restart states dropped). */
static void test_lyapunov_states(void **state) {
  (void)state;
  whirl_model *md = whirl_model_new("sweep-test-states");
  whirl_node nd = {.id = 1, .z = 0.0};
  whirl_mass ms = {.node = 0, .m = 1.0};
  whirl_bearing b = {.node = 0, .to = WHIRL_GROUND, .kzz = 4.0};
  whirl_magnetic_control mc = {.node = 0, .to = WHIRL_GROUND, .kp = 4.0, .kd = 4.0, .eta = 0.5, .kz = 2.0,
                               .beta = 0.0, .sigma = 0.0, .n = 1.0};
  whirl_model_add_node(md, &nd, NULL);
  whirl_model_add_mass(md, &ms, NULL);
  whirl_model_add_bearing(md, &b, NULL);
  whirl_model_add_magnetic_control(md, &mc, NULL);
  md->base_motion.present = 1; /* amplitude 0: only its period sets the segments */
  md->base_motion.freq = OSC_NU;
  whirl_error err;
  assert_int_equal(whirl_model_validate(md, &err), WHIRL_OK);
  whirl_system *sys = NULL;
  assert_int_equal(whirl_system_assemble(md, &sys, &err), WHIRL_OK);
  assert_int_equal(whirl_system_nl_n_states(sys), 2);
  double *off = calloc(sys->n_full, sizeof *off);
  off[WHIRL_DOF_Y] = 1e-3;
  whirl_sweep_opts o = bif_opts(1);
  o.t_end = 200.0;
  o.discard = 0.5;
  o.q_offset = off;
  o.lyapunov_every = 1;
  o.lyap_d0 = 1e-7;
  o.rtol = 1e-8;
  whirl_sweep *sw = run(md, &o);
  double lam = sw->pt[0].lyapunov;
  /* the decaying parts (e^{-t}) are below 1e-40 after the discarded 100 s;
   * what is left is integration error, rtol per segment over ~16 s segments */
  printf("lyapunov with Bouc-Wen states: %.3e (exact 0; dropping the states gives < 0)\n", lam);
  assert_true(isfinite(lam));
  assert_true(fabs(lam) <= 1e-4);
  whirl_sweep_free(sw);
  free(off);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* The criterion itself on hand-made pairs. */
static void test_wandering_criterion(void **state) {
  (void)state;
  enum { N = 2000 };
  double a[N], b[N], c[N];
  for (int k = 0; k < N; k++) {
    double t = 0.01 * k;
    a[k] = sin(t);                       /* A = 1 */
    b[k] = sin(t) + 1e-3 * exp(-t);      /* converging: max |a - b| = 1e-3 < 0.1 */
    c[k] = sin(t + 0.001 * exp(0.4 * t)); /* phase runaway: the pair separates by O(1) */
  }
  double amp, div, mean;
  assert_int_equal(whirl_chaos_wandering(a, b, N, 1, 0.1, 0.0, &amp, &div, &mean), 0);
  assert_true(fabs(amp - 1.0) < 1e-4);
  assert_true(fabs(div - 1e-3) < 1e-12);
  assert_int_equal(whirl_chaos_wandering(a, c, N, 1, 0.1, 0.0, &amp, &div, &mean), 1);
  assert_true(div > 0.5);
  /* stride picks every second value */
  assert_int_equal(whirl_chaos_wandering(a, b, N / 2, 2, 0.1, 0.0, &amp, &div, NULL), 0);
  /* κ A is the threshold: div exactly 1e-3 is not above κ = 1e-3 with A = 1... */
  assert_int_equal(whirl_chaos_wandering(a, b, N, 1, 2e-3, 0.0, &amp, &div, NULL), 0);
  assert_int_equal(whirl_chaos_wandering(a, b, N, 1, 5e-4, 0.0, &amp, &div, NULL), 1);
  /* a coordinate left at rest: both runs are integration noise of the size
   * of atol (1e-12), uncorrelated, so |x - x~| ~ A_x and the bare criterion
   * calls it chaotic (seen on seed 000's x); the noise floor
   * 10 (rtol (|mean| + 2 A) + atol) = 1e-11 > 2e-12 does not */
  double na[N], nb[N];
  for (int k = 0; k < N; k++) {
    na[k] = 1e-12 * sin(0.37 * k * k);
    nb[k] = 1e-12 * cos(0.91 * k * k);
  }
  assert_int_equal(whirl_chaos_wandering(na, nb, N, 1, 0.1, 0.0, &amp, &div, &mean), 1);
  double floor_ = whirl_chaos_noise_floor(amp, mean, 1e-6, 1e-12);
  assert_true(fabs(floor_ - 10.0 * (1e-6 * (fabs(mean) + 2.0 * amp) + 1e-12)) < 1e-25);
  assert_int_equal(whirl_chaos_wandering(na, nb, N, 1, 0.1, floor_, &amp, &div, &mean), 0);
  /* and a real separation of order one is far above any floor */
  assert_int_equal(whirl_chaos_wandering(a, c, N, 1, 0.1, whirl_chaos_noise_floor(1.0, 0.0, 1e-6, 1e-12), &amp,
                                         &div, NULL), 1);
}

static void test_chaos_linear_regular(void **state) {
  (void)state;
  whirl_model *md = oscillator(0.0);
  whirl_system *sys = NULL;
  whirl_error err;
  assert_int_equal(whirl_system_assemble(md, &sys, &err), WHIRL_OK);
  double *off = calloc(sys->n_full, sizeof *off);
  off[WHIRL_DOF_X] = 1e-3;
  off[WHIRL_DOF_Y] = 1e-3;
  whirl_sweep_opts o = bif_opts(3);
  o.kind = WHIRL_SWEEP_CHAOS;
  snprintf(o.p2.path, sizeof o.p2.path, "frequency");
  o.p2.from = 0.5;
  o.p2.to = 1.5;
  o.p2.n = 3;
  o.t_end = 200;
  o.discard = 2.0 / 3.0;
  o.rtol = 1e-7;
  o.q_offset = off;
  o.perturb_rel = 0.005;
  whirl_sweep *sw = run(md, &o);
  assert_int_equal(sw->stats.n_ok, 9);
  assert_int_equal(sw->stats.n_chaotic, 0);
  for (size_t k = 0; k < 9; k++) {
    const whirl_sweep_point *p = &sw->pt[k];
    /* the two runs differ only by 0.005 of the free decay from 1e-3 m
     * (amplitude 1e-3 / sqrt(1 - ζ²)), decayed by e^{-ζ t1} at t1 = 2/3 of
     * the whole periods in 200 s, plus the integration error of each run
     * (100 rtol per period, docs/transient.md) on the forced amplitude */
    double Te = 2.0 * 3.141592653589793 / p->p2, nper = floor(200.0 / Te + 1e-9), t1 = 2.0 / 3.0 * nper * Te;
    double bound = 0.005 * 1e-3 / sqrt(1 - OSC_ZETA * OSC_ZETA) * exp(-OSC_ZETA * t1) + 100 * 1e-7 * nper * p->amp[1];
    printf("chaos, A = %.3g m, nu = %.3g rad/s: A_y %.3e m, div_y %.3e m, div_x %.3e m\n", p->p1, p->p2, p->amp[1],
           p->div[1], p->div[0]);
    assert_true(p->div[1] <= bound);
    assert_true(p->div[1] < o.kappa * p->amp[1]);
    assert_int_equal(p->chaotic, 0);
  }
  whirl_sweep_free(sw);
  free(off);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* Same bytes from 1 and 2 threads, and through the point text. */
static void test_threads_identity(void **state) {
  (void)state;
  whirl_model *md = oscillator(0.0);
  whirl_sweep_opts o = bif_opts(6);
  o.t_end = 60;
  o.rtol = 1e-6;
  whirl_sweep *a = run(md, &o);
  o.threads = 2;
  whirl_sweep *b = run(md, &o);
  whirl_sweep *c = NULL;
  whirl_error err;
  assert_int_equal(whirl_sweep_new(&o, &c, &err), WHIRL_OK);
  char *ja = NULL, *jb = NULL, *jc = NULL;
  for (size_t k = 0; k < 6; k++) {
    char *line = NULL;
    size_t idx = 99;
    assert_int_equal(whirl_sweep_point_format(k, &a->pt[k], &line, &err), WHIRL_OK);
    assert_int_equal(whirl_sweep_point_parse(c, line, &idx, &err), WHIRL_OK);
    assert_int_equal(idx, k);
    free(line);
  }
  c->excitation_freq = a->excitation_freq;
  c->t_end_used = a->t_end_used;
  c->probe_label = a->probe_label;
  whirl_sweep_count(c);
  assert_int_equal(whirl_sweep_to_json(a, &ja, &err), WHIRL_OK);
  assert_int_equal(whirl_sweep_to_json(b, &jb, &err), WHIRL_OK);
  assert_int_equal(whirl_sweep_to_json(c, &jc, &err), WHIRL_OK);
  assert_string_equal(ja, jb);
  assert_string_equal(ja, jc);
  free(ja);
  free(jb);
  free(jc);
  whirl_sweep_free(a);
  whirl_sweep_free(b);
  whirl_sweep_free(c);
  whirl_model_free(md);
}

static void test_bad_options(void **state) {
  (void)state;
  whirl_model *md = oscillator(1e-4);
  whirl_error err;
  whirl_sweep_opts o = bif_opts(3);
  snprintf(o.p1.path, sizeof o.p1.path, "base_motion.nope");
  assert_int_equal(whirl_sweep_check(md, &o, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "base_motion"));
  o = bif_opts(3);
  snprintf(o.p1.path, sizeof o.p1.path, "masses[0].m");
  o.p1.from = -1.0; /* a negative mass at one end */
  assert_int_not_equal(whirl_sweep_check(md, &o, &err), WHIRL_OK);
  o = bif_opts(3);
  o.discard = 1.0;
  assert_int_equal(whirl_sweep_check(md, &o, &err), WHIRL_EINVAL);
  o = bif_opts(3);
  o.t_end = 1.0; /* shorter than one period 2π/0.8 */
  whirl_sweep *sw = NULL;
  assert_int_equal(whirl_sweep_new(&o, &sw, &err), WHIRL_OK);
  assert_int_equal(whirl_sweep_run(md, &o, sw, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "period"));
  whirl_sweep_free(sw);
  o = bif_opts(3);
  o.probe = 5;
  assert_int_equal(whirl_sweep_check(md, &o, &err), WHIRL_EINVAL);
  /* malformed point lines */
  o = bif_opts(3);
  assert_int_equal(whirl_sweep_new(&o, &sw, &err), WHIRL_OK);
  size_t idx;
  assert_int_equal(whirl_sweep_point_parse(sw, "1 1 0.0004", &idx, &err), WHIRL_EPARSE);
  assert_int_equal(whirl_sweep_point_parse(sw, "7 1 0 0 0 1 1 1 1 1 1 nan 1 1 0", &idx, &err), WHIRL_EPARSE);
  assert_int_equal(whirl_sweep_point_parse(sw, "1 1 0.5 0 0 1 1 1 1 1 1 nan 1 1 0", &idx, &err), WHIRL_EPARSE);
  assert_int_equal(whirl_sweep_point_parse(sw, "0 1 0 0 0 1 1 1 1 1 1 nan 1 1 1 0 0 0", &idx, &err), WHIRL_EPARSE);
  assert_int_equal(whirl_sweep_point_parse(sw, "0 1 0 0 0 1 1 1 1 1 1 nan 1 1 0", &idx, &err), WHIRL_OK);
  whirl_sweep_free(sw);
  whirl_model_free(md);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bifurcation_linear), cmocka_unit_test(test_lyapunov_linear), cmocka_unit_test(test_lyapunov_states),
      cmocka_unit_test(test_wandering_criterion), cmocka_unit_test(test_chaos_linear_regular),
      cmocka_unit_test(test_threads_identity),   cmocka_unit_test(test_bad_options),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
