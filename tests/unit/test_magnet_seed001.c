/* Seed 001 (MSc thesis "Numerical analysis of the non-linear behaviour of a
 * magnetic bearings vertical rotor", Politecnico di Torino; text in
 * ../shared/seeds/001_*.txt, numbers in ../shared/reference/
 * seed-001-magnetic-rotor.md): magnet numbers against the thesis.
 *
 *   - Table 4.5.1: bearings of 2+2 and 4+4 rings (stator 37/32 mm, rotor
 *     29.5/24.5 mm, 2 mm high, Br = 1.2 T, same direction, stator 1 mm below
 *     the rotor): axial force 21.2 / 21.7 N, axial stiffness 1.54e4 /
 *     1.63e4 N/m, radial stiffness -7707 / -8159 N/m, printed as +dF/du
 *     (whirl's K = -dF/du: K_zz = -1.54e4, K_xx = +7707).  The thesis used
 *     square rings of equal volume (its section 4); the rings of a stack are
 *     taken as stacked touching (spacing 0): the text gives no spacer between
 *     magnets of a bearing, and with spacing 0 the square model reproduces
 *     all six numbers and the work-area limits.
 *   - Section 4.x work areas (same direction): stator position range where
 *     the rotor is lifted, axially unstable and radially stable: 1 pair
 *     -1.45..0 mm, 2: -2.35..0, 3: -3.24..0, 4: -3.88..0 (stator position =
 *     -offset).
 *   - Section 3: two 20 x 20 x 10 mm cuboids vs two Ø22.6 x 10 mm cylinders
 *     (equal volume and height, Br = 1.2 T) give "practically the same"
 *     force curves. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "whirl/magnet.h"

#define PI 3.14159265358979323846

static const whirl_magnet_ring ROTOR = {29.5e-3, 24.5e-3, 2e-3};
static const whirl_magnet_ring STATOR = {37e-3, 32e-3, 2e-3};

static whirl_magnet_eval eval(const whirl_magnet_stack_spec *s, double dx, double dz, unsigned what) {
  double d[3] = {dx, 0.0, dz};
  whirl_magnet_eval ev;
  whirl_error err;
  whirl_status st = whirl_magnet_stack_eval(s, d, what, &ev, &err);
  if (st) fprintf(stderr, "stack eval: %s\n", err.message);
  assert_int_equal(st, WHIRL_OK);
  return ev;
}

static whirl_magnet_stack_spec seed_spec(int n, double offset, int alt,
                                         const whirl_magnet_ring_model *m) {
  whirl_magnet_stack_spec s = {ROTOR, STATOR, n, 0.0, 1.2, alt, offset, m, 0.0};
  return s;
}

/* Square model with the thesis's printed (rounded to 0.1 mm) sides 32.8/28.4
 * and 26.1/21.7 mm: a touching same-direction stack of n rings is one ring
 * n h high (inner faces cancel), i.e. four signed cuboid pairs. */
static void printed_sides(int n, double offset, double out[3]) {
  const double S[2] = {32.8e-3, 28.4e-3}, R[2] = {26.1e-3, 21.7e-3}, H = n * 2e-3;
  double f = 0.0, kxx = 0.0, kzz = 0.0;
  for (int p = 0; p < 2; p++)
    for (int q = 0; q < 2; q++) {
      whirl_magnet_cuboid A = {{S[p], S[p], H}, {0, 0, 0}, 1.2};
      whirl_magnet_cuboid B = {{R[q], R[q], H}, {0, 0, offset}, 1.2};
      whirl_magnet_eval e;
      whirl_error err;
      assert_int_equal(whirl_magnet_cuboid_eval(&A, &B, WHIRL_MAGNET_STIFFNESS, &e, &err), WHIRL_OK);
      double sg = p == q ? 1.0 : -1.0;
      f += sg * e.f[2];
      kzz += sg * e.K[8];
      kxx += sg * e.K[0];
    }
  out[0] = f;
  out[1] = -kzz; /* thesis sign: +dF/du */
  out[2] = -kxx;
}

/* Table 4.5.1.  Bounds:
 *   square model (the thesis's method) within 0.5 %: the thesis prints 3
 *   significant digits for the force and the axial stiffness (rounding up to
 *   0.32 %); its stiffnesses are numerical, its constants unstated.  The
 *   comparison is sharp: rounding the square sides to the printed 0.1 mm
 *   changes the results by 3-4 % (computed below), so the thesis used the
 *   exact equal-area sides;
 *   circular model: below the thesis, by less than 2/sqrt(π) - 1 = 12.8 %.
 *   The equal-area square ring has the radial gap sqrt(π)/2 · 1.25 = 1.108 mm
 *   instead of 1.25 mm along its sides, and a boundary 2/sqrt(π) times
 *   longer; both raise its forces (the nested-ring interaction sits at the
 *   facing boundaries), partly offset at the corners where the gap is 1.57
 *   mm.  So the circular rings must come out lower, by at most about the
 *   boundary-length ratio (the same chord-length bound as in
 *   test_cuboid_vs_cylinder). */
static void test_thesis_bearings(void **state) {
  (void)state;
  const int nn[2] = {2, 4};
  const double thesis[2][3] = {{21.2, 1.54e4, -7707.0}, {21.7, 1.63e4, -8159.0}};
  const char *names[3] = {"axial force Fz [N]", "axial dFz/dz [N/m]", "radial dFx/dx [N/m]"};
  printf("seed 001, Table 4.5.1 (stator 1 mm below the rotor, same direction, Br 1.2 T, rings "
         "touching); stiffness as +dF/du like the thesis\n");
  printf("%-5s %-22s %10s %12s %8s %12s %8s %14s %8s\n", "rings", "quantity", "thesis",
         "square", "diff", "circular", "diff", "square@0.1mm", "diff");
  for (int c = 0; c < 2; c++) {
    int n = nn[c];
    whirl_magnet_stack_spec sq = seed_spec(n, 1e-3, 0, whirl_magnet_ring_square);
    whirl_magnet_stack_spec ci = seed_spec(n, 1e-3, 0, whirl_magnet_ring_circular);
    whirl_magnet_eval es = eval(&sq, 0, 0, WHIRL_MAGNET_STIFFNESS);
    whirl_magnet_eval ec = eval(&ci, 0, 0, WHIRL_MAGNET_STIFFNESS);
    double vs[3] = {es.f[2], -es.K[8], -es.K[0]}, vc[3] = {ec.f[2], -ec.K[8], -ec.K[0]}, vp[3];
    printed_sides(n, 1e-3, vp);
    for (int q = 0; q < 3; q++) {
      double t = thesis[c][q], ds = vs[q] / t - 1, dc = vc[q] / t - 1, dp = vp[q] / t - 1;
      printf("%-5d %-22s %10.5g %12.6g %+7.2f%% %12.6g %+7.2f%% %14.6g %+7.2f%%\n", n, names[q], t,
             vs[q], 100 * ds, vc[q], 100 * dc, vp[q], 100 * dp);
      assert_true(fabs(ds) < 5e-3);
      assert_true(fabs(ds) < 0.2 * fabs(dp)); /* exact sides, not the printed ones */
      assert_true(dc < 0.0 && dc > -(2.0 / sqrt(PI) - 1.0));
    }
  }
  /* the 1-pair value of the work-area table (11.3 N) is not at 1 mm */
  whirl_magnet_stack_spec one = seed_spec(1, 1e-3, 0, whirl_magnet_ring_square);
  whirl_magnet_eval e1 = eval(&one, 0, 0, 0), e07 = eval(&one, 0, -0.3e-3, 0);
  printf("1 pair, square: Fz %.3f N at 1 mm offset, %.3f N at 0.7 mm (thesis: 11.3 N)\n", e1.f[2],
         e07.f[2]);
  /* linearity of the radial force up to 1 mm (reference note: circular
   * within ~1 %, square softening a few per cent) */
  for (int mi = 0; whirl_magnet_ring_models[mi]; mi++)
    for (int c = 0; c < 2; c++) {
      whirl_magnet_stack_spec s = seed_spec(nn[c], 1e-3, 0, whirl_magnet_ring_models[mi]);
      whirl_magnet_eval k0 = eval(&s, 0, 0, WHIRL_MAGNET_STIFFNESS), f1 = eval(&s, 1e-3, 0, 0);
      printf("%-8s %d+%d: Fx(1 mm) = %.4f N, linear -Kxx*1mm = %.4f N, ratio %.4f\n",
             whirl_magnet_ring_model_name(whirl_magnet_ring_models[mi]), nn[c], nn[c], f1.f[0],
             -k0.K[0] * 1e-3, f1.f[0] / (-k0.K[0] * 1e-3));
    }
}

/* ---- work areas ----------------------------------------------------------- */

/* The work areas come from whirl_magnet_work_areas (magnet_work.c): offsets
 * in [lo, hi] where the rotor is lifted (Fz > 0), axially unstable
 * (K_zz < 0) and radially stable (K_xx > 0), scan in steps of `step` and
 * bisection of every sign change to 1e-8 m. */
typedef whirl_magnet_work_range range;

static int work_ranges(const whirl_magnet_stack_spec *s, double lo, double hi, double step, range *r, int max) {
  int n = 0;
  whirl_error err;
  assert_int_equal(whirl_magnet_work_areas(s, lo, hi, step, 0.0, r, max, &n, &err), WHIRL_OK);
  assert_true(n <= max);
  return n;
}

/* Thesis (same direction): the stator may sit 0..z* below the rotor, z* =
 * 1.45, 2.35, 3.24, 3.88 mm for 1..4 pairs; printed to 0.01 mm, read off a
 * sweep of unstated step.  The 2-pair limits of the square model (same
 * direction, and alternating: -1.24..0 and 3.94..10 mm) are asserted within
 * one printed digit (0.01 mm: half a digit of rounding plus up to half a
 * sweep step).  For nested coaxial rings K_xx = -K_zz/2, so radial stability
 * and axial instability coincide and z* is where Fz peaks.  The scan covers
 * the thesis's ±10 mm; its alternating-direction ranges are printed for
 * comparison (validation/seed001/magnets.md). */
static void test_work_area(void **state) {
  (void)state;
  const double thesis[4] = {1.45e-3, 2.35e-3, 3.24e-3, 3.88e-3};
  printf("work areas (rotor lifted, axially unstable, radially stable), offset range in mm "
         "(thesis stator position = -offset)\n");
  for (int alt = 0; alt <= 1; alt++)
    for (int n = 1; n <= 4; n++) {
      printf("%-11s n=%d:", alt ? "alternating" : "same", n);
      if (!alt) printf(" thesis 0..%.2f |", 1e3 * thesis[n - 1]);
      for (int mi = 0; whirl_magnet_ring_models[mi]; mi++) {
        whirl_magnet_stack_spec s = seed_spec(n, 0.0, alt, whirl_magnet_ring_models[mi]);
        range r[8];
        int k = work_ranges(&s, -10e-3, 10e-3, 0.05e-3, r, 8);
        printf(" %s:", whirl_magnet_ring_model_name(whirl_magnet_ring_models[mi]));
        for (int i = 0; i < k; i++)
          printf(" [%.3f, %.3f] (max %.1f N)", 1e3 * r[i].lo, 1e3 * r[i].hi, r[i].peak_fz);
        if (!alt) {
          /* same direction: one range from coplanar up to the force peak;
           * any other has the rotor stack wholly below the stator stack,
           * where the two attract like coaxial dipoles (lift, axially
           * unstable, radially stable: a valid but weak far-field range) */
          int near = -1;
          for (int i = 0; i < k; i++) {
            if (fabs(r[i].lo) < 1e-7) near = i;
            else assert_true(r[i].hi < -n * 2e-3);
          }
          assert_true(near >= 0);
          if (n == 2 && whirl_magnet_ring_models[mi] == whirl_magnet_ring_square)
            assert_true(fabs(r[near].hi - thesis[1]) <= 1e-5);
        } else if (n == 2 && whirl_magnet_ring_models[mi] == whirl_magnet_ring_square) {
          /* thesis, alternating, 2 pairs: stator at -1.24..0 and 3.94..10 mm */
          assert_int_equal(k, 2);
          assert_true(fabs(r[0].lo + 10e-3) < 1e-9 && fabs(r[0].hi + 3.94e-3) <= 1e-5);
          assert_true(fabs(r[1].lo) < 1e-7 && fabs(r[1].hi - 1.24e-3) <= 1e-5);
        }
        printf(" |");
      }
      printf("\n");
    }
}

/* ---- cuboid vs cylinder (thesis section 3) -------------------------------- */

/* Force on the upper magnet of two 20x20x10 mm cuboids (cub) and of two
 * Ø22.57x10 mm cylinders (cyl, equal volume and height: d = 40/sqrt(π) mm,
 * printed 22.6), centre offset (dx, dy, dz). */
static void pair_forces(double dx, double dy, double dz, double fc[3], double fy[3]) {
  whirl_magnet_cuboid a = {{20e-3, 20e-3, 10e-3}, {0, 0, 0}, 1.2};
  whirl_magnet_cuboid b = {{20e-3, 20e-3, 10e-3}, {dx, dy, dz}, 1.2};
  whirl_magnet_eval e;
  whirl_error err;
  assert_int_equal(whirl_magnet_cuboid_eval(&a, &b, 0, &e, &err), WHIRL_OK);
  memcpy(fc, e.f, sizeof e.f);
  double d = 40e-3 / sqrt(PI);
  whirl_magnet_stack_spec s = {{d, 0, 10e-3}, {d, 0, 10e-3}, 1, 0.0, 1.2, 0, dz,
                               whirl_magnet_ring_circular, 0.0};
  double u[3] = {dx, dy, 0.0};
  assert_int_equal(whirl_magnet_stack_eval(&s, u, 0, &e, &err), WHIRL_OK);
  memcpy(fy, e.f, sizeof e.f);
}

/* Max over a curve of |F_cyl - F_cub| per component, over max |F_cub|. */
typedef struct curve_diff {
  double dx, dz; /* worst component differences relative to the curve's max */
} curve_diff;

/* Bounds from the physics of the two limits:
 *   far apart, both are dipoles of the same moment (equal volume): equal;
 *   the first shape term is set by the mean square radius of the cross
 *   section, s²/6 for the square and R²/2 for the disk of equal area: their
 *   ratio is π/3, so the axial (coaxial) curves are asserted to differ by
 *   less than π/3 - 1 = 4.7 % at every gap;
 *   face to face at a small gap g, the charges act like sheets: the axial
 *   force -> J² A / (2 μ0), equal for equal areas, and the lateral force is
 *   set by how fast the overlap area changes, i.e. the chord facing the
 *   motion: the square's side s, the cylinder's diameter 2/sqrt(π) s, the
 *   square's diagonal sqrt(2) s.  So the lateral curves differ by less than
 *   2/sqrt(π) - 1 = 12.8 % (motion across a side) and sqrt(π/2) - 1 = 25.3 %
 *   (along a diagonal), and the difference shrinks with the gap. */
static void test_cuboid_vs_cylinder(void **state) {
  (void)state;
  double fc[3], fy[3], worst = 0.0;
  printf("cuboids 20x20x10 vs cylinders d 22.57x10 mm, Br 1.2 T: coaxial, axial gap g\n");
  printf("  %8s %12s %12s %9s\n", "g [mm]", "Fz cub [N]", "Fz cyl [N]", "rel diff");
  for (double g = 0.5e-3; g <= 45e-3; g *= 1.5) {
    pair_forces(0, 0, 10e-3 + g, fc, fy);
    double rel = fy[2] / fc[2] - 1;
    printf("  %8.2f %12.5f %12.5f %+8.2f%%\n", 1e3 * g, fc[2], fy[2], 100 * rel);
    worst = fmax(worst, fabs(rel));
  }
  printf("  max |rel diff| %.2f%% (bound pi/3 - 1 = %.2f%%)\n", 100 * worst, 100 * (PI / 3 - 1));
  assert_true(worst < PI / 3 - 1);

  printf("lateral offset x = 0..40 mm at axial gap g: max |F_cyl - F_cub| / max |F_cub| per "
         "component\n");
  const double gaps[4] = {1e-3, 2e-3, 4e-3, 8e-3};
  double prev_side = 1.0, prev_diag = 1.0;
  for (int k = 0; k < 4; k++) {
    double side[2] = {0, 0}, diag[2] = {0, 0}, mside[2] = {0, 0}, mdiag[2] = {0, 0};
    for (double x = 0.0; x <= 40e-3 + 1e-12; x += 0.5e-3) {
      pair_forces(x, 0, 10e-3 + gaps[k], fc, fy);
      side[0] = fmax(side[0], fabs(fy[0] - fc[0]));
      side[1] = fmax(side[1], fabs(fy[2] - fc[2]));
      mside[0] = fmax(mside[0], fabs(fc[0]));
      mside[1] = fmax(mside[1], fabs(fc[2]));
      double t = x / sqrt(2.0);
      pair_forces(t, t, 10e-3 + gaps[k], fc, fy);
      diag[0] = fmax(diag[0], fabs(hypot(fy[0], fy[1]) - hypot(fc[0], fc[1])));
      diag[1] = fmax(diag[1], fabs(fy[2] - fc[2]));
      mdiag[0] = fmax(mdiag[0], hypot(fc[0], fc[1]));
      mdiag[1] = fmax(mdiag[1], fabs(fc[2]));
    }
    double s0 = side[0] / mside[0], s1 = side[1] / mside[1], d0 = diag[0] / mdiag[0],
           d1 = diag[1] / mdiag[1];
    printf("  g %.0f mm: across a side: lateral %.2f%%, axial %.2f%%; along a diagonal: lateral "
           "%.2f%%, axial %.2f%%\n",
           1e3 * gaps[k], 100 * s0, 100 * s1, 100 * d0, 100 * d1);
    assert_true(fmax(s0, s1) < 2.0 / sqrt(PI) - 1.0);
    assert_true(fmax(d0, d1) < sqrt(PI / 2.0) - 1.0);
    assert_true(s0 < prev_side && d0 < prev_diag);
    prev_side = s0;
    prev_diag = d0;
  }

  /* the thesis's case: side by side at a fixed lateral offset, moved along
   * z (its offsets are not in the text).  Side by side, the relevant
   * lengths are the lateral extents (half side 10 mm, radius 11.3 mm, half
   * diagonal 14.1 mm), in the same ratios as the chords above, so the same
   * bounds apply; at (25, 25) mm the square corners face each other 7.1 mm
   * apart while the cylinders are 12.8 mm apart. */
  const double offs[3][2] = {{30e-3, 0.0}, {25e-3, 25e-3}, {40e-3, 0.0}};
  for (int k = 0; k < 3; k++) {
    double mc[3] = {0, 0, 0}, md[3] = {0, 0, 0};
    for (double z = -30e-3; z <= 30e-3 + 1e-12; z += 0.5e-3) {
      pair_forces(offs[k][0], offs[k][1], z, fc, fy);
      for (int i = 0; i < 3; i++) {
        mc[i] = fmax(mc[i], fabs(fc[i]));
        md[i] = fmax(md[i], fabs(fy[i] - fc[i]));
      }
    }
    double ex = md[0] / mc[0], ez = md[2] / mc[2];
    printf("side by side at (%.0f, %.0f) mm, z = -30..30 mm: max diff / max force: Fx %.2f%%, Fz "
           "%.2f%%\n",
           1e3 * offs[k][0], 1e3 * offs[k][1], 100 * ex, 100 * ez);
    double bound = offs[k][1] == 0.0 ? 2.0 / sqrt(PI) - 1.0 : sqrt(PI / 2.0) - 1.0;
    assert_true(ex < bound && ez < bound);
  }
}

/* Bug: the square-model torque at coplanar coaxial stacks (offset 0, the
 * centre of the thesis's ±10 mm sweeps) never converged ("magnet quadrature:
 * error 3.5e-22 of 2.7e-21 not below 1e-10 after 400 intervals"): the
 * moments vanish, so ∫|g| was rounding noise and the relative criterion
 * could not be met.  Independent result: a coaxial stack has no torque
 * (axial symmetry), and the force is that of the torque-free evaluation. */
static void test_square_coplanar_torque(void **state) {
  (void)state;
  for (int n = 1; n <= 4; n++)
    for (int alt = 0; alt < 2; alt++) {
      whirl_magnet_stack_spec s = seed_spec(n, 0.0, alt, whirl_magnet_ring_square);
      whirl_magnet_eval t = eval(&s, 0, 0, WHIRL_MAGNET_TORQUE | WHIRL_MAGNET_STIFFNESS);
      whirl_magnet_eval f = eval(&s, 0, 0, WHIRL_MAGNET_STIFFNESS);
      assert_true(fabs(t.torque[0]) < 1e-12 && fabs(t.torque[1]) < 1e-12 && fabs(t.torque[2]) < 1e-12); /* N m; 0.05 N m at 0.5 mm */
      assert_true(t.f[2] == f.f[2] && t.K[8] == f.K[8]);
    }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_thesis_bearings),
      cmocka_unit_test(test_work_area),
      cmocka_unit_test(test_cuboid_vs_cylinder),
      cmocka_unit_test(test_square_coplanar_torque),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
