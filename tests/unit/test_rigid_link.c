/* Rigid links (LUPOS-style rigid bodies, system.h) against independent
 * results.  The rotor throughout: a rigid body of mass m, transverse inertia
 * Jt and polar inertia Jp at its centre of gravity (the master node, z = 0),
 * with two journal nodes linked to it at z = -a (A) and z = +b (B), on
 * isotropic linear bearings k1 at A and k2 at B.  With the sign convention of
 * system.h (dx/dz = θy, dy/dz = -θx) the journals move as
 *     x_A = x - a θy,  x_B = x + b θy,  y_A = y + a θx,  y_B = y - b θx.
 *
 * Closed forms used (derived here; the same as the rigid-rotor model of
 * M. I. Friswell, J. E. T. Penny, S. D. Garvey, A. W. Lees, "Dynamics of
 * Rotating Machines", CUP 2010, ch. 3 "rigid rotors on flexible supports"):
 *   - potential V = ½ k1 x_A² + ½ k2 x_B² in the plane (x, θy):
 *       K = [[k1 + k2, k2 b - k1 a], [k2 b - k1 a, k1 a² + k2 b²]], M = diag(m, Jt),
 *     natural frequencies from det(K - ω² M) = 0, a quadratic in ω²;
 *   - the symmetric case k1 a = k2 b decouples bounce ω² = (k1 + k2) / m from
 *     the conical motion; with the complex tilt φ = θy - i θx the gyroscopic
 *     equations of fe_impl.h (Jt θx'' + Ω Jp θy' = Mx, Jt θy'' - Ω Jp θx' = My)
 *     become Jt φ'' - i Ω Jp φ' + kθ φ = My - i Mx, kθ = k1 a² + k2 b², so a
 *     whirl φ ∝ e^{±iωt} has Jt ω² ∓ Jp Ω ω - kθ = 0: forward
 *     ω_f = (Jp Ω + sqrt(Jp² Ω² + 4 Jt kθ)) / (2 Jt), backward
 *     ω_b = (-Jp Ω + sqrt(Jp² Ω² + 4 Jt kθ)) / (2 Jt);
 *   - static: a load at the centre of gravity splits by the lever rule,
 *     R_A = W b / (a + b), R_B = W a / (a + b);
 *   - unbalance me at B, forward rotating force F = me Ω² e^{iΩt} on the
 *     complex displacement r = x + i y: m r'' + (k1 + k2) r = F and, with the
 *     moment of F about the centre, (kθ - (Jt - Jp) Ω²) Φ = b me Ω² for the
 *     synchronous tilt, so r_B = R + b Φ.
 * Nothing is taken from the program's output. */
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

#include "whirl/modal.h"
#include "whirl/model.h"
#include "whirl/response.h"
#include "whirl/static.h"
#include "whirl/system.h"
#include "whirl/transient.h"
#include "whirl/units.h"

/* Node indexes of the test rotor. */
enum { NM = 0, NA = 1, NB = 2 };

typedef struct rotor {
  double m, Jt, Jp; /* [kg], [kg m^2], [kg m^2] */
  double a, b;      /* journal distances from the centre of gravity [m] */
  double k1, k2;    /* isotropic bearing stiffness at A and B [N/m] */
  double c1, c2;    /* bearing damping at A and B [N s/m] */
  int stiff_shaft;  /* 1: no links, a very stiff light shaft A-M-B instead */
  int no_b;         /* 1: no bearing at B */
} rotor;

#define KZZ 1.0e6  /* axial support at A [N/m]: keeps z out of the lateral checks */
#define KTOR 1.0e3 /* torsional support at A [N m/rad] */

/* The stiff shaft of test 2: E = 1000 times steel, 1/10000 of its density.
 * (Much stiffer and the bearings fall below the modal solver's rigid-mode
 * threshold, 1e-12 of the shaft's stiffness, and count as no support.) */
#define SHAFT_OD 0.05
#define SHAFT_E 2.0e14  /* [Pa] */
#define SHAFT_RHO 0.781 /* [kg/m^3] */

static whirl_model *rotor_model(const rotor *r) {
  whirl_model *md = whirl_model_new("<rigid-link-test>");
  whirl_node nm = {.id = 1, .z = 0.0}, na = {.id = 2, .z = -r->a}, nb = {.id = 3, .z = r->b};
  whirl_model_add_node(md, &nm, NULL);
  whirl_model_add_node(md, &na, NULL);
  whirl_model_add_node(md, &nb, NULL);
  whirl_mass ms = {.node = NM, .m = r->m, .Jt = r->Jt, .Jp = r->Jp};
  whirl_model_add_mass(md, &ms, NULL);
  whirl_bearing ba = {.node = NA, .to = WHIRL_GROUND, .kxx = r->k1, .kyy = r->k1, .cxx = r->c1, .cyy = r->c1,
                      .kzz = KZZ, .ktor = KTOR};
  whirl_model_add_bearing(md, &ba, NULL);
  if (!r->no_b) {
    whirl_bearing bb = {.node = NB, .to = WHIRL_GROUND, .kxx = r->k2, .kyy = r->k2, .cxx = r->c2, .cyy = r->c2};
    whirl_model_add_bearing(md, &bb, NULL);
  }
  if (r->stiff_shaft) {
    whirl_material mat = {.name = "stiff", .E = SHAFT_E, .G = SHAFT_E / 2.6, .rho = SHAFT_RHO};
    whirl_model_add_material(md, &mat, NULL);
    whirl_rod r1 = {.node = {NA, NM}, .od = {SHAFT_OD, SHAFT_OD}, .material = 0, .divisions = 1};
    whirl_rod r2 = {.node = {NM, NB}, .od = {SHAFT_OD, SHAFT_OD}, .material = 0, .divisions = 1};
    whirl_model_add_rod(md, &r1, NULL);
    whirl_model_add_rod(md, &r2, NULL);
  } else {
    size_t slaves[2] = {NA, NB};
    whirl_rigid_link lk = {.master = NM, .n_slaves = 2, .slaves = slaves};
    whirl_model_add_rigid_link(md, &lk, NULL);
  }
  return md;
}

static whirl_system *assemble(const whirl_model *md) {
  whirl_system *sys = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  if (whirl_model_validate(md, &err) || whirl_system_assemble(md, &sys, &err)) {
    fprintf(stderr, "test model: %s\n", err.message);
    return NULL;
  }
  return sys;
}

static whirl_system *rotor_system(const rotor *r) {
  whirl_model *md = rotor_model(r);
  whirl_system *sys = assemble(md);
  whirl_model_free(md);
  return sys;
}

/* Lateral natural frequencies |λ| [rad/s] at speed W, ascending; returns the count. */
static size_t lateral_freqs(const whirl_system *sys, double W, double *w, whirl_whirl_dir *dir, size_t max) {
  whirl_modal_opts o = {.speed = W, .n_modes = 0, .method = WHIRL_MODAL_DENSE};
  whirl_modes *modes = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_status s = whirl_modal_solve(sys, &o, &modes, &err);
  if (s) fprintf(stderr, "modal: %s\n", err.message);
  assert_int_equal(s, WHIRL_OK);
  size_t n = 0;
  for (size_t k = 0; k < modes->n_modes && n < max; k++)
    if (modes->mode[k].type == WHIRL_MODE_LATERAL) {
      if (dir) dir[n] = modes->mode[k].whirl;
      w[n++] = modes->mode[k].wn;
    }
  whirl_modes_free(modes);
  return n;
}

/* The two roots ω² of m Jt λ² - (m K22 + Jt K11) λ + det K = 0 (plane x, θy). */
static void closed_form_2dof(const rotor *r, double w[2]) {
  double K11 = r->k1 + r->k2, K12 = r->k2 * r->b - r->k1 * r->a, K22 = r->k1 * r->a * r->a + r->k2 * r->b * r->b;
  double A = r->m * r->Jt, B = -(r->m * K22 + r->Jt * K11), C = K11 * K22 - K12 * K12;
  double disc = sqrt(B * B - 4 * A * C);
  w[0] = sqrt((-B - disc) / (2 * A));
  w[1] = sqrt((-B + disc) / (2 * A));
}

static const rotor COUPLED = {.m = 10.0, .Jt = 0.3, .Jp = 0.05, .a = 0.1, .b = 0.2, .k1 = 2.0e6, .k2 = 1.5e6};
static const rotor SYMMETRIC = {.m = 10.0, .Jt = 0.3, .Jp = 0.05, .a = 0.1, .b = 0.2, .k1 = 2.0e6, .k2 = 1.0e6};

/* 1a. Non-spinning, coupled bounce/pitch (k1 a != k2 b). */
static void test_rigid_rotor_coupled_frequencies(void **state) {
  (void)state;
  whirl_system *sys = rotor_system(&COUPLED);
  assert_non_null(sys);
  /* slaves are not unknowns: x, y, z, θx, θy, θz of the master only */
  assert_int_equal(sys->n, 6);
  assert_int_equal(sys->n_dep, 12);
  double w[8], ref[2];
  size_t n = lateral_freqs(sys, 0.0, w, NULL, 8);
  closed_form_2dof(&COUPLED, ref);
  assert_int_equal(n, 4); /* each in the x and the y plane */
  for (size_t k = 0; k < 4; k++) {
    double e = fabs(w[k] - ref[k / 2]) / ref[k / 2];
    printf("  coupled mode %zu: %.9g rad/s, closed form %.9g, rel err %.2e (bound 1e-10)\n", k, w[k], ref[k / 2], e);
    assert_true(e < 1e-10);
  }
  whirl_system_free(sys);
}

/* 1b. Spinning, symmetric case: bounce unchanged, conical split by Jp Ω. */
static void test_rigid_rotor_gyroscopic(void **state) {
  (void)state;
  const rotor *r = &SYMMETRIC;
  whirl_system *sys = rotor_system(r);
  assert_non_null(sys);
  const double W = 800.0; /* [rad/s] */
  double kt = r->k1 * r->a * r->a + r->k2 * r->b * r->b, root = sqrt(r->Jp * r->Jp * W * W + 4 * r->Jt * kt);
  double wb = (-r->Jp * W + root) / (2 * r->Jt), wf = (r->Jp * W + root) / (2 * r->Jt);
  double wz = sqrt((r->k1 + r->k2) / r->m);
  double w[8];
  whirl_whirl_dir dir[8];
  size_t n = lateral_freqs(sys, W, w, dir, 8);
  assert_int_equal(n, 4);
  /* expected, ascending: backward conical 385.5, forward conical 518.8, bounce
   * (forward and backward alike) 547.7 rad/s */
  double ref[4] = {wb, wf, wz, wz};
  assert_true(wb < wf && wf < wz);
  for (size_t k = 0; k < 4; k++) {
    double e = fabs(w[k] - ref[k]) / ref[k];
    printf("  Ω = %g: mode %zu %.9g rad/s (%s), closed form %.9g, rel err %.2e (bound 1e-10)\n", W, k, w[k],
           whirl_whirl_name(dir[k]), ref[k], e);
    assert_true(e < 1e-10);
  }
  assert_int_equal(dir[0], WHIRL_WHIRL_BACKWARD);
  assert_int_equal(dir[1], WHIRL_WHIRL_FORWARD);
  whirl_system_free(sys);
}

/* 1c. One bearing only: the rotor pivots about it (a rigid mode per plane,
 * found by the connectivity-based null space of K through the master) and
 * the other mode has ω² = k1 (1/m + a²/Jt) (the receptance of the free body
 * at A: 1/m + a²/Jt per unit force). */
static void test_rigid_rotor_one_bearing(void **state) {
  (void)state;
  rotor r = COUPLED;
  r.no_b = 1;
  whirl_system *sys = rotor_system(&r);
  assert_non_null(sys);
  whirl_modal_opts o = {.speed = 0.0, .n_modes = 0, .method = WHIRL_MODAL_DENSE};
  whirl_modes *modes = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  assert_int_equal(whirl_modal_solve(sys, &o, &modes, &err), WHIRL_OK);
  size_t n_rigid = 0, n_lat = 0;
  double ref = sqrt(r.k1 * (1.0 / r.m + r.a * r.a / r.Jt));
  for (size_t k = 0; k < modes->n_modes; k++) {
    if (modes->mode[k].type == WHIRL_MODE_RIGID) n_rigid++;
    if (modes->mode[k].type != WHIRL_MODE_LATERAL) continue;
    n_lat++;
    double e = fabs(modes->mode[k].wn - ref) / ref;
    printf("  one bearing: %.9g rad/s, closed form %.9g, rel err %.2e\n", modes->mode[k].wn, ref, e);
    assert_true(e < 1e-10);
  }
  printf("  one bearing: %zu rigid modes (x-plane and y-plane pivots), %zu deflated\n", n_rigid, modes->stats.n_rigid);
  /* mode shapes at the slaves are the rigid-body motion of the master:
   * x_s = x_M + d θy_M, y_s = y_M - d θx_M, θ_s = θ_M (d = -a at A, b at B) */
  double dev = 0.0;
  for (size_t k = 0; k < modes->n_modes; k++) {
    const double complex *u = modes->shape + k * modes->n_full;
    const double d[2] = {-r.a, r.b};
    const size_t sl[2] = {NA, NB};
    for (int j = 0; j < 2; j++) {
      const double complex *us = u + 6 * sl[j], *um = u + 6 * NM;
      dev = fmax(dev, cabs(us[0] - (um[0] + d[j] * um[4])));
      dev = fmax(dev, cabs(us[1] - (um[1] - d[j] * um[3])));
      for (int q = 2; q < 6; q++) dev = fmax(dev, cabs(us[q] - um[q]));
    }
  }
  printf("  mode shapes at the slaves: max deviation from the rigid-body motion %.2e (shapes normalised to 1)\n", dev);
  assert_true(dev < 1e-14);
  assert_int_equal(n_lat, 2);
  assert_int_equal(n_rigid, 2);
  whirl_modes_free(modes);
  whirl_system_free(sys);
}

/* 2. The same rotor from a very stiff, light shaft: the frequencies agree to
 * the shaft's compliance and mass.  The shaft adds a series compliance at
 * each journal of at most L³ / (3 E I) (cantilever of the longer span L = b
 * from the centre), so ω² changes by at most a relative k L³ / (3 E I); its
 * mass m_s = ρ A (a + b) changes it by at most m_s / m (and its rotary
 * inertia by less).  Bound: 2 (k L³/(3EI) + m_s/m + ρ A (a+b)³ / Jt). */
static void test_stiff_shaft_cross_check(void **state) {
  (void)state;
  rotor rs = COUPLED, rl = COUPLED;
  rs.stiff_shaft = 1;
  whirl_system *ss = rotor_system(&rs), *sl = rotor_system(&rl);
  assert_non_null(ss);
  assert_non_null(sl);
  assert_int_equal(ss->n_dep, 0);
  double ws[8], wl[8], Ish = WHIRL_PI * pow(SHAFT_OD, 4) / 64.0, Ash = WHIRL_PI * SHAFT_OD * SHAFT_OD / 4.0;
  double L = fmax(rs.a, rs.b), kmax = fmax(rs.k1, rs.k2);
  double bound = 2.0 * (kmax * L * L * L / (3.0 * SHAFT_E * Ish) + SHAFT_RHO * Ash * (rs.a + rs.b) / rs.m +
                        SHAFT_RHO * Ash * pow(rs.a + rs.b, 3) / rs.Jt);
  size_t ns = lateral_freqs(ss, 0.0, ws, NULL, 4), nl = lateral_freqs(sl, 0.0, wl, NULL, 4);
  assert_int_equal(ns, 4);
  assert_int_equal(nl, 4);
  for (size_t k = 0; k < 4; k++) {
    double e = fabs(ws[k] - wl[k]) / wl[k];
    printf("  stiff shaft %.9g vs rigid link %.9g rad/s: rel diff %.2e (bound %.2e)\n", ws[k], wl[k], e, bound);
    assert_true(e < bound);
  }
  whirl_system_free(ss);
  whirl_system_free(sl);
}

/* 3. Static deflection under gravity (lever rule) and under a load at a
 * slave node. */
static void test_static_lever_rule(void **state) {
  (void)state;
  const rotor *r = &COUPLED;
  const double g = 9.81;
  whirl_model *md = rotor_model(r);
  md->gravity[1] = -g;
  whirl_system *sys = assemble(md);
  assert_non_null(sys);
  whirl_static_result *st = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  assert_int_equal(whirl_static_solve(sys, NULL, &st, &err), WHIRL_OK);
  double W = r->m * g, RA = W * r->b / (r->a + r->b), RB = W * r->a / (r->a + r->b);
  double yA = -RA / r->k1, yB = -RB / r->k2;
  double yM = yA + (yB - yA) * r->a / (r->a + r->b), thx = -(yB - yA) / (r->a + r->b); /* dy/dz = -θx */
  const double got[4] = {st->q[6 * NA + 1], st->q[6 * NB + 1], st->q[6 * NM + 1], st->q[6 * NM + 3]};
  const double want[4] = {yA, yB, yM, thx};
  const char *name[4] = {"y_A", "y_B", "y_M", "θx_M"};
  for (int k = 0; k < 4; k++) {
    printf("  gravity: %s = %.9g, lever rule %.9g\n", name[k], got[k], want[k]);
    assert_true(fabs(got[k] - want[k]) <= 1e-12 * fabs(want[k]));
  }
  whirl_static_result_free(st);
  whirl_system_free(sys);

  /* a load F in x at B only: all of it goes to bearing B, x_A = 0 */
  md->gravity[1] = 0.0;
  const double F = 250.0;
  whirl_load ld = {.node = NB, .f = {F, 0, 0}};
  whirl_model_add_load(md, &ld, NULL);
  sys = assemble(md);
  assert_non_null(sys);
  assert_int_equal(whirl_static_solve(sys, NULL, &st, &err), WHIRL_OK);
  printf("  load at B: x_B = %.9g (F/k2 = %.9g), x_A = %.3g\n", st->q[6 * NB], F / r->k2, st->q[6 * NA]);
  assert_true(fabs(st->q[6 * NB] - F / r->k2) <= 1e-12 * F / r->k2);
  assert_true(fabs(st->q[6 * NA]) <= 1e-12 * F / r->k2);
  whirl_static_result_free(st);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* ---- 4. nonlinear elements at a slave node -------------------------------- */

/* Test element: isotropic spring with a cubic term on x, y of its node,
 * f_u = -k u - k3 u³ (written here, not the library's physics). */
typedef struct cubic_params {
  double k, k3;
} cubic_params;
static size_t cubic_states(const void *p) {
  (void)p;
  return 0;
}
static whirl_status cubic_force(const void *params, const whirl_nl_point *x, double *f, double *dfdq, double *dfdqd,
                                whirl_error *err) {
  (void)err;
  const cubic_params *p = params;
  memset(f, 0, 6 * sizeof *f);
  if (dfdq) memset(dfdq, 0, 36 * sizeof *dfdq);
  if (dfdqd) memset(dfdqd, 0, 36 * sizeof *dfdqd);
  for (int d = 0; d < 2; d++) {
    double u = x->q[d];
    f[d] = -p->k * u - p->k3 * u * u * u;
    if (dfdq) dfdq[d + 6 * d] = -p->k - 3.0 * p->k3 * u * u;
  }
  return WHIRL_OK;
}
static const whirl_nl_type cubic_type = {"cubic_spring", cubic_states, cubic_force, NULL, NULL, free};

/* Full state from master values: live DOFs set, slaves by the expansion. */
static double *state_at(const whirl_system *sys, const double master[6]) {
  double *ql = calloc(sys->n, sizeof *ql), *q = calloc(sys->n_full, sizeof *q);
  for (int d = 0; d < 6; d++) {
    long l = whirl_system_dof(sys, NM, d);
    assert_true(l >= 0);
    ql[l] = master[d];
  }
  whirl_system_expand(sys, ql, q);
  free(ql);
  return q;
}

static void test_nl_element_at_slave(void **state) {
  (void)state;
  rotor r = COUPLED;
  r.no_b = 1;
  const double k = 1.2e6, k3 = 3.0e13; /* [N/m], [N/m^3] */
  whirl_system *sys = rotor_system(&r);
  assert_non_null(sys);
  cubic_params *p = malloc(sizeof *p);
  *p = (cubic_params){k, k3};
  sys->nl = calloc(1, sizeof *sys->nl);
  sys->nl[0] = (whirl_nl_element){.type = &cubic_type, .params = p, .n_nodes = 1, .node = {NB, NB}, .dof_mask = 3u};
  sys->n_nl = 1;

  /* force at a displaced state, against the hand-computed equivalent at M */
  const double qm[6] = {1e-4, -2e-4, 0.0, 1e-3, -2e-3, 0.0};
  double *q = state_at(sys, qm);
  double xB = qm[0] + r.b * qm[4], yB = qm[1] - r.b * qm[3];
  assert_true(fabs(q[6 * NB] - xB) < 1e-18 && fabs(q[6 * NB + 1] - yB) < 1e-18);
  double fx = -k * xB - k3 * xB * xB * xB, fy = -k * yB - k3 * yB * yB * yB;
  double *f = calloc(sys->n, sizeof *f);
  whirl_error err;
  whirl_error_clear(&err);
  assert_int_equal(whirl_system_nl_forces(sys, q, NULL, 0.0, f, NULL, NULL, &err), WHIRL_OK);
  /* equivalent at the master: the force, and its moment about M: the force
   * at z = b gives My = b Fx and Mx = -b Fy */
  const double want[6] = {fx, fy, 0.0, -r.b * fy, r.b * fx, 0.0};
  for (int d = 0; d < 6; d++) {
    double got = f[whirl_system_dof(sys, NM, d)];
    printf("  nl at B: master DOF %d: %.9g, by hand %.9g\n", d, got, want[d]);
    assert_true(fabs(got - want[d]) <= 1e-12 * fmax(fabs(fx), fabs(fy)));
  }

  /* linearised at q: the same as a linear bearing k + 3 k3 u² at B */
  whirl_system *lin = NULL;
  assert_int_equal(whirl_system_linearize(sys, q, 0.0, &lin, &err), WHIRL_OK);
  whirl_model *md = rotor_model(&r);
  whirl_bearing bb = {.node = NB, .to = WHIRL_GROUND, .kxx = k + 3 * k3 * xB * xB, .kyy = k + 3 * k3 * yB * yB};
  whirl_model_add_bearing(md, &bb, NULL);
  whirl_system *ref = assemble(md);
  assert_non_null(ref);
  assert_int_equal(ref->n, lin->n);
  double kscale = fmax(bb.kxx, bb.kyy), maxdiff = 0.0;
  for (size_t i = 0; i < lin->n; i++)
    for (size_t j = 0; j < lin->n; j++)
      maxdiff = fmax(maxdiff, fabs(whirl_csc_get(&lin->K, i, j) - whirl_csc_get(&ref->K, i, j)));
  printf("  linearised nl at B vs linear bearing at B: max |ΔK| = %.3g N/m (scale %.3g)\n", maxdiff, kscale);
  assert_true(maxdiff <= 1e-12 * kscale);
  whirl_system_free(ref);
  whirl_model_free(md);
  whirl_system_free(lin);
  free(f);
  free(q);
  whirl_system_free(sys);
}

/* A magnet bearing from the model at a slave node: the assembly keeps the
 * master's DOFs live for it, the element sees the slave's displacement, and
 * its force (evaluated here directly at that displacement) reaches the master
 * with its moment. */
static void test_magnet_bearing_at_slave(void **state) {
  (void)state;
  rotor r = COUPLED;
  whirl_model *md = rotor_model(&r);
  whirl_magnet_bearing mb = {.node = NB, .to = WHIRL_GROUND, .rings = 2, .rotor_od = 0.02, .rotor_h = 0.005,
                             .stator_od = 0.05, .stator_id = 0.03, .stator_h = 0.005, .Br = 1.2,
                             .ring_model = WHIRL_RING_SQUARE};
  whirl_model_add_magnet_bearing(md, &mb, NULL);
  whirl_system *sys = assemble(md);
  assert_non_null(sys);
  assert_int_equal(sys->n_nl, 1);
  const double qm[6] = {2e-4, -1e-4, 3e-4, 1e-3, 2e-3, 0.0};
  double *q = state_at(sys, qm), *f = calloc(sys->n, sizeof *f);
  whirl_error err;
  whirl_error_clear(&err);
  assert_int_equal(whirl_system_nl_forces(sys, q, NULL, 0.0, f, NULL, NULL, &err), WHIRL_OK);
  /* the element at the slave displacement, by hand */
  double qe[6] = {qm[0] + r.b * qm[4], qm[1] - r.b * qm[3], qm[2], qm[3], qm[4], qm[5]}, qde[6] = {0}, fe[6];
  whirl_nl_point pt = {.q = qe, .qd = qde};
  assert_int_equal(sys->nl[0].type->force(sys->nl[0].params, &pt, fe, NULL, NULL, &err), WHIRL_OK);
  const double want[6] = {fe[0], fe[1], fe[2], fe[3] - r.b * fe[1], fe[4] + r.b * fe[0], fe[5]};
  double scale = fabs(fe[0]) + fabs(fe[1]) + fabs(fe[2]);
  assert_true(scale > 0.0);
  for (int d = 0; d < 6; d++) {
    double got = f[whirl_system_dof(sys, NM, d)];
    printf("  magnet bearing at B: master DOF %d: %.9g, by hand %.9g\n", d, got, want[d]);
    assert_true(fabs(got - want[d]) <= 1e-12 * scale);
  }
  free(q);
  free(f);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* ---- 5. transient --------------------------------------------------------- */

/* Symmetric rotor started tilted by θ0 about y (slaves consistently:
 * x_A = -a θ0, x_B = b θ0), not spinning: pure conical motion
 * x_A(t) = -a θ0 cos(ω t), ω = sqrt(kθ / Jt).  Bound as in test_transient.c:
 * 100 rtol per period, times the amplitude. */
static void test_transient_rigid_rotor(void **state) {
  (void)state;
  const rotor *r = &SYMMETRIC;
  whirl_system *sys = rotor_system(r);
  assert_non_null(sys);
  const double th0 = 1e-3, kt = r->k1 * r->a * r->a + r->k2 * r->b * r->b, w = sqrt(kt / r->Jt);
  double *off = calloc(sys->n_full, sizeof *off);
  off[6 * NM + WHIRL_DOF_TY] = th0;
  off[6 * NA + WHIRL_DOF_TY] = th0;
  off[6 * NB + WHIRL_DOF_TY] = th0;
  off[6 * NA + WHIRL_DOF_X] = -r->a * th0;
  off[6 * NB + WHIRL_DOF_X] = r->b * th0;
  const double rtol = 1e-8, periods = 10.0, T = 2 * WHIRL_PI / w;
  whirl_transient_opts o = whirl_transient_opts_default();
  o.spin = WHIRL_SPIN_PRESCRIBED;
  o.t_end = periods * T;
  o.dt_out = T / 200.0;
  o.q_offset = off;
  o.rtol = rtol;
  o.atol_q = 1e-16;
  o.atol_v = 1e-13;
  whirl_trajectory *tr = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_status s = whirl_transient_solve(sys, &o, &tr, &err);
  if (s) fprintf(stderr, "transient: %s\n", err.message);
  assert_int_equal(s, WHIRL_OK);
  double amp = r->a * th0, emax = 0.0, last = 0.0;
  size_t crossings = 0;
  double t_first = 0.0, t_last = 0.0;
  for (size_t k = 0; k < tr->n_samples; k++) {
    double t = tr->t[k], x = tr->q[k * 6 * tr->n_probes + 6 * NA + WHIRL_DOF_X];
    emax = fmax(emax, fabs(x - (-amp * cos(w * t))));
    if (k > 0 && ((last < 0.0) != (x < 0.0))) { /* linear interpolation of the zero crossing */
      double tc = tr->t[k - 1] + (tr->t[k] - tr->t[k - 1]) * last / (last - x);
      if (crossings == 0) t_first = tc;
      t_last = tc;
      crossings++;
    }
    last = x;
  }
  double w_zc = WHIRL_PI * (double)(crossings - 1) / (t_last - t_first);
  double bound = 100.0 * rtol * periods * amp;
  printf("  transient conical: max |x_A - closed form| = %.3g m (bound %.3g); zero crossings give %.6f rad/s, "
         "closed form %.6f\n",
         emax, bound, w_zc, w);
  assert_true(emax < bound);
  assert_true(fabs(w_zc - w) / w < 1e-4); /* interpolation over T/200 samples */
  whirl_trajectory_free(tr);

  /* an offset at a slave that is not the master's rigid motion is refused */
  off[6 * NB + WHIRL_DOF_X] = 0.0;
  whirl_error_clear(&err);
  assert_int_equal(whirl_transient_solve(sys, &o, &tr, &err), WHIRL_EINVAL);
  printf("  inconsistent slave offset: %s\n", err.message);
  assert_non_null(strstr(err.message, "rigid link"));
  free(off);
  whirl_system_free(sys);
}

/* ---- 6. unbalance response ---------------------------------------------- */

/* Closed-form response at B, M and A (complex x amplitudes, forward circular:
 * y = -i x), undamped or with damping proportional to stiffness (c_i = β k_i
 * keeps the symmetric case decoupled). */
static void closed_form_unbalance(const rotor *r, double me, double W, double beta, double complex xs[3]) {
  double kt = r->k1 * r->a * r->a + r->k2 * r->b * r->b;
  double complex R = me * W * W / (r->k1 + r->k2 - r->m * W * W + I * W * beta * (r->k1 + r->k2));
  double complex Phi = r->b * me * W * W / (kt - (r->Jt - r->Jp) * W * W + I * W * beta * kt);
  xs[0] = R + r->b * Phi; /* B */
  xs[1] = R;              /* M */
  xs[2] = R - r->a * Phi; /* A */
}

static void test_unbalance_at_slave(void **state) {
  (void)state;
  const rotor *r = &SYMMETRIC;
  whirl_system *sys = rotor_system(r);
  assert_non_null(sys);
  const double me = 1e-4; /* [kg m] */
  const double speeds[3] = {200.0, 500.0, 900.0};
  const size_t probes[3] = {NB, NM, NA};
  whirl_unbalance ub = {.node = NB, .me = me, .phase = 0.0};
  whirl_response_opts o = {.speeds = speeds, .n_speeds = 3, .probes = probes, .n_probes = 3, .unbalances = &ub,
                           .n_unbalances = 1, .n_threads = 1};
  whirl_response *res = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_status s = whirl_response_solve(sys, &o, &res, &err);
  if (s) fprintf(stderr, "response: %s\n", err.message);
  assert_int_equal(s, WHIRL_OK);
  for (size_t k = 0; k < 3; k++) {
    double complex want[3];
    closed_form_unbalance(r, me, speeds[k], 0.0, want);
    for (size_t p = 0; p < 3; p++) {
      double complex x = res->x[p * 3 + k], y = res->y[p * 3 + k];
      double e = cabs(x - want[p]) / cabs(want[p]), ey = cabs(y - (-I * want[p])) / cabs(want[p]);
      printf("  Ω = %g, probe %zu: |x| = %.9g m, closed form %.9g, rel err %.2e / y %.2e\n", speeds[k], p, cabs(x),
             cabs(want[p]), e, ey);
      assert_true(e < 1e-10 && ey < 1e-10);
    }
  }
  whirl_response_free(res);
  whirl_system_free(sys);
}

/* The transient's unbalance at a slave node (spin angle as a state, the force
 * routed to the master): with stiffness-proportional damping c = β k and a
 * prescribed speed, the steady state is the closed form above.  A free mode
 * ω decays as e^{-β ω² t / 2}; after 40 periods of the slowest (conical, 447
 * rad/s) the start-up transient is e^{-β ω² t / 2} ≈ 1e-6 of its size
 * (taken as 10 times the steady amplitude, generously); compare the last
 * revolution.  Bound: that residue plus 100 rtol per period. */
static void test_transient_unbalance_at_slave(void **state) {
  (void)state;
  rotor r = SYMMETRIC;
  const double beta = 2.5e-4; /* [s]: ζ = β ω / 2 = 0.056 at 447 rad/s, 0.068 at 548 rad/s */
  r.c1 = beta * r.k1;
  r.c2 = beta * r.k2;
  whirl_model *md = rotor_model(&r);
  whirl_system *sys = assemble(md);
  assert_non_null(sys);
  const double me = 1e-4, W = 300.0;
  whirl_unbalance ub = {.node = NB, .me = me, .phase = 0.0};
  const size_t probes[1] = {NB};
  const double rtol = 1e-8, Tslow = 2 * WHIRL_PI / 447.2, Trev = 2 * WHIRL_PI / W;
  whirl_transient_opts o = whirl_transient_opts_default();
  o.spin = WHIRL_SPIN_PRESCRIBED;
  o.speed0 = W;
  o.unbalances = &ub;
  o.n_unbalances = 1;
  o.probes = probes;
  o.n_probes = 1;
  o.t_end = 40 * Tslow + Trev;
  o.dt_out = Trev / 100.0;
  o.rtol = rtol;
  o.atol_q = 1e-16;
  o.atol_v = 1e-13;
  /* start at rest at the static position (no gravity: 0) */
  whirl_trajectory *tr = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_status s = whirl_transient_solve(sys, &o, &tr, &err);
  if (s) fprintf(stderr, "transient: %s\n", err.message);
  assert_int_equal(s, WHIRL_OK);
  double complex want[3];
  closed_form_unbalance(&r, me, W, beta, want);
  double amp = cabs(want[0]), emax = 0.0;
  for (size_t k = 0; k < tr->n_samples; k++) {
    double t = tr->t[k];
    if (t < o.t_end - Trev) continue;
    double complex e = cexp(I * W * t);
    double xw = creal(want[0] * e), yw = creal(-I * want[0] * e);
    emax = fmax(emax, fmax(fabs(tr->q[6 * k] - xw), fabs(tr->q[6 * k + 1] - yw)));
  }
  double wc = sqrt((r.k1 * r.a * r.a + r.k2 * r.b * r.b) / r.Jt), t_cmp = o.t_end - Trev;
  double bound = (10.0 * exp(-0.5 * beta * wc * wc * t_cmp) + 100.0 * rtol * 40.0) * amp;
  printf("  transient unbalance at B: |x_B| closed form %.6g m, max error over the last revolution %.3g (bound %.3g)\n",
         amp, emax, bound);
  assert_true(emax < bound);
  whirl_trajectory_free(tr);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* ---- invalid links ------------------------------------------------------- */

static void expect_refused(whirl_model *md, const char *what, int line) {
  whirl_system *sys = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  assert_int_equal(whirl_system_assemble(md, &sys, &err), WHIRL_EINVAL);
  assert_null(sys);
  printf("  refused (%s): %s:%d:%d: %s\n", what, err.file, err.line, err.col, err.message);
  /* at the offending link, or (a chain involves two) naming the other one's line */
  char at[32];
  snprintf(at, sizeof at, "line %d", line);
  assert_true(err.line == line || strstr(err.message, at));
  assert_non_null(strstr(err.message, "rigid link"));
}

static void test_invalid_links(void **state) {
  (void)state;
  rotor r = COUPLED;
  /* slave == master */
  whirl_model *md = rotor_model(&r);
  size_t self[1] = {NM};
  whirl_rigid_link bad = {.master = NM, .n_slaves = 1, .slaves = self, .pos = {7, 3}};
  whirl_model_add_rigid_link(md, &bad, NULL);
  expect_refused(md, "own master", 7);
  whirl_model_free(md);
  /* a slave of two links */
  md = rotor_model(&r);
  whirl_node n4 = {.id = 4, .z = 0.5};
  size_t i4;
  whirl_model_add_node(md, &n4, &i4);
  size_t twice[1] = {NA};
  bad = (whirl_rigid_link){.master = i4, .n_slaves = 1, .slaves = twice, .pos = {9, 5}};
  whirl_model_add_rigid_link(md, &bad, NULL);
  expect_refused(md, "slave twice", 9);
  whirl_model_free(md);
  /* a chain: node 4 slave of B, B slave of M */
  md = rotor_model(&r);
  whirl_model_add_node(md, &n4, &i4);
  size_t chain[1] = {i4};
  bad = (whirl_rigid_link){.master = NB, .n_slaves = 1, .slaves = chain, .pos = {11, 1}};
  whirl_model_add_rigid_link(md, &bad, NULL);
  expect_refused(md, "chain", 11);
  whirl_model_free(md);
}

/* The model file models/rigid_rotor.yaml (rigid_links section): the same
 * coupled rotor, so the same closed-form frequencies; its slaves are the
 * file's nodes 2 and 3. */
static void test_model_file(void **state) {
  (void)state;
  char path[1024];
  snprintf(path, sizeof path, "%s/models/rigid_rotor.yaml", WHIRL_SOURCE_DIR);
  whirl_model *md = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_status s = whirl_model_load(path, &md, &err);
  if (s) fprintf(stderr, "%s:%d:%d: %s\n", err.file, err.line, err.col, err.message);
  assert_int_equal(s, WHIRL_OK);
  assert_int_equal(md->n_rigid_links, 1);
  assert_int_equal(md->rigid_links[0].n_slaves, 2);
  whirl_system *sys = assemble(md);
  assert_non_null(sys);
  assert_int_equal(sys->n, 6);
  double w[8], ref[2];
  closed_form_2dof(&COUPLED, ref); /* the file's numbers, as in the header comment */
  assert_int_equal(lateral_freqs(sys, 0.0, w, NULL, 8), 4);
  for (size_t k = 0; k < 4; k++) {
    double e = fabs(w[k] - ref[k / 2]) / ref[k / 2];
    printf("  models/rigid_rotor.yaml: %.9g rad/s, closed form %.9g, rel err %.2e\n", w[k], ref[k / 2], e);
    assert_true(e < 1e-10);
  }
  whirl_system_free(sys);
  whirl_model_free(md);

  /* an invalid link in a file is refused with its position (by validation,
   * or by the assembly if it slipped past) */
  const char *bad = "whirl: 1\nnodes:\n  - {id: 1, z: 0.0}\n  - {id: 2, z: 0.1}\nmasses:\n  - {node: 1, m: 1.0}\n"
                    "rigid_links:\n  - {master: 1, slaves: [2, 1]}\n";
  whirl_error_clear(&err);
  md = NULL;
  s = whirl_model_parse(bad, strlen(bad), "bad.yaml", &md, &err);
  if (s == WHIRL_OK) {
    whirl_system *sb = NULL;
    s = whirl_system_assemble(md, &sb, &err);
    whirl_system_free(sb);
  }
  printf("  own master in a file: %s:%d:%d: %s\n", err.file, err.line, err.col, err.message);
  assert_int_equal(s, WHIRL_EINVAL);
  assert_int_equal(err.line, 8);
  whirl_model_free(md);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rigid_rotor_coupled_frequencies),
      cmocka_unit_test(test_rigid_rotor_gyroscopic),
      cmocka_unit_test(test_rigid_rotor_one_bearing),
      cmocka_unit_test(test_stiff_shaft_cross_check),
      cmocka_unit_test(test_static_lever_rule),
      cmocka_unit_test(test_nl_element_at_slave),
      cmocka_unit_test(test_magnet_bearing_at_slave),
      cmocka_unit_test(test_transient_rigid_rotor),
      cmocka_unit_test(test_unbalance_at_slave),
      cmocka_unit_test(test_transient_unbalance_at_slave),
      cmocka_unit_test(test_invalid_links),
      cmocka_unit_test(test_model_file),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
