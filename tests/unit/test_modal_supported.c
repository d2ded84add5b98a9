/* A supported rotor has no rigid modes, however light its shaft.
 *
 * Bug (issue 3): the rigid rotor of tests/models/campbell_rigid_veering.yaml
 * with its shaft density lowered from 1 to 1e-3 kg/m³ reported its four
 * bearing modes (9.1 and 14.4 Hz) and the torsional one as "rigid".  The
 * frequency unit of the modal solver, ω_scale = sqrt(‖K̃‖/‖M̃‖) in DOFs
 * scaled to unit mass, is set by the lightest, stiffest DOFs (the shaft's
 * rotations: ~1e9 rad/s), and every eigenvalue below 1e-6 ω_scale was
 * collapsed into a rigid mode even though the connectivity analysis
 * (src/solve/modal_rigid.c) had found K nonsingular.
 *
 * Closed form (independent of the FE model): a rigid body of mass m and
 * transverse inertia Jt on lateral springs k1 at z = -a and k2 at z = +b from
 * its mass centre; per plane, with the bearing displacement x + z θ,
 *     V = ½ k1 (x - a θ)² + ½ k2 (x + b θ)²,
 *     K = [[k1 + k2, k2 b - k1 a], [k2 b - k1 a, k1 a² + k2 b²]],  M = diag(m, Jt),
 * ω² the roots of det(K - ω² M) = 0 (twice: x-θy and y-θx planes); axial
 * ω = sqrt(kz' / m), torsional ω = sqrt(kt' / Jp), where the thrust and
 * torsional supports at node 1 act through the shaft segment of length a in
 * series: kz' = 1 / (1/kz + a/(E A)), kt' = 1 / (1/kt + a/(G J)) (E A / a =
 * 7.8e9 N/m, G J / a = 9.4e5 N m: 1e-3 corrections).  The shaft's bending
 * (3 E I / a³ ~ 1.3e9 N/m against 8e3 N/m bearings) moves the lateral roots
 * by ~1e-5 relative and its mass and inertia (at most 7e-8 kg m² against
 * 6.5e-3) by ~1e-5 at rho = 1 kg/m³: REL = 1e-4. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/modal.h"
#include "whirl/model.h"
#include "whirl/system.h"

#define REL 1e-4

static const double m_ = 4.798, Jt = 6.657e-3, Jp = 6.509e-3;
static const double k1 = 8159, k2 = 7707, a_ = 0.053, b_ = 0.064, kz = 1.0e7, kt = 1.0e3;

/* The model of tests/models/campbell_rigid_veering.yaml with shaft density
 * rho [kg/m³] and bearing damping c [N s/m]. */
static whirl_system *rotor(double rho, double c) {
  char text[2048];
  snprintf(text, sizeof text,
           "whirl: 1\n"
           "materials:\n  - {name: s, E: 2.1e11, nu: 0.3, rho: %.17g}\n"
           "nodes:\n  - {id: 1, z: %.17g}\n  - {id: 2, z: 0.0}\n  - {id: 3, z: %.17g}\n"
           "rods:\n  - {nodes: [1, 2], od: 0.05, material: s}\n"
           "  - {nodes: [2, 3], od: 0.05, material: s}\n"
           "masses:\n  - {node: 2, m: %.17g, Jt: %.17g, Jp: %.17g}\n"
           "bearings:\n"
           "  - {node: 1, kxx: %.17g, kyy: %.17g, cxx: %.17g, cyy: %.17g, kzz: %.17g, ktor: %.17g}\n"
           "  - {node: 3, kxx: %.17g, kyy: %.17g, cxx: %.17g, cyy: %.17g}\n",
           rho, -a_, b_, m_, Jt, Jp, k1, k1, c, c, kz, kt, k2, k2, c, c);
  whirl_model *m = NULL;
  whirl_system *sys = NULL;
  whirl_error err;
  if (whirl_model_parse(text, strlen(text), "<light>", &m, &err)) fail_msg("parse: %s", err.message);
  if (whirl_model_validate(m, &err)) fail_msg("validate: %s", err.message);
  if (whirl_system_assemble(m, &sys, &err)) fail_msg("assemble: %s", err.message);
  whirl_model_free(m);
  return sys;
}

static int cmp_dbl(const void *x, const void *y) {
  double a = *(const double *)x, b = *(const double *)y;
  return (a > b) - (a < b);
}

static void check(double rho, double c, whirl_modal_method method) {
  whirl_system *sys = rotor(rho, c);
  whirl_modal_opts o = {.speed = 0.0, .n_modes = 4, .method = method};
  if (method == WHIRL_MODAL_DENSE) o.n_modes = 6;
  whirl_modes *r = NULL;
  whirl_error err;
  if (whirl_modal_solve(sys, &o, &r, &err)) fail_msg("modal: %s", err.message);
  /* closed form: lateral pair roots, axial, torsional */
  double K11 = k1 + k2, K12 = k2 * b_ - k1 * a_, K22 = k1 * a_ * a_ + k2 * b_ * b_;
  double A = m_ * Jt, B = -(K11 * Jt + K22 * m_), C = K11 * K22 - K12 * K12;
  double w1 = sqrt((-B - sqrt(B * B - 4 * A * C)) / (2 * A)), w2 = sqrt((-B + sqrt(B * B - 4 * A * C)) / (2 * A));
  const double pi = 3.14159265358979323846, E = 2.1e11, G = E / (2 * 1.3), d = 0.05;
  double EA = E * pi * d * d / 4, GJ = G * pi * d * d * d * d / 32;
  double kz_eff = 1 / (1 / kz + a_ / EA), kt_eff = 1 / (1 / kt + a_ / GJ);
  double want[6] = {w1, w1, w2, w2, sqrt(kt_eff / Jp), sqrt(kz_eff / m_)};
  qsort(want, 6, sizeof *want, cmp_dbl);
  double got[6];
  assert_true(r->n_modes >= o.n_modes);
  for (size_t k = 0; k < o.n_modes; k++) {
    if (r->mode[k].type == WHIRL_MODE_RIGID)
      fail_msg("rho %g, c %g, method %d: mode %zu reported rigid", rho, c, (int)method, k);
    got[k] = r->mode[k].wn;
  }
  assert_int_equal(r->stats.n_rigid, 0);
  qsort(got, o.n_modes, sizeof *got, cmp_dbl);
  for (size_t k = 0; k < o.n_modes; k++)
    if (!(fabs(got[k] - want[k]) <= REL * want[k]))
      fail_msg("rho %g, c %g, method %d: |λ_%zu| = %.10g, closed form %.10g", rho, c, (int)method, k,
               got[k], want[k]);
  whirl_modes_free(r);
  whirl_system_free(sys);
}

/* Undamped at rest (symmetric back ends) and damped (general back ends),
 * dense and sparse, from the density of the test model down to 1e-5 of it
 * (the reported 1e-3 among them).  Damping 0.5 N s/m moves |λ| by O(ζ²) ~
 * 1e-6. */
static void test_light_shaft_no_rigid(void **state) {
  (void)state;
  const double rho[3] = {1.0, 1e-3, 1e-5};
  for (int i = 0; i < 3; i++)
    for (int damped = 0; damped < 2; damped++) {
      check(rho[i], damped ? 0.5 : 0.0, WHIRL_MODAL_DENSE);
      check(rho[i], damped ? 0.5 : 0.0, WHIRL_MODAL_SPARSE);
    }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_light_shaft_no_rigid),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
