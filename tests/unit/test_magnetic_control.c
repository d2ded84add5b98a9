/* The magnetic-control element (PD + Bouc-Wen, src/physics/nl_magnetic_control.c)
 * against independent results:
 *   - Jacobians df/dq, df/dq' against central differences taken here;
 *   - pure PD (η = 1) on a point mass m, through assembly, the static
 *     operating point and whirl_system_linearize: modal frequency √(kp/m)
 *     and damping ratio kd / (2 √(kp m)) (single-DOF oscillator);
 *   - Bouc-Wen with n = 1 along a prescribed monotone path u = V t from
 *     z = 0 (state_rate integrated here by classical RK4): the closed form
 *     z(u) = kz/(β+σ) (1 - exp(-(β+σ) u)) of dz/du = kz - (β+σ) z; the
 *     unloading branch (u' < 0) from the turning point (u1, z1):
 *     dz/du = kz - (σ-β) z while z > 0, then kz + (β+σ) z (the mirror of
 *     loading) once z < 0, each solved in closed form here;
 *   - energy per cycle of u = A sin(Ω t): the loop area ∮ z du of the
 *     steady loop, integrated analytically over the closed-form branches
 *     (with the turning value z_m from the periodicity condition solved by
 *     bisection), and the work ∮ -f du = kd π A² Ω + (1 - η) ∮ z du. */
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
#include "whirl/nl_elements.h"
#include "whirl/static.h"
#include "whirl/system.h"

#define PI 3.14159265358979323846

static const whirl_magnetic_control MC = {.node = 0, .to = 1, .kp = 8e4, .kd = 40.0, .x0 = 2e-5, .y0 = -1e-5,
                                          .eta = 0.6, .kz = 1e5, .beta = 3e3, .sigma = 2e3, .n = 1.0};

static void test_jacobians(void **state) {
  (void)state;
  whirl_error err;
  void *p = NULL;
  whirl_magnetic_control mc = MC;
  for (int twonode = 0; twonode < 2; twonode++) {
    mc.to = twonode ? 1 : WHIRL_GROUND;
    assert_int_equal(whirl_nl_magnetic_control_params(&mc, &p, &err), WHIRL_OK);
    const size_t nd = twonode ? 12 : 6;
    assert_int_equal(whirl_nl_magnetic_control.n_states(p), 2);
    double q[12], qd[12], s[2] = {3.0, -7.0};
    for (size_t i = 0; i < 12; i++) {
      q[i] = 1e-5 * sin(1.0 + (double)i);
      qd[i] = 1e-2 * cos(2.0 + (double)i);
    }
    whirl_nl_point x = {.q = q, .qd = qd, .s = s};
    double f[12], J[144], Jd[144];
    assert_int_equal(whirl_nl_magnetic_control.force(p, &x, f, J, Jd, &err), WHIRL_OK);
    /* the law itself, node side */
    const double ux = q[0] - (twonode ? q[6] : 0), udx = qd[0] - (twonode ? qd[6] : 0);
    const double fx = -mc.kd * udx - mc.eta * mc.kp * (ux - mc.x0) - (1 - mc.eta) * s[0];
    assert_true(fabs(f[0] - fx) <= 1e-12 * fabs(fx));
    if (twonode) assert_true(f[6] == -f[0] && f[7] == -f[1]);
    for (int which = 0; which < 2; which++)
      for (size_t j = 0; j < nd; j++) {
        double qp[12], qm[12], fp[12], fm[12];
        const double h = which ? 1e-4 : 1e-8;
        memcpy(qp, which ? qd : q, sizeof qp);
        memcpy(qm, which ? qd : q, sizeof qm);
        qp[j] += h;
        qm[j] -= h;
        whirl_nl_point xp = x, xm = x;
        if (which) xp.qd = qp, xm.qd = qm;
        else xp.q = qp, xm.q = qm;
        assert_int_equal(whirl_nl_magnetic_control.force(p, &xp, fp, NULL, NULL, &err), WHIRL_OK);
        assert_int_equal(whirl_nl_magnetic_control.force(p, &xm, fm, NULL, NULL, &err), WHIRL_OK);
        for (size_t i = 0; i < nd; i++) {
          const double fd = (fp[i] - fm[i]) / (2 * h), an = (which ? Jd : J)[j * nd + i];
          assert_true(fabs(an - fd) <= 1e-7 * (mc.kp + mc.kd));
        }
      }
    whirl_nl_magnetic_control.free_params(p);
  }
  /* eta = 1: no states; bad parameters */
  mc.eta = 1.0;
  assert_int_equal(whirl_nl_magnetic_control_params(&mc, &p, &err), WHIRL_OK);
  assert_int_equal(whirl_nl_magnetic_control.n_states(p), 0);
  whirl_nl_magnetic_control.free_params(p);
  mc.eta = 1.5;
  assert_int_equal(whirl_nl_magnetic_control_params(&mc, &p, &err), WHIRL_EINVAL);
  assert_non_null(strstr(err.message, "eta"));
  mc.eta = 0.5;
  mc.n = 0.5;
  assert_int_equal(whirl_nl_magnetic_control_params(&mc, &p, &err), WHIRL_EINVAL);
}

/* Pure PD on a point mass: a single-DOF oscillator per lateral axis. */
static void test_pd_point_mass_modes(void **state) {
  (void)state;
  const double m = 2.0, kp = 8e4, kd = 40.0;
  whirl_model *md = whirl_model_new("pd-test");
  whirl_node nd = {.id = 1, .z = 0.0};
  whirl_mass ms = {.node = 0, .m = m};
  whirl_bearing bz = {.node = 0, .to = WHIRL_GROUND, .kzz = 2e3}; /* axial support only */
  whirl_magnetic_control mc = {.node = 0, .to = WHIRL_GROUND, .kp = kp, .kd = kd, .x0 = 1e-4, .y0 = 0.0,
                               .eta = 1.0, .n = 1.0};
  whirl_error err;
  assert_int_equal(whirl_model_add_node(md, &nd, NULL), WHIRL_OK);
  assert_int_equal(whirl_model_add_mass(md, &ms, NULL), WHIRL_OK);
  assert_int_equal(whirl_model_add_bearing(md, &bz, NULL), WHIRL_OK);
  assert_int_equal(whirl_model_add_magnetic_control(md, &mc, NULL), WHIRL_OK);
  md->gravity[1] = -9.81;
  whirl_system *sys = NULL, *lin = NULL;
  assert_int_equal(whirl_system_assemble(md, &sys, &err), WHIRL_OK);
  assert_int_equal(sys->n_nl, 1);
  assert_string_equal(sys->nl[0].type->name, "magnetic_control");
  /* static point: x at the set point, y sagging by m g / kp below it */
  whirl_static_result *op = NULL;
  assert_int_equal(whirl_static_solve_nonlinear(sys, NULL, &op, NULL, &err), WHIRL_OK);
  assert_true(fabs(op->q[0] - 1e-4) <= 1e-15);
  assert_true(fabs(op->q[1] - (-m * 9.81 / kp)) <= 1e-12 * m * 9.81 / kp);
  assert_int_equal(whirl_system_linearize(sys, op->q, 0.0, &lin, &err), WHIRL_OK);
  whirl_modal_opts mo = {.speed = 0.0, .n_modes = 0, .method = WHIRL_MODAL_DENSE};
  whirl_modes *modes = NULL;
  assert_int_equal(whirl_modal_solve(lin, &mo, &modes, &err), WHIRL_OK);
  const double wn = sqrt(kp / m), zeta = kd / (2 * sqrt(kp * m));
  int found = 0;
  for (size_t k = 0; k < modes->n_modes; k++) {
    printf("mode %zu: wn %.9g rad/s, zeta %.9g (expected %.9g, %.9g)\n", k, modes->mode[k].wn, modes->mode[k].zeta,
           wn, zeta);
    if (fabs(modes->mode[k].wn - wn) <= 1e-9 * wn) {
      assert_true(fabs(modes->mode[k].zeta - zeta) <= 1e-9);
      found++;
    }
  }
  assert_int_equal(found, 2); /* x and y */
  whirl_modes_free(modes);
  whirl_static_result_free(op);
  whirl_system_free(lin);
  whirl_system_free(sys);
  whirl_model_free(md);
}

/* ---- Bouc-Wen along prescribed paths (RK4 of the element's state_rate) ----- */

typedef struct path {
  double A, W, V; /* u = A sin(W t) when A > 0, else u = V t */
} path;

static void path_at(const path *p, double t, double *u, double *ud) {
  if (p->A > 0) {
    *u = p->A * sin(p->W * t);
    *ud = p->A * p->W * cos(p->W * t);
  } else {
    *u = p->V * t;
    *ud = p->V;
  }
}

/* y = (z_x, W): z_x and the work ∫ -f_x u' dt. */
static void rhs(const void *prm, const path *p, double t, const double y[2], double dy[2]) {
  double u, ud, q[6] = {0}, qd[6] = {0}, s[2] = {y[0], 0.0}, sd[2], f[6];
  path_at(p, t, &u, &ud);
  q[0] = u;
  qd[0] = ud;
  whirl_nl_point x = {.t = t, .q = q, .qd = qd, .s = s};
  whirl_error err;
  assert_int_equal(whirl_nl_magnetic_control.state_rate(prm, &x, sd, &err), WHIRL_OK);
  assert_int_equal(whirl_nl_magnetic_control.force(prm, &x, f, NULL, NULL, &err), WHIRL_OK);
  dy[0] = sd[0];
  dy[1] = -f[0] * ud;
}

static void rk4(const void *prm, const path *p, double *t, double y[2], double h, int steps) {
  for (int k = 0; k < steps; k++) {
    double k1[2], k2[2], k3[2], k4[2], yt[2];
    rhs(prm, p, *t, y, k1);
    for (int i = 0; i < 2; i++) yt[i] = y[i] + 0.5 * h * k1[i];
    rhs(prm, p, *t + 0.5 * h, yt, k2);
    for (int i = 0; i < 2; i++) yt[i] = y[i] + 0.5 * h * k2[i];
    rhs(prm, p, *t + 0.5 * h, yt, k3);
    for (int i = 0; i < 2; i++) yt[i] = y[i] + h * k3[i];
    rhs(prm, p, *t + h, yt, k4);
    for (int i = 0; i < 2; i++) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    *t += h;
  }
}

static void test_bouc_wen_branches(void **state) {
  (void)state;
  whirl_magnetic_control mc = MC;
  mc.to = WHIRL_GROUND;
  mc.x0 = 0.0;
  void *prm = NULL;
  whirl_error err;
  assert_int_equal(whirl_nl_magnetic_control_params(&mc, &prm, &err), WHIRL_OK);
  const double kz = mc.kz, b = mc.beta, s = mc.sigma, lam = b + s, V = 0.01; /* [m/s] */
  /* loading from z = 0 to u1 = 1 mm (λ u1 = 5) */
  path up = {0, 0, V};
  double t = 0, y[2] = {0, 0}, worst = 0;
  const int per = 2000;                 /* steps per 0.1 mm */
  for (int k = 1; k <= 10; k++) {
    rk4(prm, &up, &t, y, 1e-4 / V / per, per);
    const double u = V * t, zc = kz / lam * (1 - exp(-lam * u));
    worst = fmax(worst, fabs(y[0] - zc) / (kz / lam));
    assert_true(fabs(y[0] - zc) <= 1e-10 * kz / lam);
  }
  printf("loading: worst |z - closed form| / z_sat = %.2e\n", worst);
  /* unloading from (u1, z1) */
  const double u1 = V * t, z1 = y[0], g = s - b; /* g < 0 here */
  const double ustar = u1 - log((-kz / g) / (z1 - kz / g)) / g; /* z = 0 on the z > 0 branch */
  path down = {0, 0, -V};
  double td = -u1 / V, yd[2] = {z1, 0}; /* u = -V td = u1 */
  worst = 0;
  for (int k = 1; k <= 16; k++) {
    rk4(prm, &down, &td, yd, 1e-4 / V / per, per);
    const double u = -V * td;
    const double zc = u > ustar ? kz / g + (z1 - kz / g) * exp(-g * (u - u1))
                                : -kz / lam * (1 - exp(lam * (u - ustar)));
    if (fabs(u - ustar) < 2e-5) continue; /* the kink falls inside an RK4 step */
    worst = fmax(worst, fabs(yd[0] - zc) / (kz / lam));
    assert_true(fabs(yd[0] - zc) <= 1e-8 * kz / lam);
  }
  printf("unloading: u* = %.9g m, worst |z - closed form| / z_sat = %.2e\n", ustar, worst);
  whirl_nl_magnetic_control.free_params(prm);
}

/* Steady loop of u = A sin(Ω t): closed-form loading branch from (-A, -z_m). */
static double loop_zA(double zm, double A, double kz, double b, double s, double *area) {
  const double g = s - b, lam = b + s;
  /* z < 0: z = -kz/g + (-zm + kz/g) e^{g (u + A)}, zero at u0 */
  const double a1 = -kz / g, b1 = -zm + kz / g;
  const double u0 = -A + log(-a1 / b1) / g;
  const double S = kz / lam;
  const double zA = S * (1 - exp(-lam * (A - u0)));
  if (area) {
    const double I1 = a1 * (u0 + A) + b1 * (exp(g * (u0 + A)) - 1) / g;
    const double I2 = S * (A - u0) - S * (1 - exp(-lam * (A - u0))) / lam;
    *area = 2 * (I1 + I2);
  }
  return zA;
}

static void test_bouc_wen_energy_per_cycle(void **state) {
  (void)state;
  whirl_magnetic_control mc = MC;
  mc.to = WHIRL_GROUND;
  mc.x0 = 0.0;
  void *prm = NULL;
  whirl_error err;
  assert_int_equal(whirl_nl_magnetic_control_params(&mc, &prm, &err), WHIRL_OK);
  const double A = 1e-3, W = 50.0;
  /* z_m: periodicity z(A) = z_m, bisection on (0, z_sat) */
  double lo = 1e-9, hi = mc.kz / (mc.beta + mc.sigma) * (1 - 1e-12);
  for (int it = 0; it < 200; it++) {
    const double mid = 0.5 * (lo + hi);
    if (loop_zA(mid, A, mc.kz, mc.beta, mc.sigma, NULL) > mid) lo = mid;
    else hi = mid;
  }
  double area;
  const double zm = 0.5 * (lo + hi);
  loop_zA(zm, A, mc.kz, mc.beta, mc.sigma, &area);
  /* RK4: 4 cycles to settle, then one measured */
  path p = {A, W, 0};
  const int per = 40000;
  const double h = 2 * PI / W / per;
  double t = 0, y[2] = {0, 0};
  rk4(prm, &p, &t, y, h, 4 * per);
  const double W0 = y[1], zstart = y[0];
  /* the work of the z part alone: ∮ z du, from the same run: W_total - damping part */
  rk4(prm, &p, &t, y, h, per);
  const double work = y[1] - W0;
  const double expect = mc.kd * PI * A * A * W + (1 - mc.eta) * area;
  printf("loop: z_m = %.9g N, area %.9g J, work per cycle %.9g J (expected %.9g J), z drift %.2e N\n", zm, area, work,
         expect, y[0] - zstart);
  assert_true(fabs(y[0] - zstart) <= 1e-9 * zm);  /* periodic */
  assert_true(fabs(work - expect) <= 1e-8 * expect);
  assert_true(area > 0);
  whirl_nl_magnetic_control.free_params(prm);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_jacobians), cmocka_unit_test(test_pd_point_mass_modes),
                                     cmocka_unit_test(test_bouc_wen_branches),
                                     cmocka_unit_test(test_bouc_wen_energy_per_cycle)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
