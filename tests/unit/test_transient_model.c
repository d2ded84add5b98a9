/* The model's loads in the transient (whirl_transient_opts_from_model) and
 * the static operating point at speed, against closed forms:
 *   - base motion through a spring/damper: a mass m on (k, c) to a ground
 *     moving as Y sin(ν t) settles to the amplitude
 *       X = Y √((k² + (c ν)²) / ((k - m ν²)² + (c ν)²))
 *     (displacement transmissibility, e.g. Rao, Mechanical Vibrations, §3.6);
 *   - a harmonic load F sin(ν t + φ) on a Jeffcott rotor (a disk on a massless
 *     shaft, here its lumped stiffness k and damping c) settles to
 *       x = F / √((k - m ν²)² + (c ν)²) sin(ν t + φ - ψ), tan ψ = c ν / (k - m ν²);
 *   - a rigid journal (point mass m under gravity) on a short (Ocvirk)
 *     bearing at speed ω: Newton's static eccentricity ratio against the
 *     short-bearing Sommerfeld relation S (L/D)² = (1-ε²)² / (π ε
 *     √(π² (1-ε²) + 16 ε²)), S = (R/c)² μ N / P, N = ω/2π, P = W/(L D)
 *     (inverted here by bisection), and the attitude tan ψ = π √(1-ε²) / (4ε)
 *     (Hamrock, Fundamentals of Fluid Film Lubrication, 1994, short-bearing
 *     theory). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "transient_test_util.h"
#include "whirl/static.h"

#define PI 3.14159265358979323846

/* Amplitude and phase of x(t) ≈ a sin(ν t) + b cos(ν t) over the samples with t >= t_from (least squares). */
static void fit(const whirl_trajectory *tr, int dof, double nu, double t_from, double *amp, double *phase) {
  double ss = 0, sc = 0, cc = 0, xs = 0, xc = 0;
  for (size_t k = 0; k < tr->n_samples; k++) {
    if (tr->t[k] < t_from) continue;
    const double s = sin(nu * tr->t[k]), c = cos(nu * tr->t[k]), x = tt_q(tr, k, 0, dof);
    ss += s * s;
    sc += s * c;
    cc += c * c;
    xs += x * s;
    xc += x * c;
  }
  const double det = ss * cc - sc * sc, a = (xs * cc - xc * sc) / det, b = (xc * ss - xs * sc) / det;
  *amp = hypot(a, b);
  *phase = atan2(b, a);
}

static void test_base_motion_transmissibility(void **state) {
  (void)state;
  const double m = 1.0, k = 1e4, c = 20.0, Y = 1e-4, nu = 150.0; /* ωn = 100 rad/s, ζ = 0.1 */
  tt_rigid r = {.m = m, .k = k, .c = c, .kzz = k};
  whirl_model *md = tt_rigid_model(&r);
  md->base_motion.present = 1;
  md->base_motion.amp[1] = Y; /* y */
  md->base_motion.freq = nu;
  whirl_system *sys = tt_assemble(md);
  assert_non_null(sys);
  whirl_transient_opts o = whirl_transient_opts_default();
  whirl_transient_model_loads *loads = NULL;
  whirl_error err;
  assert_int_equal(whirl_transient_opts_from_model(md, sys, &o, &loads, &err), WHIRL_OK);
  assert_non_null(o.base);
  assert_true(o.base->amp[1] == Y && o.base->freq == nu && o.base->n_bearings == 1);
  assert_null(o.force); /* no harmonic loads */
  o.spin = WHIRL_SPIN_PRESCRIBED;
  o.t_end = 2.0; /* 20 decay times 1/(ζ ωn) */
  o.dt_out = 2e-4;
  o.rtol = 1e-9;
  o.atol_q = 1e-14;
  o.atol_v = 1e-12;
  whirl_trajectory *tr = NULL;
  assert_int_equal(tt_run(sys, &o, &tr), WHIRL_OK);
  double amp, ph;
  fit(tr, WHIRL_DOF_Y, nu, 1.5, &amp, &ph);
  const double X = Y * sqrt((k * k + c * c * nu * nu) / (pow(k - m * nu * nu, 2) + c * c * nu * nu));
  printf("base motion: amplitude %.9g m, closed form %.9g m (rel. %.2e)\n", amp, X, fabs(amp - X) / X);
  assert_true(fabs(amp - X) <= 1e-5 * X);
  fit(tr, WHIRL_DOF_X, nu, 1.5, &amp, &ph);
  assert_true(amp <= 1e-9 * X);
  whirl_trajectory_free(tr);
  whirl_transient_model_loads_free(loads);
  whirl_system_free(sys);
  whirl_model_free(md);
}

static int extra_force(double t, double *f, void *ctx) {
  (void)t;
  (*(int *)ctx)++;
  (void)f;
  return 0;
}

static void test_harmonic_load_jeffcott(void **state) {
  (void)state;
  const double m = 5.0, k = 2e5, c = 100.0, F = 10.0, nu = 150.0, phi = 0.4; /* ωn = 200 rad/s, ζ = 0.05 */
  tt_rigid r = {.m = m, .k = k, .c = c, .kzz = k};
  whirl_model *md = tt_rigid_model(&r);
  whirl_harmonic_load h = {.node = 0, .f = {F, 0, 0}, .freq = nu, .phase = phi};
  assert_int_equal(whirl_model_add_harmonic_load(md, &h, NULL), WHIRL_OK);
  md->operating.present = 1;
  md->operating.speed = 123.0;
  whirl_system *sys = tt_assemble(md);
  assert_non_null(sys);
  whirl_transient_opts o = whirl_transient_opts_default();
  int calls = 0;
  o.force = extra_force; /* kept and called too */
  o.force_ctx = &calls;
  whirl_transient_model_loads *loads = NULL;
  whirl_error err;
  assert_int_equal(whirl_transient_opts_from_model(md, sys, &o, &loads, &err), WHIRL_OK);
  assert_null(o.base);
  assert_true(o.speed0 == 123.0);
  o.spin = WHIRL_SPIN_PRESCRIBED;
  o.speed0 = 0.0; /* (a point mass: the speed plays no part; override as the CLI does) */
  o.t_end = 2.5; /* 25 decay times 1/(ζ ωn) */
  o.dt_out = 2e-4;
  o.rtol = 1e-9;
  o.atol_q = 1e-14;
  o.atol_v = 1e-12;
  whirl_trajectory *tr = NULL;
  assert_int_equal(tt_run(sys, &o, &tr), WHIRL_OK);
  assert_true(calls > 0);
  double amp, ph;
  fit(tr, WHIRL_DOF_X, nu, 2.0, &amp, &ph);
  const double X = F / sqrt(pow(k - m * nu * nu, 2) + c * c * nu * nu), psi = atan2(c * nu, k - m * nu * nu);
  printf("harmonic load: amplitude %.9g m (closed form %.9g), phase %.9f rad (closed form %.9f)\n", amp, X, ph,
         phi - psi);
  assert_true(fabs(amp - X) <= 1e-5 * X);
  assert_true(fabs(remainder(ph - (phi - psi), 2 * PI)) <= 1e-5);
  whirl_trajectory_free(tr);
  whirl_transient_model_loads_free(loads);
  /* a load on a DOF nothing carries: refused with the entry's position */
  whirl_harmonic_load bad = {.node = 0, .mom = {1.0, 0, 0}, .freq = 10.0, .pos = {7, 3}};
  assert_int_equal(whirl_model_add_harmonic_load(md, &bad, NULL), WHIRL_OK);
  o = whirl_transient_opts_default();
  assert_int_equal(whirl_transient_opts_from_model(md, sys, &o, &loads, &err), WHIRL_EINVAL);
  assert_null(loads);
  assert_int_equal(err.line, 7);
  assert_non_null(strstr(err.message, "mx"));
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* ε from the short-bearing Sommerfeld relation by bisection. */
static double ocvirk_eps(double S, double LD) {
  double lo = 1e-9, hi = 1 - 1e-12;
  for (int it = 0; it < 200; it++) {
    const double e = 0.5 * (lo + hi), s2 = 1 - e * e;
    const double Se = s2 * s2 / (PI * e * sqrt(PI * PI * s2 + 16 * e * e)) / (LD * LD);
    if (Se > S) lo = e; /* S falls with ε */
    else hi = e;
  }
  return 0.5 * (lo + hi);
}

static void test_static_journal_at_speed(void **state) {
  (void)state;
  const double m = 20.0, g = 9.81, D = 0.05, L = 0.0125, c = 5e-5, mu = 0.01;
  whirl_model *md = whirl_model_new("journal-test");
  whirl_node nd = {.id = 1, .z = 0.0};
  whirl_mass ms = {.node = 0, .m = m};
  whirl_bearing bz = {.node = 0, .to = WHIRL_GROUND, .kzz = 1e6};
  whirl_journal_bearing jb = {.node = 0, .to = WHIRL_GROUND, .model = WHIRL_JOURNAL_SHORT, .D = D, .L = L, .c = c,
                              .mu = mu, .cavitation = WHIRL_CAV_PI_FILM};
  whirl_model_add_node(md, &nd, NULL);
  whirl_model_add_mass(md, &ms, NULL);
  whirl_model_add_bearing(md, &bz, NULL);
  assert_int_equal(whirl_model_add_journal_bearing(md, &jb, NULL), WHIRL_OK);
  md->gravity[1] = -g;
  whirl_system *sys = tt_assemble(md);
  assert_non_null(sys);
  assert_int_equal(sys->n_nl, 1);
  assert_string_equal(sys->nl[0].type->name, "fluid_film");
  whirl_error err;
  const double W = m * g, R = 0.5 * D;
  for (double omega = 100.0; omega < 3000.0; omega *= 2.5) {
    whirl_static_result *op = NULL;
    int it = 0;
    assert_int_equal(whirl_static_solve_nonlinear_at(sys, NULL, omega, &op, &it, &err), WHIRL_OK);
    const double S = (R / c) * (R / c) * mu * (omega / (2 * PI)) / (W / (L * D));
    const double e_ref = ocvirk_eps(S, L / D), psi_ref = atan(PI * sqrt(1 - e_ref * e_ref) / (4 * e_ref));
    const double e = hypot(op->q[0], op->q[1]) / c;
    /* attitude: from the load direction (-y) to the eccentricity, in the spin sense (+x -> +y) */
    const double psi = remainder(atan2(op->q[1], op->q[0]) + 0.5 * PI, 2 * PI);
    printf("omega %7.1f rad/s: S %.5g, eps %.12f (Ocvirk %.12f), psi %.9f (closed form %.9f), %d iterations\n", omega,
           S, e, e_ref, psi, psi_ref, it);
    assert_true(fabs(e - e_ref) <= 1e-9);
    assert_true(fabs(psi - psi_ref) <= 1e-8);
    whirl_static_result_free(op);
  }
  /* at rest the film carries nothing: no operating point */
  whirl_static_result *op = NULL;
  assert_int_not_equal(whirl_static_solve_nonlinear(sys, NULL, &op, NULL, &err), WHIRL_OK);
  whirl_system_free(sys);
  whirl_model_free(md);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_base_motion_transmissibility),
                                     cmocka_unit_test(test_harmonic_load_jeffcott),
                                     cmocka_unit_test(test_static_journal_at_speed)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
