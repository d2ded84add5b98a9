/* Tilted rotor stacks and the 5 x 5 rigid stack stiffness (magnet_tilt.c).
 *
 * Independent results used here:
 *   - Bulirsch's cel against its defining integral by Gauss-Legendre
 *     quadrature (Golub-Welsch nodes, test_magnet_quad.h);
 *   - at zero tilt, force and torque against the contour-integral circular
 *     model (magnet_ring_circular.c, itself verified against Hankel
 *     transforms and 4-D quadrature in test_magnet_ring.c): a different
 *     method (face charges of both stacks, no elliptic integrals);
 *   - at finite tilt, force and torque against a direct 4-D quadrature of
 *     the face-charge interaction σ1 σ2 / (4π μ0) ∫∫ (r2 - r1) / |r2 - r1|³
 *     over the stator faces and the tilted rotor faces, written here
 *     (Gauss-Legendre in the radii, trapezoid in the angles);
 *   - the tilt stiffness k_tt = -dTy/dθy against central differences of that
 *     4-D torque;
 *   - symmetry of the conservative stiffness: the coupling -dF/dθ (from
 *     tilted evaluations) equals -dT/du (from the contour model's torque
 *     under translation), two independent methods; axial symmetry
 *     (k_θxθx = k_θyθy, K_x,θy = -K_y,θx for coaxial stacks). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "physics/magnet_impl.h"
#include "test_magnet_quad.h"
#include "whirl/magnet.h"

#define PI 3.14159265358979323846

static const whirl_magnet_ring ROTOR = {29.5e-3, 24.5e-3, 2e-3};
static const whirl_magnet_ring STATOR = {37e-3, 32e-3, 2e-3};

static whirl_magnet_stack_spec seed_spec(int n, int alt, double offset) {
  whirl_magnet_stack_spec s = {ROTOR, STATOR, n, 0.0, 1.2, alt, offset, whirl_magnet_ring_circular, 0.0};
  return s;
}

/* cel by its definition, 64 x 32-point Gauss-Legendre panels on [0, π/2]
 * (p = 1e-4 puts a peak of width 0.01 at π/2) */
static double cel_ref(double kc, double p, double c, double s) {
  static double x[64 * 32], w[64 * 32];
  double sum = 0.0;
  assert_int_equal(tq_composite(0.0, 0.5 * PI, 64, 32, x, w), 0);
  for (int i = 0; i < 64 * 32; i++) {
    double c2 = cos(x[i]) * cos(x[i]), s2 = sin(x[i]) * sin(x[i]);
    sum += w[i] * (c * c2 + s * s2) / ((c2 + p * s2) * sqrt(c2 + kc * kc * s2));
  }
  return sum;
}

static void test_cel(void **state) {
  (void)state;
  const double cases[][4] = {{0.5, 1, 1, -1}, {0.9, 1, 1, -1}, {0.3, 0.04, 1, 0.2}, {0.7, 0.81, 1, 0.9},
                             {0.6, 1e-4, 1, 1e-2}, {0.95, 0.5, 1, -0.7}, {0.4, 0.0, 1, 0.0}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    double got = whirl_magnet_cel(cases[k][0], cases[k][1], cases[k][2], cases[k][3]);
    double ref = cel_ref(cases[k][0], cases[k][1], cases[k][2], cases[k][3]);
    printf("cel(%g, %g, %g, %g) = %.16g, quadrature %.16g\n", cases[k][0], cases[k][1], cases[k][2], cases[k][3],
           got, ref);
    assert_true(fabs(got - ref) <= 1e-13 * fmax(1.0, fabs(ref)));
  }
}

/* zero tilt: the face quadrature of the stator field equals the contour model */
static void test_zero_tilt_vs_contour(void **state) {
  (void)state;
  const double disp[][3] = {{0, 0, 0}, {0.5e-3, 0.2e-3, 0.3e-3}, {1.1e-3, 0, -0.8e-3}, {-0.3e-3, 0.6e-3, 2.5e-3}};
  /* rings, alternating: 1-ring stacks cannot alternate; 4+4 alternating
   * (170 ms per evaluation) is covered by test_stiffness5 */
  const int cases[6][2] = {{1, 0}, {2, 0}, {3, 0}, {4, 0}, {2, 1}, {3, 1}};
  double worst = 0.0;
  for (int c = 0; c < 6; c++)
      for (size_t d = 0; d < sizeof disp / sizeof disp[0]; d++) {
        int n = cases[c][0], alt = cases[c][1];
        whirl_magnet_stack_spec s = seed_spec(n, alt, 1e-3);
        double t[2] = {0, 0}, f[3], T[3], f2[3], T2[3];
        whirl_error err;
        assert_int_equal(whirl_magnet_stack_eval_tilted(&s, disp[d], t, f, T, &err), WHIRL_OK);
        assert_int_equal(whirl_magnet_stack_force(&s, disp[d], f2, T2, &err), WHIRL_OK);
        double fs = fmax(fabs(f2[2]), hypot(f2[0], f2[1])), ts = fmax(hypot(T2[0], T2[1]), 1e-3 * fs * 1e-2);
        for (int i = 0; i < 3; i++) {
          worst = fmax(worst, fabs(f[i] - f2[i]) / fs);
          worst = fmax(worst, fabs(T[i] - T2[i]) / ts);
        }
      }
  printf("zero tilt, 1..4 rings same, 2 and 3 alternating, 4 displacements: max rel. difference to the "
         "contour model %.2e\n",
         worst);
  assert_true(worst < 1e-8);
}

/* ---- direct 4-D quadrature of a tilted rotor stack ----------------------- */

typedef struct face {
  double ri, ro, z, sigma;
} face;

/* charged faces of n touching rings (same direction: the stack is one tall ring) */
static int faces_of(const whirl_magnet_ring *r, int n, double zc, face *out) {
  double H = n * r->h;
  out[0] = (face){0.5 * r->id, 0.5 * r->od, zc - 0.5 * H, -1.2};
  out[1] = (face){0.5 * r->id, 0.5 * r->od, zc + 0.5 * H, 1.2};
  return 2;
}

/* Force and torque about the rotor centre on the rotor stack (n same-direction
 * rings, offset, displacement d, rotation vector (tx, ty, 0)). */
static void brute(int n, double offset, const double d[3], double tx, double ty, double F[3], double T[3]) {
  enum { NR = 16, NP = 224 };
  face fs[2], fr[2];
  double zc = offset + d[2];
  faces_of(&STATOR, n, 0.0, fs);
  faces_of(&ROTOR, n, zc, fr);
  double t = hypot(tx, ty), nx = t > 0 ? tx / t : 1, ny = t > 0 ? ty / t : 0, c = cos(t), s = sin(t), v = 1 - c;
  double R[9] = {c + nx * nx * v, nx * ny * v, ny * s, nx * ny * v, c + ny * ny * v, -nx * s, -ny * s, nx * s, c};
  double gx[NR], gw[NR];
  assert_int_equal(tq_gauss_legendre(NR, gx, gw), 0);
  static double P1[NR * NP][3], W1[NR * NP], P2[NR * NP][3], Q2[NR * NP][3], W2[NR * NP];
  memset(F, 0, 3 * sizeof *F);
  memset(T, 0, 3 * sizeof *T);
  for (int a = 0; a < 2; a++) {
    int m = 0;
    for (int i = 0; i < NR; i++) {
      double r = fs[a].ri + 0.5 * (fs[a].ro - fs[a].ri) * (gx[i] + 1), wr = 0.5 * (fs[a].ro - fs[a].ri) * gw[i] * r;
      for (int j = 0; j < NP; j++, m++) {
        double ph = 2 * PI * (j + 0.5) / NP; /* shifted against the rotor nodes */
        P1[m][0] = r * cos(ph);
        P1[m][1] = r * sin(ph);
        P1[m][2] = fs[a].z;
        W1[m] = wr * 2 * PI / NP;
      }
    }
    for (int b = 0; b < 2; b++) {
      int q = 0;
      for (int i = 0; i < NR; i++) {
        double r = fr[b].ri + 0.5 * (fr[b].ro - fr[b].ri) * (gx[i] + 1), wr = 0.5 * (fr[b].ro - fr[b].ri) * gw[i] * r;
        for (int j = 0; j < NP; j++, q++) {
          double ph = 2 * PI * j / NP, p[3] = {r * cos(ph), r * sin(ph), fr[b].z - zc};
          for (int k = 0; k < 3; k++) {
            Q2[q][k] = R[3 * k] * p[0] + R[3 * k + 1] * p[1] + R[3 * k + 2] * p[2];
            P2[q][k] = Q2[q][k] + (k < 2 ? d[k] : zc);
          }
          W2[q] = wr * 2 * PI / NP;
        }
      }
      double cst = fs[a].sigma * fr[b].sigma / (4 * PI * WHIRL_MAGNET_MU0);
      for (int q2 = 0; q2 < q; q2++) {
        double gxs = 0, gys = 0, gzs = 0;
        for (int p1 = 0; p1 < m; p1++) {
          double X = P2[q2][0] - P1[p1][0], Y = P2[q2][1] - P1[p1][1], Z = P2[q2][2] - P1[p1][2];
          double r2 = X * X + Y * Y + Z * Z, k = W1[p1] / (r2 * sqrt(r2));
          gxs += k * X;
          gys += k * Y;
          gzs += k * Z;
        }
        double g[3] = {cst * W2[q2] * gxs, cst * W2[q2] * gys, cst * W2[q2] * gzs};
        for (int k = 0; k < 3; k++) F[k] += g[k];
        T[0] += Q2[q2][1] * g[2] - Q2[q2][2] * g[1];
        T[1] += Q2[q2][2] * g[0] - Q2[q2][0] * g[2];
        T[2] += Q2[q2][0] * g[1] - Q2[q2][1] * g[0];
      }
    }
  }
}

static void test_tilt_vs_4d(void **state) {
  (void)state;
  const double d[3] = {0.3e-3, -0.1e-3, 0.2e-3};
  const double tilts[][2] = {{0.0, 0.0}, {0.01, -0.02}, {0.0, 0.04}};
  for (int n = 1; n <= 2; n++)
    for (size_t k = 0; k < 3; k++) {
      whirl_magnet_stack_spec s = seed_spec(n, 0, 1e-3);
      double f[3], T[3], fb[3], Tb[3];
      whirl_error err;
      assert_int_equal(whirl_magnet_stack_eval_tilted(&s, d, tilts[k], f, T, &err), WHIRL_OK);
      brute(n, 1e-3, d, tilts[k][0], tilts[k][1], fb, Tb);
      double fs = fabs(fb[2]), ts = hypot(Tb[0], Tb[1]), ef = 0, et = 0;
      for (int i = 0; i < 3; i++) {
        ef = fmax(ef, fabs(f[i] - fb[i]) / fs);
        et = fmax(et, fabs(T[i] - Tb[i]) / ts);
      }
      printf("%d+%d rings, tilt (%g, %g) rad: F (%.8g, %.8g, %.8g) N, 4-D (%.8g, %.8g, %.8g); T (%.8g, %.8g, "
             "%.3g) N m, 4-D (%.8g, %.8g, %.3g); rel. diff %.1e / %.1e\n",
             n, n, tilts[k][0], tilts[k][1], f[0], f[1], f[2], fb[0], fb[1], fb[2], T[0], T[1], T[2], Tb[0], Tb[1],
             Tb[2], ef, et);
      assert_true(ef < 1e-7 && et < 1e-7);
    }
}

/* 5 x 5 stiffness: coupling symmetry (two methods), axial symmetry, and
 * k_tt against differences of the 4-D torque */
static void test_stiffness5(void **state) {
  (void)state;
  const int cases[5][2] = {{1, 0}, {2, 0}, {4, 0}, {2, 1}, {4, 1}}; /* rings, alternating */
  for (int c = 0; c < 5; c++)
      for (int dd = 0; dd < (c == 4 ? 1 : 2); dd++) { /* 4+4 alternating: 1.4 s per K, centred only */
        int n = cases[c][0], alt = cases[c][1];
        whirl_magnet_stack_spec s = seed_spec(n, alt, 1e-3);
        double d[3] = {dd ? 0.5e-3 : 0.0, 0.0, dd ? 0.2e-3 : 0.0}, K[25];
        whirl_error err;
        assert_int_equal(whirl_magnet_stack_stiffness5(&s, d, K, &err), WHIRL_OK);
        double scale = fmax(fabs(K[4]), fabs(K[5 * 1 + 3])), worst = 0.0;
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 2; j++) worst = fmax(worst, fabs(K[5 * i + 3 + j] - K[5 * (3 + j) + i]));
        worst /= scale;
        double tt = fabs(K[5 * 3 + 4] - K[5 * 4 + 3]) / fabs(K[5 * 3 + 3]);
        printf("%d+%d %-11s dx %.1f mm: k_txtx %.6g k_tyty %.6g N m/rad, K_x,ty %.6g N/rad, K_ty,x %.6g N; coupling "
               "asymmetry %.1e, tilt-block asymmetry %.1e\n",
               n, n, alt ? "alternating" : "same", 1e3 * d[0], K[18], K[24], K[4], K[20], worst, tt);
        assert_true(worst < 1e-6);
        assert_true(tt < 1e-6);
        if (!dd) {
          assert_true(fabs(K[18] - K[24]) < 1e-8 * fabs(K[24]));
          assert_true(fabs(K[4] + K[5 * 1 + 3]) < 1e-8 * fabs(K[4]));
        }
      }
  /* k_tt of the 2+2 seed stack, centred, against the 4-D torque */
  whirl_magnet_stack_spec s = seed_spec(2, 0, 1e-3);
  double d[3] = {0, 0, 0}, K[25], F[3], Tp[3], Tm[3], Tp2[3], Tm2[3], h = 2e-3;
  whirl_error err;
  assert_int_equal(whirl_magnet_stack_stiffness5(&s, d, K, &err), WHIRL_OK);
  brute(2, 1e-3, d, 0, h, F, Tp);
  brute(2, 1e-3, d, 0, -h, F, Tm);
  brute(2, 1e-3, d, 0, 2 * h, F, Tp2);
  brute(2, 1e-3, d, 0, -2 * h, F, Tm2);
  double ktt = -(8 * (Tp[1] - Tm[1]) - (Tp2[1] - Tm2[1])) / (12 * h);
  printf("2+2 centred: k_tyty %.8g N m/rad, from the 4-D torque at +-2, +-4 mrad %.8g\n", K[24], ktt);
  assert_true(fabs(K[24] - ktt) < 1e-5 * fabs(ktt));
}

static void test_refusals(void **state) {
  (void)state;
  whirl_magnet_stack_spec s = seed_spec(2, 0, 1e-3);
  double d[3] = {0, 0, 0}, t[2] = {0, 0.2}, f[3], T[3], K[25];
  whirl_error err;
  /* 0.2 rad: a 4 mm tall rotor stack of radius 14.75 mm swings 2.9 mm at its ends: contact */
  assert_int_equal(whirl_magnet_stack_eval_tilted(&s, d, t, f, T, &err), WHIRL_EINVAL);
  t[1] = 0.6;
  assert_int_equal(whirl_magnet_stack_eval_tilted(&s, d, t, f, T, &err), WHIRL_EINVAL);
  t[1] = NAN;
  assert_int_equal(whirl_magnet_stack_eval_tilted(&s, d, t, f, T, &err), WHIRL_EINVAL);
  s.model = whirl_magnet_ring_square;
  t[1] = 0.01;
  assert_int_equal(whirl_magnet_stack_eval_tilted(&s, d, t, f, T, &err), WHIRL_EINVAL);
  /* the square model still gives the translation block and -dT/du, NAN tilt columns */
  assert_int_equal(whirl_magnet_stack_stiffness5(&s, d, K, &err), WHIRL_OK);
  assert_true(isnan(K[24]) && isnan(K[4]) && isfinite(K[20]) && isfinite(K[0]));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_cel),
      cmocka_unit_test(test_zero_tilt_vs_contour),
      cmocka_unit_test(test_tilt_vs_4d),
      cmocka_unit_test(test_stiffness5),
      cmocka_unit_test(test_refusals),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
