/* Campbell diagrams: branches, critical speeds, crossings and veerings
 * against closed forms and against an independent root finder, plus the
 * argument checks and the determinism of parallel runs.
 *
 * Expected values are derived in the comments from the equations of motion
 * (gyroscopic sign convention of src/solve/modal_impl.h); none comes from
 * the program. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "../../bench/bench_models.h"
#include "modal_testsys.h"
#include "whirl/campbell.h"
#include "post/plot_impl.h"
#include "whirl/plot.h"
#include "whirl/model.h"
#include "whirl/system.h"
#include "whirl/units.h"

/* Dense QZ on these 2..12-DOF pencils is accurate to ~1e-14 relative (see
 * test_modal.c); 1e-10 leaves room for the pencil scaling. */
#define REL 1e-10

static void assert_rel(double got, double want, double rel, const char *what) {
  double tol = rel * fmax(fabs(want), 1.0);
  if (!(fabs(got - want) <= tol)) fail_msg("%s: got %.15g, want %.15g (tol %.3g)", what, got, want, tol);
}

/* One node carrying a rigid disk (m, Jt, Jp) on a bearing: lateral k, tilt
 * kθ, axial kz, torsional kr.  The bearing acts at the disk's node, so
 * translation and tilt are uncoupled: translations m x'' + k x = 0, tilts as
 * in test_modal.c (Jt θx'' + Jp Ω θy' + kθ θx = 0, ...). */
static whirl_system *disk_system(double m, double Jt, double Jp, double k, double kt, double kz,
                                 double kr) {
  whirl_model *md = whirl_model_new("<test>");
  assert_non_null(md);
  whirl_node nd = {.id = 1, .z = 0.0};
  whirl_mass ms = {.node = 0, .m = m, .Jt = Jt, .Jp = Jp};
  whirl_bearing b = {.node = 0, .to = WHIRL_GROUND, .kxx = k, .kyy = k, .ktt = kt, .kzz = kz, .ktor = kr};
  assert_int_equal(whirl_model_add_node(md, &nd, NULL), WHIRL_OK);
  assert_int_equal(whirl_model_add_mass(md, &ms, NULL), WHIRL_OK);
  assert_int_equal(whirl_model_add_bearing(md, &b, NULL), WHIRL_OK);
  whirl_error err;
  assert_int_equal(whirl_model_validate(md, &err), WHIRL_OK);
  whirl_system *sys = NULL;
  if (whirl_system_assemble(md, &sys, &err) != WHIRL_OK) fail_msg("assemble: %s", err.message);
  whirl_model_free(md);
  return sys;
}

static int cmp_pair(const void *x, const void *y) {
  double a = *(const double *)x, b = *(const double *)y;
  return (a > b) - (a < b);
}

static double *linspace(double a, double b, size_t n) {
  double *x = malloc(n * sizeof *x);
  assert_non_null(x);
  for (size_t i = 0; i < n; i++) x[i] = a + (b - a) * (double)i / (double)(n - 1);
  return x;
}

/* Solver of the closed-form tests: they run twice, with the default (FULL
 * at these sizes) and with the reduced basis (setup use_reduced), against
 * the same closed forms and tolerances. */
static whirl_campbell_solver g_solver = WHIRL_CAMPBELL_SOLVER_AUTO;
static int use_reduced(void **state) {
  (void)state;
  g_solver = WHIRL_CAMPBELL_SOLVER_REDUCED;
  return 0;
}
static int use_default(void **state) {
  (void)state;
  g_solver = WHIRL_CAMPBELL_SOLVER_AUTO;
  return 0;
}

static whirl_campbell *campbell(const whirl_system *sys, const whirl_campbell_opts *o_in) {
  whirl_campbell *c = NULL;
  whirl_error err;
  whirl_campbell_opts oo = *o_in, *o = &oo;
  if (oo.solver == WHIRL_CAMPBELL_SOLVER_AUTO) oo.solver = g_solver;
  whirl_status s = whirl_campbell_solve(sys, o, &c, &err);
  if (s == WHIRL_OK && oo.solver == WHIRL_CAMPBELL_SOLVER_REDUCED) {
    assert_int_equal(c->stats.solver, WHIRL_CAMPBELL_SOLVER_REDUCED);
    assert_true(c->stats.cert_max <= WHIRL_CAMPBELL_RB_TOL);
    if (o->n_speeds > 2) assert_true(c->stats.n_reduced_solves > 0);
  }
  if (s != WHIRL_OK) fail_msg("whirl_campbell_solve: %s", err.message);
  return c;
}

/* Branch whose whirl at the last speed is w and whose type is lateral, the
 * n-th such (0-based) in output order; aborts when missing. */
static size_t branch_with(const whirl_campbell *c, whirl_whirl_dir w, int nth) {
  for (size_t b = 0; b < c->n_branches; b++) {
    const whirl_campbell_point *p = whirl_campbell_at(c, b, c->n_speeds - 1);
    if (!isnan(p->freq_hz) && p->whirl == w && p->type == WHIRL_MODE_LATERAL && nth-- == 0) return b;
  }
  fail_msg("no %s branch", whirl_whirl_name(w));
  return 0;
}

/* Branch with whirl w at the last speed whose frequency there is nearest
 * f_hz. */
static size_t branch_near(const whirl_campbell *c, whirl_whirl_dir w, double f_hz) {
  size_t best = c->n_branches;
  double dbest = HUGE_VAL;
  for (size_t b = 0; b < c->n_branches; b++) {
    const whirl_campbell_point *p = whirl_campbell_at(c, b, c->n_speeds - 1);
    if (p->whirl == w && fabs(p->freq_hz - f_hz) < dbest) {
      dbest = fabs(p->freq_hz - f_hz);
      best = b;
    }
  }
  if (best == c->n_branches) fail_msg("no %s branch", whirl_whirl_name(w));
  return best;
}

/* Tilt roots: a forward orbit θx = cos ωt, θy = sin ωt of
 * Jt θx'' + Jp Ω θy' + kθ θx = 0 needs Jt ω² - Jp Ω ω - kθ = 0, so
 *   ω_f = [(Jp/Jt)Ω + sqrt((Jp/Jt)²Ω² + 4kθ/Jt)] / 2  (forward, rises),
 *   ω_b = [-(Jp/Jt)Ω + sqrt((Jp/Jt)²Ω² + 4kθ/Jt)] / 2 (backward, falls). */
static double tilt_forward(double Jt, double Jp, double kt, double W) {
  double g = Jp / Jt * W;
  return 0.5 * (g + sqrt(g * g + 4.0 * kt / Jt));
}
static double tilt_backward(double Jt, double Jp, double kt, double W) {
  double g = Jp / Jt * W;
  return 0.5 * (-g + sqrt(g * g + 4.0 * kt / Jt));
}

/* ---- rigid disk on a tilt spring ------------------------------------------- */

/* Jp < Jt.  Branches against the closed forms at every speed, forward rising
 * and backward falling; the 1X forward critical speed sets ω = Ω in
 * ω² - (Jp/Jt)Ωω - kθ/Jt = 0:  Ω_c = sqrt(kθ / (Jt - Jp)); the 1X backward
 * one sets ω = Ω in ω² + (Jp/Jt)Ωω - kθ/Jt = 0:  Ω_b = sqrt(kθ / (Jt + Jp)). */
static void test_tilt_disk(void **state) {
  (void)state;
  const double m = 10.0, Jt = 0.05, Jp = 0.03, kt = 2.0e4;
  /* translations, axial and torsion stiff: sqrt(1e9/10) = 1e4 rad/s and
   * sqrt(1e8/0.03) = 5.8e4 rad/s, above the tilt branches (< 2000 rad/s) */
  whirl_system *sys = disk_system(m, Jt, Jp, 1e9, kt, 1e9, 1e8);
  const size_t ns = 29; /* step 107 rad/s: neither critical speed is a sample */
  double *W = linspace(0.0, 3000.0, ns);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = W;
  o.n_speeds = ns;
  o.n_modes = 2;
  o.polish_whirl = (1u << WHIRL_WHIRL_FORWARD) | (1u << WHIRL_WHIRL_BACKWARD);
  whirl_campbell *c = campbell(sys, &o);
  assert_int_equal(c->n_branches, 2);
  size_t bf = branch_with(c, WHIRL_WHIRL_FORWARD, 0), bb = branch_with(c, WHIRL_WHIRL_BACKWARD, 0);
  for (size_t k = 0; k < c->n_speeds; k++) {
    double w = c->speed[k];
    const whirl_campbell_point *pf = whirl_campbell_at(c, bf, k), *pb = whirl_campbell_at(c, bb, k);
    assert_rel(pf->freq_hz, tilt_forward(Jt, Jp, kt, w) / (2 * WHIRL_PI), REL, "forward branch");
    assert_rel(pb->freq_hz, tilt_backward(Jt, Jp, kt, w) / (2 * WHIRL_PI), REL, "backward branch");
    /* at Ω = 0 the pair is degenerate and put into the circular basis */
    assert_int_equal(pf->whirl, WHIRL_WHIRL_FORWARD);
    assert_int_equal(pb->whirl, WHIRL_WHIRL_BACKWARD);
  }
  assert_int_equal(c->n_crossings, 0);
  assert_int_equal(c->n_veerings, 0);

  whirl_campbell_critical *cr = NULL;
  size_t ncr = 0;
  whirl_error err;
  unsigned fwd = 1u << WHIRL_WHIRL_FORWARD, bwd = 1u << WHIRL_WHIRL_BACKWARD;
  assert_int_equal(whirl_campbell_critical_speeds(c, NULL, 0, fwd, NULL, 0, 0, &cr, &ncr, &err), WHIRL_OK);
  assert_int_equal(ncr, 1);
  /* polished (regula falsi on the re-solved speeds): solver accuracy */
  assert_rel(cr[0].speed, sqrt(kt / (Jt - Jp)), 1e-9, "forward critical speed");
  assert_int_equal(cr[0].mode, bf);
  assert_int_equal(cr[0].whirl, WHIRL_WHIRL_FORWARD);
  assert_int_equal(cr[0].type, WHIRL_MODE_LATERAL);
  assert_true(cr[0].order == 1.0);
  free(cr);
  assert_int_equal(whirl_campbell_critical_speeds(c, NULL, 0, bwd, NULL, 0, 0, &cr, &ncr, &err), WHIRL_OK);
  assert_int_equal(ncr, 1);
  assert_rel(cr[0].speed, sqrt(kt / (Jt + Jp)), 1e-9, "backward critical speed");
  assert_int_equal(cr[0].mode, bb);
  free(cr);
  whirl_campbell_free(c);
  free(W);
  whirl_system_free(sys);
}

/* Jp >= Jt: ω_f > (Jp/Jt) Ω >= Ω for every Ω, so the forward branch never
 * meets 1X (no forward critical speed); the backward one still does. */
static void test_tilt_disk_no_forward_critical(void **state) {
  (void)state;
  const double Jt = 0.05, kt = 2.0e4;
  const double Jps[2] = {0.05, 0.09};
  for (int q = 0; q < 2; q++) {
    whirl_system *sys = disk_system(10.0, Jt, Jps[q], 1e9, kt, 1e9, 1e8);
    double *W = linspace(0.0, 5000.0, 26);
    whirl_campbell_opts o;
    whirl_campbell_opts_default(&o);
    o.speeds = W;
    o.n_speeds = 26;
    o.n_modes = 2;
    o.polish_whirl = (1u << WHIRL_WHIRL_FORWARD) | (1u << WHIRL_WHIRL_BACKWARD);
    whirl_campbell *c = campbell(sys, &o);
    whirl_campbell_critical *cr = NULL;
    size_t ncr = 0;
    unsigned fwd = 1u << WHIRL_WHIRL_FORWARD, bwd = 1u << WHIRL_WHIRL_BACKWARD;
    assert_int_equal(whirl_campbell_critical_speeds(c, NULL, 0, fwd, NULL, 0, 0, &cr, &ncr, NULL), WHIRL_OK);
    assert_int_equal(ncr, 0);
    free(cr);
    assert_int_equal(whirl_campbell_critical_speeds(c, NULL, 0, bwd, NULL, 0, 0, &cr, &ncr, NULL), WHIRL_OK);
    assert_int_equal(ncr, 1);
    assert_rel(cr[0].speed, sqrt(kt / (Jt + Jps[q])), 1e-9, "backward critical speed");
    free(cr);
    whirl_campbell_free(c);
    free(W);
    whirl_system_free(sys);
  }
}

/* ---- Jeffcott rotor on isotropic bearings ------------------------------------- */

/* Point mass on isotropic springs: m x'' + k x = 0 in x and y, no
 * gyroscopic term, so ω = sqrt(k/m) twice at every speed (Friswell et al.,
 * "Dynamics of Rotating Machines", CUP 2010, ch. 3).  The double eigenvalue
 * has no preferred basis; the circular basis gives one forward and one
 * backward branch.  The 1X line meets the constant forward branch at
 * Ω = sqrt(k/m): linear interpolation of the linear function f0 - Ω/2π is
 * exact, so with polishing off the error is round-off. */
static void test_jeffcott(void **state) {
  (void)state;
  const double m = 2.0, k = 1.0e6, wn = sqrt(k / m);
  whirl_system *sys = disk_system(m, 0.0, 0.0, k, 0.0, 4.0e6, 0.0); /* axial sqrt(2e6) = 1414 rad/s */
  double *W = linspace(0.0, 2000.0, 21);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = W;
  o.n_speeds = 21;
  o.n_modes = 2;
  o.polish_iter = 0;
  whirl_campbell *c = campbell(sys, &o);
  assert_int_equal(c->n_speeds, 21);
  assert_int_equal(c->stats.n_circular, 21);
  assert_int_equal(c->n_branches, 2);
  size_t bf = branch_with(c, WHIRL_WHIRL_FORWARD, 0), bb = branch_with(c, WHIRL_WHIRL_BACKWARD, 0);
  for (size_t q = 0; q < c->n_speeds; q++) {
    assert_rel(whirl_campbell_at(c, bf, q)->freq_hz, wn / (2 * WHIRL_PI), REL, "Jeffcott forward");
    assert_rel(whirl_campbell_at(c, bb, q)->freq_hz, wn / (2 * WHIRL_PI), REL, "Jeffcott backward");
    assert_int_equal(whirl_campbell_at(c, bf, q)->whirl, WHIRL_WHIRL_FORWARD);
    assert_int_equal(whirl_campbell_at(c, bb, q)->whirl, WHIRL_WHIRL_BACKWARD);
  }
  assert_int_equal(c->n_crossings, 0); /* the double eigenvalue is not a crossing */
  assert_int_equal(c->n_veerings, 0);
  whirl_campbell_critical *cr = NULL;
  size_t ncr = 0;
  assert_int_equal(whirl_campbell_critical_speeds(c, NULL, 0, 1u << WHIRL_WHIRL_FORWARD, NULL, 0, 0,
                                                  &cr, &ncr, NULL),
                   WHIRL_OK);
  assert_int_equal(ncr, 1);
  assert_rel(cr[0].speed, wn, 1e-13, "Jeffcott critical speed");
  assert_int_equal(cr[0].whirl, WHIRL_WHIRL_FORWARD);
  free(cr);
  /* 2X meets it at sqrt(k/m) / 2; a range that excludes it gives none */
  const double two = 2.0;
  assert_int_equal(whirl_campbell_critical_speeds(c, &two, 1, 1u << WHIRL_WHIRL_FORWARD, NULL, 0, 0,
                                                  &cr, &ncr, NULL),
                   WHIRL_OK);
  assert_int_equal(ncr, 1);
  assert_rel(cr[0].speed, wn / 2, 1e-13, "Jeffcott 2X critical speed");
  assert_true(cr[0].order == 2.0);
  free(cr);
  assert_int_equal(whirl_campbell_critical_speeds(c, NULL, 0, 1u << WHIRL_WHIRL_FORWARD, NULL, 800.0,
                                                  2000.0, &cr, &ncr, NULL),
                   WHIRL_OK);
  assert_int_equal(ncr, 0);
  whirl_campbell_free(c);
  free(W);
  whirl_system_free(sys);
}

/* ---- crossing: tilt branches through an uncoupled translation ----------------- */

/* The disk of test_tilt_disk on a lateral spring k with sqrt(k/m) = 300
 * rad/s, below the tilt frequency at rest (sqrt(kθ/Jt) = 632 rad/s).  The
 * bearing acts at the disk, so translation and tilt are uncoupled: the
 * translation pair stays at 300 rad/s and the backward tilt branch falls
 * through it where ω_b(Ω) = ω_t, i.e. Jt ω_t² + Jp Ω ω_t - kθ = 0:
 *     Ω_x = (kθ - Jt ω_t²) / (Jp ω_t) = (2e4 - 4500) / 9 = 1722.2 rad/s.
 * A frequency sort would swap the labels there; MAC tracking must not. */
static void test_crossing(void **state) {
  (void)state;
  const double m = 10.0, Jt = 0.05, Jp = 0.03, kt = 2.0e4, k = 9.0e5, wt = sqrt(k / m);
  const double Wx = (kt - Jt * wt * wt) / (Jp * wt);
  whirl_system *sys = disk_system(m, Jt, Jp, k, kt, 1e9, 1e8);
  double *W = linspace(0.0, 3000.0, 29);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = W;
  o.n_speeds = 29;
  o.n_modes = 4;
  whirl_campbell *c = campbell(sys, &o);
  assert_int_equal(c->n_branches, 4);
  /* at the last speed (3000 rad/s): backward tilt 200, the translation
   * pair 300, forward tilt 2000 rad/s */
  const double hz = 1.0 / (2 * WHIRL_PI);
  size_t tf = branch_near(c, WHIRL_WHIRL_FORWARD, 2000 * hz), tb = branch_near(c, WHIRL_WHIRL_BACKWARD, 200 * hz);
  size_t xf = branch_near(c, WHIRL_WHIRL_FORWARD, 300 * hz), xb = branch_near(c, WHIRL_WHIRL_BACKWARD, 300 * hz);
  assert_true(tf != xf && tb != xb);
  for (size_t q = 0; q < c->n_speeds; q++) {
    double w = c->speed[q];
    assert_rel(whirl_campbell_at(c, xf, q)->freq_hz, wt / (2 * WHIRL_PI), REL, "translation (forward)");
    assert_rel(whirl_campbell_at(c, xb, q)->freq_hz, wt / (2 * WHIRL_PI), REL, "translation (backward)");
    assert_rel(whirl_campbell_at(c, tf, q)->freq_hz, tilt_forward(Jt, Jp, kt, w) / (2 * WHIRL_PI), REL,
               "forward tilt");
    assert_rel(whirl_campbell_at(c, tb, q)->freq_hz, tilt_backward(Jt, Jp, kt, w) / (2 * WHIRL_PI), REL,
               "backward tilt");
  }
  /* the backward tilt crosses both members of the translation pair at Ω_x */
  assert_int_equal(c->n_crossings, 2);
  assert_int_equal(c->n_veerings, 0);
  for (size_t i = 0; i < 2; i++) {
    const whirl_campbell_crossing *x = &c->crossing[i];
    assert_rel(x->speed, Wx, 1e-9, "crossing speed");
    assert_rel(x->freq_hz, wt / (2 * WHIRL_PI), 1e-9, "crossing frequency");
    assert_true(x->mode[1] == tb); /* the tilt was above before the crossing */
    assert_true(x->mode[0] == xf || x->mode[0] == xb);
  }
  assert_true(c->crossing[0].mode[0] != c->crossing[1].mode[0]);
  whirl_campbell_free(c);
  free(W);
  whirl_system_free(sys);
}

/* ---- veering: the same with a weak translation-tilt coupling ------------------- */

/* Bearing offset e from the mass centre couples translation and tilt: with
 * x_b = x + e θy, y_b = y - e θx the bearing energy ½k(x_b² + y_b²) gives
 *     m x'' + k x + kc θy = 0,   m y'' + k y - kc θx = 0,
 *     Jt θx'' + Jp Ω θy' + kθ θx - kc y = 0,   Jt θy'' - Jp Ω θx' + kθ θy + kc x = 0
 * (kc = k e; the k e² tilt term is folded into kθ).  With r = x + iy and
 * ψ = θy - iθx the four equations become m r'' + k r + kc ψ = 0,
 * Jt ψ'' - i Jp Ω ψ' + kθ ψ + kc r = 0; r, ψ ∝ e^{iωt} gives
 *     (k - m ω²)(kθ - Jt ω² + Jp Ω ω) = kc²,
 * ω > 0 forward, ω = -ν < 0 backward whirl at frequency ν.  For backward
 * whirl A(ν) = k - mν² and B(ν) = kθ - Jt ν² - Jp Ω ν both decrease, so
 * A B = kc² has exactly one root below min(ω_t, ν_b) and one above
 * max(ω_t, ν_b) (ν_b the uncoupled backward tilt): the branches veer instead
 * of crossing.  Near Ω_x the 2 x 2 perturbation of the two factors,
 * A ≈ -2mω_t (ν - ω_t), B ≈ -(2Jt ω_t + Jp Ω)(ν - ν_b), gives the minimum gap
 *     Δν ≈ 2 kc / sqrt(2 m ω_t (2 Jt ω_t + Jp Ω_x)). */
static double backward_root(double m, double Jt, double Jp, double k, double kt, double kc, double W,
                            int upper) {
  double wt = sqrt(k / m), nb = tilt_backward(Jt, Jp, kt, W);
  double lo = upper ? fmax(wt, nb) : 0.0, hi = upper ? 4.0 * fmax(wt, nb) : fmin(wt, nb);
  /* h(ν) = A B - kc²: h(lo) > 0 > h(hi) for the lower root, h(lo) < 0 < h(hi) for the upper */
  for (int it = 0; it < 200; it++) {
    double nu = 0.5 * (lo + hi);
    double h = (k - m * nu * nu) * (kt - Jt * nu * nu - Jp * W * nu) - kc * kc;
    if ((h > 0.0) == !upper) lo = nu;
    else hi = nu;
  }
  return 0.5 * (lo + hi);
}

static double backward_gap(double m, double Jt, double Jp, double k, double kt, double kc, double W) {
  return backward_root(m, Jt, Jp, k, kt, kc, W, 1) - backward_root(m, Jt, Jp, k, kt, kc, W, 0);
}

static whirl_system *coupled_system(double m, double Jt, double Jp, double k, double kt, double kc) {
  const size_t live[4] = {WHIRL_DOF_X, WHIRL_DOF_Y, WHIRL_DOF_TX, WHIRL_DOF_TY};
  const double M[16] = {m, 0, 0, 0, 0, m, 0, 0, 0, 0, Jt, 0, 0, 0, 0, Jt};
  const double G[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, Jp, 0, 0, -Jp, 0};
  const double K[16] = {k, 0, 0, kc, 0, k, -kc, 0, 0, -kc, kt, 0, kc, 0, 0, kt};
  const double *mats[4] = {M, NULL, G, K};
  whirl_system *s = testsys_dense(1, 4, live, mats);
  assert_non_null(s);
  return s;
}

static void test_veering(void **state) {
  (void)state;
  const double m = 10.0, Jt = 0.05, Jp = 0.03, kt = 2.0e4, k = 9.0e5, kc = 1800.0, wt = sqrt(k / m);
  const double Wx = (kt - Jt * wt * wt) / (Jp * wt);
  /* Independent minimum: golden-section search of the exact backward gap. */
  double a = Wx - 400.0, b = Wx + 400.0, gr = 0.5 * (sqrt(5.0) - 1.0);
  for (int it = 0; it < 200; it++) {
    double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    if (backward_gap(m, Jt, Jp, k, kt, kc, x1) < backward_gap(m, Jt, Jp, k, kt, kc, x2)) b = x2;
    else a = x1;
  }
  double W0 = 0.5 * (a + b), g0 = backward_gap(m, Jt, Jp, k, kt, kc, W0);
  double gp = 2.0 * kc / sqrt(2.0 * m * wt * (2.0 * Jt * wt + Jp * Wx));
  /* first-order perturbation: neglected terms are O(Δν/ω_t) = 2 % here */
  assert_true(fabs(g0 - gp) < 0.05 * gp);
  assert_true(fabs(W0 - Wx) < 0.05 * Wx);

  whirl_system *sys = coupled_system(m, Jt, Jp, k, kt, kc);
  double *W = linspace(0.0, 3000.0, 29);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = W;
  o.n_speeds = 29;
  o.n_modes = 4;
  whirl_campbell *c = campbell(sys, &o);
  assert_int_equal(c->n_branches, 4);
  assert_int_equal(c->n_veerings, 1);
  assert_int_equal(c->n_crossings, 0);
  const whirl_campbell_veering *v = &c->veering[0];
  size_t lo = v->mode[0], hi = v->mode[1];
  /* The two veering branches follow the exact lower and upper backward
   * roots at every sample: they never cross. */
  for (size_t q = 0; q < c->n_speeds; q++) {
    double w = c->speed[q];
    if (w == 0.0) continue; /* at rest backward and forward coincide; checked by the whirl below */
    assert_rel(whirl_campbell_at(c, lo, q)->freq_hz, backward_root(m, Jt, Jp, k, kt, kc, w, 0) / (2 * WHIRL_PI),
               REL, "lower veering branch");
    assert_rel(whirl_campbell_at(c, hi, q)->freq_hz, backward_root(m, Jt, Jp, k, kt, kc, w, 1) / (2 * WHIRL_PI),
               REL, "upper veering branch");
    assert_int_equal(whirl_campbell_at(c, lo, q)->whirl, WHIRL_WHIRL_BACKWARD);
    assert_int_equal(whirl_campbell_at(c, hi, q)->whirl, WHIRL_WHIRL_BACKWARD);
  }
  /* shapes exchanged across the valley */
  assert_true(v->mac_cross > 0.9 && v->mac_self < 0.1);
  /* Located by the parabola vertex on a stencil of at most 1e-2 of the
   * veering half-width h (campbell_impl.h): the vertex error is bounded by
   * κ δ²/(2 s) with δ = 1e-2 h ≈ 0.8 rad/s, s = |dν_b/dΩ| = Jp ω_t /
   * (2 Jt ω_t + Jp Ω_x) = 0.11 and κ = |ν_b''| = (Jp/Jt)² (4kθ/Jt) / (2
   * ((Jp/Jt)²Ω² + 4kθ/Jt)^{3/2}) = 4e-5 /(rad/s), i.e. 1.2e-4 rad/s = 7e-8
   * relative; 1e-6 leaves a factor 14.  The gap is stationary there, so its
   * error is second order. */
  assert_rel(v->speed, W0, 1e-6, "veering speed");
  assert_rel(v->gap_hz, g0 / (2 * WHIRL_PI), 1e-6, "minimum gap");
  /* refinement inserted speeds within the veering (width ~ gap / |slope|) */
  double width = g0 / 0.11;
  int near = 0;
  for (size_t q = 0; q < c->n_speeds; q++) near |= c->inserted[q] && fabs(c->speed[q] - W0) < width;
  assert_true(near);
  assert_true(v->speed_lo < W0 && v->speed_hi > W0);
  whirl_campbell_free(c);
  free(W);
  testsys_free(sys);
}

/* ---- branches entering and leaving the solved set ----------------------------- */

/* The crossing disk with an axial mode at sqrt(kz/m) = 1000 rad/s and a
 * torsional one at sqrt(kr/Jp) = 1500 rad/s, 4 modes wanted, 5 solved.  The
 * forward tilt rises through both: ω_f = 1500 at Ω where 1500² - 0.6 Ω 1500
 * - 4e5 = 0, Ω = 2055.6 rad/s; beyond it the 5 smallest |λ| no longer
 * include it, so its branch ends there (NAN after) while the axial branch,
 * wanted from Ω = 1000 rad/s on (ω_f > 1000), is constant throughout. */
static void test_window(void **state) {
  (void)state;
  const double m = 10.0, Jt = 0.05, Jp = 0.03, kt = 2.0e4, k = 9.0e5;
  const double kz = m * 1000.0 * 1000.0, kr = Jp * 1500.0 * 1500.0;
  const double W_leave = (1500.0 * 1500.0 - kt / Jt) / (Jp / Jt * 1500.0);
  whirl_system *sys = disk_system(m, Jt, Jp, k, kt, kz, kr);
  double *W = linspace(0.0, 3000.0, 29);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = W;
  o.n_speeds = 29;
  o.n_modes = 4;
  o.n_extra = 1;
  whirl_campbell *c = campbell(sys, &o);
  assert_int_equal(c->stats.n_solve, 5);
  assert_int_equal(c->stats.n_refine, 0); /* leaving the window is not an ambiguity */
  size_t tf = c->n_branches, ax = c->n_branches;
  for (size_t b = 0; b < c->n_branches; b++) {
    const whirl_campbell_point *p0 = whirl_campbell_at(c, b, 0), *pl = whirl_campbell_at(c, b, c->n_speeds - 1);
    if (p0->whirl == WHIRL_WHIRL_FORWARD && fabs(p0->freq_hz - sqrt(kt / Jt) / (2 * WHIRL_PI)) < 1e-6) tf = b;
    if (pl->type == WHIRL_MODE_AXIAL) ax = b;
  }
  assert_true(tf < c->n_branches && ax < c->n_branches);
  assert_int_equal(whirl_campbell_branch_type(c, ax), WHIRL_MODE_AXIAL);
  for (size_t q = 0; q < c->n_speeds; q++) {
    double w = c->speed[q];
    const whirl_campbell_point *pt = whirl_campbell_at(c, tf, q);
    if (w < W_leave) assert_rel(pt->freq_hz, tilt_forward(Jt, Jp, kt, w) / (2 * WHIRL_PI), REL, "forward tilt");
    else assert_true(isnan(pt->freq_hz) && isnan(pt->logdec));
    assert_rel(whirl_campbell_at(c, ax, q)->freq_hz, 1000.0 / (2 * WHIRL_PI), REL, "axial");
  }
  whirl_campbell_free(c);
  free(W);
  whirl_system_free(sys);
}

/* ---- determinism, writers, selection ------------------------------------------ */

static char *to_json(const whirl_campbell *c, const whirl_campbell_view *v) {
  char *j = NULL;
  whirl_error err;
  if (whirl_campbell_to_json(c, v, &j, &err) != WHIRL_OK) fail_msg("json: %s", err.message);
  return j;
}

/* Parallel and serial runs give the same bytes (each speed is solved into
 * its own slot; tracking is serial). */
static void test_determinism(void **state) {
  (void)state;
  whirl_system *sys = coupled_system(10.0, 0.05, 0.03, 9.0e5, 2.0e4, 1800.0);
  double *W = linspace(0.0, 3000.0, 61);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = W;
  o.n_speeds = 61;
  o.n_modes = 4;
  char *txt[2], *csv[2];
  for (int r = 0; r < 2; r++) {
    o.n_threads = r ? 2 : 1;
    whirl_campbell *c = campbell(sys, &o);
    assert_int_equal(c->stats.n_threads, o.n_threads);
    whirl_campbell_view v = {0};
    txt[r] = to_json(c, &v);
    assert_int_equal(whirl_campbell_to_csv(c, &v, &csv[r], NULL), WHIRL_OK);
    whirl_campbell_free(c);
  }
  assert_string_equal(txt[0], txt[1]);
  assert_string_equal(csv[0], csv[1]);
  for (int r = 0; r < 2; r++) {
    free(txt[r]);
    free(csv[r]);
  }
  free(W);
  testsys_free(sys);
}

/* JSON: the documented keys, NAN as null, filtered branches renumbered. */
static void test_json_and_filter(void **state) {
  (void)state;
  const double m = 10.0, Jt = 0.05, Jp = 0.03, kt = 2.0e4, k = 9.0e5;
  whirl_system *sys = disk_system(m, Jt, Jp, k, kt, m * 1e6, Jp * 2.25e6);
  double *W = linspace(0.0, 3000.0, 29);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = W;
  o.n_speeds = 29;
  o.n_modes = 4;
  o.n_extra = 1;
  whirl_campbell *c = campbell(sys, &o);
  unsigned char *keep = malloc(c->n_branches);
  whirl_campbell_filter f;
  whirl_campbell_filter_default(&f);
  f.type_mask = 1u << WHIRL_MODE_LATERAL;
  whirl_campbell_select(c, &f, keep);
  size_t n_keep = 0;
  for (size_t b = 0; b < c->n_branches; b++) {
    n_keep += keep[b];
    assert_true(keep[b] == (whirl_campbell_branch_type(c, b) == WHIRL_MODE_LATERAL));
  }
  assert_int_equal(n_keep, 4); /* the axial branch is filtered out */
  whirl_campbell_critical *cr = NULL;
  size_t ncr = 0;
  assert_int_equal(whirl_campbell_critical_speeds(c, NULL, 0, 1u << WHIRL_WHIRL_FORWARD, keep, 0, 0, &cr, &ncr, NULL),
                   WHIRL_OK);
  /* forward translation at 300 rad/s and forward tilt at sqrt(kθ/(Jt - Jp)) = 1000 rad/s */
  assert_int_equal(ncr, 2);
  assert_rel(cr[0].speed, 300.0, 1e-9, "translation critical");
  assert_rel(cr[1].speed, 1000.0, 1e-9, "tilt critical");
  whirl_campbell_view v = {.keep = keep, .critical = cr, .n_critical = ncr};
  char *j = to_json(c, &v);
  cJSON *root = cJSON_Parse(j);
  assert_non_null(root);
  const char *keys[] = {"speeds_rad_s", "inserted", "modes", "critical_speeds", "veerings", "crossings", "stats"};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) assert_non_null(cJSON_GetObjectItem(root, keys[i]));
  cJSON *modes = cJSON_GetObjectItem(root, "modes");
  assert_int_equal(cJSON_GetArraySize(modes), 4);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(root, "speeds_rad_s")), (int)c->n_speeds);
  int nulls = 0;
  for (int b = 0; b < 4; b++) {
    cJSON *mo = cJSON_GetArrayItem(modes, b);
    const char *fields[] = {"freq_hz", "logdec", "zeta", "whirl", "type"};
    for (size_t i = 0; i < 5; i++)
      assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(mo, fields[i])), (int)c->n_speeds);
    cJSON *x;
    cJSON_ArrayForEach(x, cJSON_GetObjectItem(mo, "freq_hz")) nulls += cJSON_IsNull(x);
  }
  assert_true(nulls > 0); /* the forward tilt leaves the solved set */
  cJSON *c0 = cJSON_GetArrayItem(cJSON_GetObjectItem(root, "critical_speeds"), 0);
  const char *ck[] = {"speed_rad_s", "speed_rpm", "mode", "order", "whirl", "type"};
  for (size_t i = 0; i < 6; i++) assert_non_null(cJSON_GetObjectItem(c0, ck[i]));
  assert_true(fabs(cJSON_GetObjectItem(c0, "speed_rpm")->valuedouble - 300.0 * 30.0 / WHIRL_PI) < 1e-6);
  cJSON *x0 = cJSON_GetArrayItem(cJSON_GetObjectItem(root, "crossings"), 0);
  assert_non_null(x0);
  cJSON *pm = cJSON_GetObjectItem(x0, "modes");
  assert_int_equal(cJSON_GetArraySize(pm), 2);
  assert_true(cJSON_GetArrayItem(pm, 0)->valueint < 4 && cJSON_GetArrayItem(pm, 1)->valueint < 4);
  cJSON_Delete(root);
  free(j);
  char *csv = NULL;
  assert_int_equal(whirl_campbell_to_csv(c, &v, &csv, NULL), WHIRL_OK);
  size_t lines = 1;
  for (const char *q = csv; *q; q++) lines += *q == '\n';
  assert_int_equal(lines, c->n_speeds + 1);
  const char *head = "speed_rad_s,speed_rpm,inserted,m0_freq_hz,m0_logdec,m0_whirl,m1_freq_hz";
  assert_true(strncmp(csv, head, strlen(head)) == 0);
  free(csv);
  free(cr);
  free(keep);
  whirl_campbell_free(c);
  free(W);
  whirl_system_free(sys);
}

/* ---- argument checks --------------------------------------------------------- */

static void test_bad_arguments(void **state) {
  (void)state;
  whirl_system *sys = disk_system(2.0, 0.0, 0.0, 1e6, 0.0, 4e6, 0.0);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  whirl_campbell *c = (whirl_campbell *)1;
  whirl_error err;
  assert_int_equal(whirl_campbell_solve(sys, &o, &c, &err), WHIRL_EINVAL); /* no speeds */
  assert_null(c);
  assert_true(strlen(err.message) > 0);
  double down[3] = {0.0, 200.0, 100.0}, nan3[3] = {0.0, NAN, 100.0}, twice[2] = {10.0, 10.0};
  o.speeds = down;
  o.n_speeds = 3;
  assert_int_equal(whirl_campbell_solve(sys, &o, &c, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "ascending"));
  o.speeds = nan3;
  assert_int_equal(whirl_campbell_solve(sys, &o, &c, &err), WHIRL_EINVAL);
  o.speeds = twice;
  o.n_speeds = 2;
  assert_int_equal(whirl_campbell_solve(sys, &o, &c, &err), WHIRL_EINVAL);
  double ok[2] = {0.0, 100.0};
  o.speeds = ok;
  o.n_modes = 0;
  assert_int_equal(whirl_campbell_solve(sys, &o, &c, &err), WHIRL_EINVAL);
  o.n_modes = 2;
  o.mac_min = 1.5;
  assert_int_equal(whirl_campbell_solve(sys, &o, &c, &err), WHIRL_EINVAL);
  o.mac_min = WHIRL_CAMPBELL_MAC_MIN;
  double neg = -1.0;
  o.orders = &neg;
  o.n_orders = 1;
  assert_int_equal(whirl_campbell_solve(sys, &o, &c, &err), WHIRL_EINVAL);
  o.orders = NULL;
  o.n_orders = 0;
  assert_int_equal(whirl_campbell_solve(NULL, &o, &c, &err), WHIRL_EINVAL);
  assert_int_equal(whirl_campbell_solve(sys, &o, NULL, &err), WHIRL_EINVAL);
  /* one speed: points, no intervals, no events */
  o.n_speeds = 1;
  assert_int_equal(whirl_campbell_solve(sys, &o, &c, &err), WHIRL_OK);
  assert_int_equal(c->n_speeds, 1);
  assert_int_equal(c->n_branches, 2);
  whirl_campbell_critical *cr = NULL;
  size_t ncr = 7;
  assert_int_equal(whirl_campbell_critical_speeds(c, NULL, 0, ~0u, NULL, 0, 0, &cr, &ncr, NULL), WHIRL_OK);
  assert_int_equal(ncr, 0);
  assert_int_equal(whirl_campbell_critical_speeds(c, &neg, 1, ~0u, NULL, 0, 0, &cr, &ncr, NULL), WHIRL_EINVAL);
  whirl_campbell_free(c);
  whirl_campbell_free(NULL);
  whirl_system_free(sys);
}

/* ---- plot of an undamped model ------------------------------------------------ */

/* An undamped gyroscopic model has λ = iω exactly, so δ = ζ = 0; the
 * solver returns |δ| ~ 1e-16 of round-off.  Neither the stability panel nor
 * the log-decrement / damping colour maps may zoom into it: both get the
 * least span of src/post/campbell_plot.c (0.02 in δ, 0.02 / 2π in ζ), about
 * 0, i.e. [-0.01, 0.01] up to the round-off.  Before the fix the colour map
 * took the data range (-1e-13 .. 7e-13 on seed 001's magnet rotor) and
 * coloured the branches by round-off. */
static void test_plot_undamped_roundoff(void **state) {
  (void)state;
  whirl_system *sys = disk_system(10.0, 0.05, 0.03, 9.0e5, 2.0e4, 1e9, 1e8);
  double *W = linspace(0.0, 3000.0, 13);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = W;
  o.n_speeds = 13;
  o.n_modes = 4;
  whirl_campbell *c = campbell(sys, &o);
  double dmax = 0.0;
  for (size_t i = 0; i < c->n_branches * c->n_speeds; i++)
    if (isfinite(c->point[i].logdec)) dmax = fmax(dmax, fabs(c->point[i].logdec));
  assert_true(dmax < 1e-10); /* round-off only */
  for (int color = WHIRL_CAMPBELL_COLOR_WHIRL; color <= WHIRL_CAMPBELL_COLOR_ZETA; color++) {
    whirl_campbell_plot_opts po = {.color = (whirl_campbell_color)color};
    struct whirl_plot *fig = NULL;
    whirl_campbell_view v = {0};
    whirl_error err;
    if (whirl_campbell_figure(c, &v, &po, &fig, &err)) fail_msg("figure: %s", err.message);
    /* stability panel: [-0.01, 0.01] padded by 5 % of its span */
    assert_true(fig->panel[1].lim[2] <= -0.01 && fig->panel[1].lim[3] >= 0.01);
    assert_true(fig->panel[1].lim[3] - fig->panel[1].lim[2] <= 1.1 * 0.02 + 1e-12);
    if (color != WHIRL_CAMPBELL_COLOR_WHIRL) {
      double span = color == WHIRL_CAMPBELL_COLOR_ZETA ? 0.02 / (2 * WHIRL_PI) : 0.02;
      for (int panel = 0; panel < 2; panel++) {
        double lo = fig->panel[panel].cmin, hi = fig->panel[panel].cmax;
        if (!(fabs(lo + 0.5 * span) <= 1e-10 && fabs(hi - 0.5 * span) <= 1e-10))
          fail_msg("colour %d, panel %d: colour range [%g, %g], want [%g, %g]", color, panel, lo, hi,
                   -0.5 * span, 0.5 * span);
      }
    }
    whirl_plot_free(fig);
  }
  whirl_campbell_free(c);
  free(W);
  whirl_system_free(sys);
}

/* ---- reduced basis on models it genuinely reduces ---------------------------- */

/* The benchmark's stepped shaft (bench/bench_models.h) with 100 elements:
 * 606 DOF, 10 disks, anisotropic cross-coupled damped bearings, 20 modes
 * over 0..10000 rpm.  The reduced basis (a few full solves) against the full
 * solver at every user speed as an independent method: each mode of the
 * reduced run is certified to |δλ| <= rb_tol |λ| to first order (the
 * default 1e-6), so its frequency is within rb_tol |λ| / 2π and its damping
 * ratio ζ = -Re λ / |λ| within 2 rb_tol of the full solver's (whose own
 * error, ARPACK at 1e-12, is negligible).  Modes are paired in ascending
 * frequency below the top 5 of the window (where the two windows may hold
 * different modes).  Same events (crossings, veerings, 1X critical
 * speeds), and far fewer full solves than speeds. */
static void test_reduced_vs_full_shaft(void **state) {
  (void)state;
  whirl_system *sys = bench_stepped_shaft(100);
  assert_non_null(sys);
  const size_t ns = 20;
  double *W = linspace(0.0, 10000.0 * WHIRL_RPM_TO_RAD_S, ns);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = W;
  o.n_speeds = ns;
  o.n_modes = 20;
  o.solver = WHIRL_CAMPBELL_SOLVER_FULL;
  whirl_campbell *cf = campbell(sys, &o);
  o.solver = WHIRL_CAMPBELL_SOLVER_AUTO; /* 606 DOF: AUTO picks the reduced basis */
  whirl_campbell *cr = campbell(sys, &o);
  assert_int_equal(cr->stats.solver, WHIRL_CAMPBELL_SOLVER_REDUCED);
  assert_int_equal(cf->stats.solver, WHIRL_CAMPBELL_SOLVER_FULL);
  const double tol = WHIRL_CAMPBELL_RB_TOL;
  assert_true(cr->stats.cert_max <= tol);
  assert_true(cr->stats.n_reduced_solves > 0);
  assert_true(cr->stats.n_full_solves < ns / 2);
  assert_int_equal(cr->stats.n_full_solves + cr->stats.n_reduced_solves, cr->n_speeds);
  size_t compared = 0;
  for (size_t q = 0; q < ns; q++) {
    double f[2][64], z[2][64];
    size_t m[2];
    const whirl_campbell *cc[2] = {cf, cr};
    for (int r = 0; r < 2; r++) {
      size_t s = 0;
      while (cc[r]->speed[s] != W[q]) s++; /* the user speeds are in both sweeps */
      double pair[2 * 64];
      m[r] = 0;
      for (size_t b = 0; b < cc[r]->n_branches && m[r] < 64; b++) {
        const whirl_campbell_point *p = whirl_campbell_at(cc[r], b, s);
        if (isnan(p->freq_hz)) continue;
        pair[2 * m[r]] = p->freq_hz;
        pair[2 * m[r] + 1] = p->zeta;
        m[r]++;
      }
      qsort(pair, m[r], 2 * sizeof *pair, cmp_pair);
      for (size_t k = 0; k < m[r]; k++) {
        f[r][k] = pair[2 * k];
        z[r][k] = pair[2 * k + 1];
      }
    }
    size_t mm = m[0] < m[1] ? m[0] : m[1];
    assert_true(mm > 5);
    for (size_t k = 0; k + 5 < mm; k++) {
      /* |λ| >= ω_d: tol |λ| / 2π >= tol f; the rigid torsion (f = 0) is exact in both */
      double wn = 2 * WHIRL_PI * f[0][k] / sqrt(fmax(1.0 - z[0][k] * z[0][k], 1e-300));
      if (!(fabs(f[1][k] - f[0][k]) <= tol * wn / (2 * WHIRL_PI)))
        fail_msg("speed %zu mode %zu: reduced %.15g Hz, full %.15g Hz", q, k, f[1][k], f[0][k]);
      if (!(fabs(z[1][k] - z[0][k]) <= 2 * tol))
        fail_msg("speed %zu mode %zu: reduced zeta %.15g, full %.15g", q, k, z[1][k], z[0][k]);
      compared++;
    }
  }
  assert_true(compared >= 15 * ns);
  assert_int_equal(cr->n_crossings, cf->n_crossings);
  assert_int_equal(cr->n_veerings, cf->n_veerings);
  whirl_campbell_critical *kf = NULL, *kr = NULL;
  size_t nkf = 0, nkr = 0;
  unsigned fwd = (1u << WHIRL_WHIRL_FORWARD) | (1u << WHIRL_WHIRL_MIXED);
  assert_int_equal(whirl_campbell_critical_speeds(cf, NULL, 0, fwd, NULL, 0, 0, &kf, &nkf, NULL), WHIRL_OK);
  assert_int_equal(whirl_campbell_critical_speeds(cr, NULL, 0, fwd, NULL, 0, 0, &kr, &nkr, NULL), WHIRL_OK);
  assert_int_equal(nkr, nkf);
  free(kf);
  free(kr);
  /* the enrichment decisions depend on the points' results only: 1 and 2
   * threads give the same bytes */
  o.n_threads = 1;
  whirl_campbell *c1 = campbell(sys, &o);
  o.n_threads = 2;
  whirl_campbell *c2 = campbell(sys, &o);
  whirl_campbell_view v = {0};
  char *j1 = to_json(c1, &v), *j2 = to_json(c2, &v);
  assert_string_equal(j1, j2);
  free(j1);
  free(j2);
  whirl_campbell_free(c1);
  whirl_campbell_free(c2);
  whirl_campbell_free(cf);
  whirl_campbell_free(cr);
  free(W);
  whirl_system_free(sys);
}

/* The veering rotor of tests/models/campbell_rigid_veering.yaml with each
 * rod meshed into 20 elements (246 DOF; the basis from 2 anchors keeps a few
 * tens of vectors).  Closed form: the rigid body of mass m, inertia Jt, Jp
 * on isotropic springs k1 at z = -a, k2 at z = +b couples translation and
 * tilt by kc = k2 b - k1 a, with k = k1 + k2 and kθ = k1 a² + k2 b², i.e.
 * the backward roots of (k - mν²)(kθ - Jt ν² - Jp Ω ν) = kc² of
 * backward_root above.  The shaft (3 E I / a³ ~ 1.3e9 N/m against 8e3 N/m
 * bearings, 0.2 g against 4.8 kg, tests/unit/test_modal_supported.c) moves
 * them by ~1e-5 relative: REL_RIGID = 1e-4 of the frequency.  The two
 * backward branches must veer (one veering, no crossing) with the
 * golden-section minimum gap of the exact quartic to REL_RIGID of their
 * frequency, through both solvers, and follow the exact roots at every
 * sample. */
#define REL_RIGID 1e-4
static void test_reduced_meshed_veering(void **state) {
  (void)state;
  const double m = 4.798, Jt = 6.657e-3, Jp = 6.509e-3, k1 = 8159, k2 = 7707, a = 0.053, b = 0.064;
  const double k = k1 + k2, kt = k1 * a * a + k2 * b * b, kc = k2 * b - k1 * a;
  const char *text =
      "whirl: 1\n"
      "materials:\n  - {name: light_steel, E: 2.1e11, nu: 0.3, rho: 1.0}\n"
      "nodes:\n  - {id: 1, z: -0.053}\n  - {id: 2, z: 0.0}\n  - {id: 3, z: 0.064}\n"
      "rods:\n  - {nodes: [1, 2], od: 0.05, material: light_steel, divisions: 20}\n"
      "  - {nodes: [2, 3], od: 0.05, material: light_steel, divisions: 20}\n"
      "masses:\n  - {node: 2, m: 4.798, Jt: 6.657e-3, Jp: 6.509e-3}\n"
      "bearings:\n"
      "  - {node: 1, kxx: 8159, kyy: 8159, kzz: 1.0e7, ktor: 1.0e3}\n"
      "  - {node: 3, kxx: 7707, kyy: 7707}\n";
  whirl_model *md = NULL;
  whirl_system *sys = NULL;
  whirl_error err;
  if (whirl_model_parse(text, strlen(text), "<meshed>", &md, &err)) fail_msg("parse: %s", err.message);
  if (whirl_model_validate(md, &err) || whirl_system_assemble(md, &sys, &err)) fail_msg("%s", err.message);
  whirl_model_free(md);
  /* golden-section minimum of the exact backward gap on 50..130 rad/s */
  double lo = 50.0, hi = 130.0, gr = 0.5 * (sqrt(5.0) - 1.0);
  for (int it = 0; it < 200; it++) {
    double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
    if (backward_gap(m, Jt, Jp, k, kt, kc, x1) < backward_gap(m, Jt, Jp, k, kt, kc, x2)) hi = x2;
    else lo = x1;
  }
  double W0 = 0.5 * (lo + hi), g0 = backward_gap(m, Jt, Jp, k, kt, kc, W0) / (2 * WHIRL_PI);
  double fmean = 0.5 * (backward_root(m, Jt, Jp, k, kt, kc, W0, 0) + backward_root(m, Jt, Jp, k, kt, kc, W0, 1)) /
                 (2 * WHIRL_PI);
  double *W = linspace(0.0, 200.0, 41);
  for (int r = 0; r < 2; r++) {
    whirl_campbell_opts o;
    whirl_campbell_opts_default(&o);
    o.speeds = W;
    o.n_speeds = 41;
    o.n_modes = 4;
    o.solver = r ? WHIRL_CAMPBELL_SOLVER_REDUCED : WHIRL_CAMPBELL_SOLVER_FULL;
    whirl_campbell *c = campbell(sys, &o);
    if (r) {
      assert_true(c->stats.basis_dim < sys->n / 2);
      assert_true(c->stats.n_full_solves < c->n_speeds / 4);
    }
    assert_int_equal(c->n_veerings, 1);
    assert_int_equal(c->n_crossings, 0);
    const whirl_campbell_veering *v = &c->veering[0];
    if (!(fabs(v->gap_hz - g0) <= REL_RIGID * fmean))
      fail_msg("%s: gap %.10g Hz, closed form %.10g Hz", r ? "reduced" : "full", v->gap_hz, g0);
    assert_true(v->speed_lo < W0 && W0 < v->speed_hi);
    for (size_t q = 0; q < c->n_speeds; q++) {
      double w = c->speed[q];
      if (w == 0.0) continue;
      assert_rel(whirl_campbell_at(c, v->mode[0], q)->freq_hz,
                 backward_root(m, Jt, Jp, k, kt, kc, w, 0) / (2 * WHIRL_PI), REL_RIGID, "lower veering branch");
      assert_rel(whirl_campbell_at(c, v->mode[1], q)->freq_hz,
                 backward_root(m, Jt, Jp, k, kt, kc, w, 1) / (2 * WHIRL_PI), REL_RIGID, "upper veering branch");
    }
    whirl_campbell_free(c);
  }
  free(W);
  whirl_system_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tilt_disk),
      cmocka_unit_test(test_tilt_disk_no_forward_critical),
      cmocka_unit_test(test_jeffcott),
      cmocka_unit_test(test_crossing),
      cmocka_unit_test(test_veering),
      cmocka_unit_test(test_window),
      cmocka_unit_test(test_determinism),
      cmocka_unit_test(test_json_and_filter),
      cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_plot_undamped_roundoff),
      /* the same closed forms through the reduced basis */
      cmocka_unit_test_setup_teardown(test_tilt_disk, use_reduced, use_default),
      cmocka_unit_test_setup_teardown(test_tilt_disk_no_forward_critical, use_reduced, use_default),
      cmocka_unit_test_setup_teardown(test_jeffcott, use_reduced, use_default),
      cmocka_unit_test_setup_teardown(test_crossing, use_reduced, use_default),
      cmocka_unit_test_setup_teardown(test_veering, use_reduced, use_default),
      cmocka_unit_test_setup_teardown(test_window, use_reduced, use_default),
      cmocka_unit_test(test_reduced_vs_full_shaft),
      cmocka_unit_test(test_reduced_meshed_veering),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
