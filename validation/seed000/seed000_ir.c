/* Seed 000, the 1:2 internal resonance with whirl's own film (validation/seed000/README.md).
 *
 *   seed000_ir tune C Q0 KD            kp that puts the damped frequencies at exactly 1:2 and
 *                                      the model-file numbers (viscosity, set point, load)
 *   seed000_ir predict C Q0 KD KP F... multiple-scales (first-order averaging) prediction at
 *                                      the forcing amplitudes F (Fy sin(W t), W = omega2)
 *   seed000_ir plot C Q0 KD KP DATA OUT.png   the prediction against whirl transients
 *
 * Model (dimensionless, the chapter's units: spin 1, c = 1, m = 1): long pi-film bearing with
 * K = 12 mu R^3 L / c^2 = 2 C (R = 2, L = 1: mu = C / 48), PD control
 * f = -kd u' - kp (u - u0) with the set point u0 at the static equilibrium (the chapter's
 * F_x = -alpha_m x' - gamma_m (x - x0)), static load Q0 along -y carried by the film alone.
 *
 * Off the centre the film force has quadratic terms (its odd symmetry about the centre is
 * broken by the static eccentricity).  With X = (x, y, x', y') - equilibrium,
 *     X' = A X + N(X) + F(t),   N = (0, 0, H[X, X] / 2),   H_ijk = d2 f_i / dX_j dX_k,
 * H from central differences of whirl's analytic film Jacobian (whirl_film_force_xy) -- the
 * force law of the engine, not a separate formula; the printed asymmetry H_ijk - H_ikj is
 * the differencing error.  Right/left eigenvectors A v_j = lambda_j v_j, w_j^T A = lambda_j
 * w_j^T, w_j^T v_j = 1; X = sum_j (xi_j v_j + cc).  Averaging over the fast phase with
 * xi_1 ~ exp(i W t / 2), xi_2 ~ exp(i W t) (Nayfeh & Mook, Nonlinear Oscillations, 6.5.1, in
 * complex first-order form so that the film's non-symmetric stiffness and damping need no
 * special treatment) keeps
 *     xi_1' = lambda_1 xi_1 + G1 conj(xi_1) xi_2,        G1 = w_1^T (0, 0, H[conj v_1, v_2])
 *     xi_2' = lambda_2 xi_2 + G2 xi_1^2 + F2 e^{iWt},    G2 = w_2^T (0, 0, H[v_1, v_1] / 2)
 * with F2 = w_2^T (0, 0, 0, Fy / (2 i)).  Steady states xi_1 = b1 e^{iWt/2}, xi_2 = b2 e^{iWt}:
 *   linear (b1 = 0):  b2 = F2 / (iW - lambda_2)
 *   coupled:          |b2| = |iW/2 - lambda_1| / |G1|            (saturation, independent of F)
 *                     |b2| |iW - lambda_2 - G1 G2 |b1|^2 / (iW/2 - lambda_1)| = |F2|
 * The coupled branch exists above the threshold |F2| = |b2_sat| |iW - lambda_2|.  Printed
 * amplitudes are those of y (and x) at W/2 and W: 2 |b_j| |v_j,y|. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/fluid_film.h"
#include "whirl/plot.h"

static whirl_film_bearing bearing;
static double d0[2]; /* equilibrium [c] */

static void film(const double X[4], double f[2], double J[8]) {
  whirl_error err = {0};
  double d[2] = {d0[0] + X[0], d0[1] + X[1]}, v[2] = {X[2], X[3]}, dd[4], dv[4];
  if (whirl_film_force_xy(&bearing, d, v, 1.0, f, dd, dv, &err)) {
    fprintf(stderr, "seed000_ir: %s\n", err.message);
    exit(1);
  }
  if (J)
    for (int i = 0; i < 2; i++) {
      J[4 * i + 0] = dd[2 * i];
      J[4 * i + 1] = dd[2 * i + 1];
      J[4 * i + 2] = dv[2 * i];
      J[4 * i + 3] = dv[2 * i + 1];
    }
}

static void setup(double C, double Q0) {
  memset(&bearing, 0, sizeof bearing);
  bearing.model = whirl_film_long;
  bearing.R = 2.0;
  bearing.L = 1.0;
  bearing.c = 1.0;
  bearing.mu = C / 48.0;
  bearing.eps_max = 0.99;
  whirl_error err = {0};
  whirl_film_equilibrium eq;
  if (whirl_film_static_equilibrium(&bearing, Q0, -M_PI / 2, 1.0, &eq, &err)) {
    fprintf(stderr, "seed000_ir: %s\n", err.message);
    exit(1);
  }
  d0[0] = eq.d[0];
  d0[1] = eq.d[1];
}

/* State matrix A (row-major 4x4) with PD gains kp, kd. */
static void state_matrix(double kp, double kd, double A[16]) {
  double f[2], J[8], X[4] = {0};
  film(X, f, J);
  memset(A, 0, 16 * sizeof *A);
  A[2] = A[7] = 1.0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 4; j++) A[4 * (2 + i) + j] = J[4 * i + j];
  A[8] -= kp;
  A[13] -= kp;
  A[10] -= kd;
  A[15] -= kd;
}

typedef struct modes {
  double complex lam[2], v[2][4], w[2][4]; /* mode 1 = lower frequency; w_j^T v_j = 1 */
} modes;

static int eigen(double kp, double kd, modes *m) {
  double A[16], wr[4], wi[4], vl[16], vr[16];
  state_matrix(kp, kd, A);
  if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'V', 'V', 4, A, 4, wr, wi, vl, 4, vr, 4)) return 1;
  int idx[2], n = 0;
  for (int k = 0; k < 4 && n < 2; k++)
    if (wi[k] > 0) idx[n++] = k;
  if (n < 2) return 1;
  if (wi[idx[0]] > wi[idx[1]]) {
    int t = idx[0];
    idx[0] = idx[1];
    idx[1] = t;
  }
  for (int j = 0; j < 2; j++) {
    int k = idx[j]; /* columns k (re), k + 1 (im) */
    m->lam[j] = wr[k] + I * wi[k];
    double complex s = 0;
    for (int r = 0; r < 4; r++) {
      m->v[j][r] = vr[4 * r + k] + I * vr[4 * r + k + 1];
      m->w[j][r] = vl[4 * r + k] - I * vl[4 * r + k + 1]; /* LAPACK: u^H A = lambda u^H, w = conj u */
    }
    for (int r = 0; r < 4; r++) s += m->w[j][r] * m->v[j][r];
    for (int r = 0; r < 4; r++) m->w[j][r] /= s;
  }
  return 0;
}

/* H[i][j][k] = d J_ij / d X_k by central differences of the analytic Jacobian. */
static double H[2][4][4];
static double hessian(double h) {
  for (int k = 0; k < 4; k++) {
    double Xp[4] = {0}, Xm[4] = {0}, f[2], Jp[8], Jm[8];
    Xp[k] = h;
    Xm[k] = -h;
    film(Xp, f, Jp);
    film(Xm, f, Jm);
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 4; j++) H[i][j][k] = (Jp[4 * i + j] - Jm[4 * i + j]) / (2 * h);
  }
  double asym = 0, big = 0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 4; j++)
      for (int k = 0; k < 4; k++) {
        asym = fmax(asym, fabs(H[i][j][k] - H[i][k][j]));
        big = fmax(big, fabs(H[i][j][k]));
      }
  for (int i = 0; i < 2; i++) /* symmetrise */
    for (int j = 0; j < 4; j++)
      for (int k = j + 1; k < 4; k++) H[i][j][k] = H[i][k][j] = 0.5 * (H[i][j][k] + H[i][k][j]);
  return asym / big;
}

static void bilinear(const double complex a[4], const double complex b[4], double complex out[2]) {
  for (int i = 0; i < 2; i++) {
    out[i] = 0;
    for (int j = 0; j < 4; j++)
      for (int k = 0; k < 4; k++) out[i] += H[i][j][k] * a[j] * b[k];
  }
}

static int tune(double C, double Q0, double kd) {
  setup(C, Q0);
  modes m;
  double lo = 0, hi = 1.0;
  for (int it = 0; it < 200; it++) {
    double kp = 0.5 * (lo + hi);
    if (eigen(kp, kd, &m) || cimag(m.lam[1]) > 2 * cimag(m.lam[0])) lo = kp;
    else hi = kp;
  }
  double kp = 0.5 * (lo + hi);
  eigen(kp, kd, &m);
  printf("C %.17g Q0 %.17g kd %.17g\n", C, Q0, kd);
  printf("eps0 %.10f  equilibrium x0 %.17g y0 %.17g\n", hypot(d0[0], d0[1]), d0[0], d0[1]);
  printf("viscosity %.17g\nkp %.17g\n", C / 48.0, kp);
  for (int j = 0; j < 2; j++)
    printf("lambda%d %.10g %+.10gi  (f_d = %.10g rad/s, zeta %.6g, omega_n %.10g)\n", j + 1, creal(m.lam[j]),
           cimag(m.lam[j]), cimag(m.lam[j]), -creal(m.lam[j]) / cabs(m.lam[j]), cabs(m.lam[j]));
  return 0;
}

static double ms_out[400][7]; /* F, a1y, Ay_W, a1x, Ax_W, a2y (mode 2 part), a2x per F (plot) */
static int predict(double C, double Q0, double kd, double kp, int nf, char **fs) {
  setup(C, Q0);
  modes m;
  if (eigen(kp, kd, &m)) return 1;
  double e1 = hessian(1e-5), e2 = hessian(1e-4);
  double Hk[2][4][4];
  memcpy(Hk, H, sizeof H);
  hessian(1e-5);
  double dH = 0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 4; j++)
      for (int k = 0; k < 4; k++) dH = fmax(dH, fabs(H[i][j][k] - Hk[i][j][k]));
  /* check the quadratic form against the force itself at a small displacement */
  double X[4] = {3e-3, -2e-3, 1e-4, 2e-4}, f0[2], fX[2], J0[8], fm[2];
  film((double[4]){0}, f0, J0);
  film(X, fX, NULL);
  double Xm[4] = {-X[0], -X[1], -X[2], -X[3]};
  film(Xm, fm, NULL);
  double q2[2] = {0};
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 4; j++)
      for (int k = 0; k < 4; k++) q2[i] += 0.5 * H[i][j][k] * X[j] * X[k];
  printf("eps0 %.6f  d0 (%.10f, %.10f)  f0 (%.6g, %.6g)  (load Q0 %.6g)\n", hypot(d0[0], d0[1]), d0[0], d0[1],
         f0[0], f0[1], Q0);
  printf("H: asymmetry %.2e (h 1e-5) %.2e (h 1e-4); change h 1e-4 -> 1e-5 %.2e of max |H|\n", e1, e2, dH);
  for (int i = 0; i < 2; i++)
    printf("  even part (f(X)+f(-X))/2 - f0 = %.6e, H[X,X]/2 = %.6e (X = (3e-3,-2e-3,1e-4,2e-4))\n",
           0.5 * (fX[i] + fm[i]) - f0[i], q2[i]);
  double W = cimag(m.lam[1]);
  double complex v1c[4], out[2], z1[4] = {0}, z2[4] = {0};
  for (int r = 0; r < 4; r++) v1c[r] = conj(m.v[0][r]);
  bilinear(v1c, m.v[1], out);
  z1[2] = out[0];
  z1[3] = out[1];
  bilinear(m.v[0], m.v[0], out);
  z2[2] = 0.5 * out[0];
  z2[3] = 0.5 * out[1];
  double complex G1 = 0, G2 = 0;
  for (int r = 0; r < 4; r++) {
    G1 += m.w[0][r] * z1[r];
    G2 += m.w[1][r] * z2[r];
  }
  double complex F2u = m.w[1][3] / (2 * I); /* per unit Fy */
  double complex D1 = I * W / 2 - m.lam[0], D2 = I * W - m.lam[1];
  double S = cabs(D1) / cabs(G1);
  double Fth = S * cabs(D2) / cabs(F2u);
  printf("lambda1 %.8g%+.8gi  lambda2 %.8g%+.8gi  W = omega2 = %.10g  omega2 - 2 omega1 = %.3g\n", creal(m.lam[0]),
         cimag(m.lam[0]), creal(m.lam[1]), cimag(m.lam[1]), W, cimag(m.lam[1]) - 2 * cimag(m.lam[0]));
  printf("|v1| (x, y) = (%.6g, %.6g)  |v2| (x, y) = (%.6g, %.6g)  (v normalised by LAPACK)\n", cabs(m.v[0][0]),
         cabs(m.v[0][1]), cabs(m.v[1][0]), cabs(m.v[1][1]));
  printf("G1 %.6g%+.6gi  G2 %.6g%+.6gi  F2/Fy %.6g%+.6gi\n", creal(G1), cimag(G1), creal(G2), cimag(G2),
         creal(F2u), cimag(F2u));
  printf("saturation: |b2| = %.6g -> y amplitude at W: %.6g, x: %.6g\n", S, 2 * S * cabs(m.v[1][1]),
         2 * S * cabs(m.v[1][0]));
  printf("threshold Fy = %.6g\n", Fth);
  printf("# Fy  a2y_linear  a2y  a1y  a2x  a1x  (mode 2 / mode 1 parts of y, x at W, W/2; coupled branch above\n"
         "#   threshold)  Ay_W  Ax_W (whole y, x amplitude at W with the non-resonant parts:\n"
         "#   the forcing's and mode 1's second harmonic on modes 1, conj 1, conj 2)\n");
  double complex G = G1 * G2 / D1;
  for (int k = 0; k < nf; k++) {
    double F = atof(fs[k]), F2 = cabs(F2u) * F;
    double lin = F2 / cabs(D2);
    double a2 = lin, p = 0;
    if (lin > S) { /* |G|^2 p^2 - 2 Re(D2 conj G) p + |D2|^2 - F2^2/S^2 = 0, largest p >= 0 */
      double a = cabs(G) * cabs(G), b = -2 * creal(D2 * conj(G)), c = cabs(D2) * cabs(D2) - F2 * F2 / (S * S);
      double disc = b * b - 4 * a * c;
      p = (-b + sqrt(disc)) / (2 * a);
      a2 = S;
    }
    double b1 = sqrt(fmax(p, 0));
    /* the whole response at W: b2 v2 (b2 = F2 / (D2 - G p), the phase the coupled branch gives)
     * plus the non-resonant forced parts of modes 1, conj 1 and conj 2, which the saturation
     * leaves alone (mode 2 is heavily damped here, so they are a few per cent of y) */
    double complex b2 = F2u * F / (D2 - G * p), Xw[2];
    for (int r = 0; r < 2; r++) {
      Xw[r] = b2 * m.v[1][r];
      double complex Fh = F / (2 * I); /* the y force's e^{iWt} part, state row 3 */
      Xw[r] += m.w[0][3] * Fh / (I * W - m.lam[0]) * m.v[0][r];
      Xw[r] += conj(m.w[0][3]) * Fh / (I * W - conj(m.lam[0])) * conj(m.v[0][r]);
      Xw[r] += conj(m.w[1][3]) * Fh / (I * W - conj(m.lam[1])) * conj(m.v[1][r]);
      /* and mode 1's second harmonic: H[v1, v1] b1^2 / 2 (at W) on the non-resonant modes */
      double complex q1 = p * G1 * b2 / D1, z2w = 0, z1w = 0, z1cw = 0, z2cw = 0; /* b1^2 */
      for (int c = 2; c < 4; c++) {
        z1w += m.w[0][c] * z2[c];
        z1cw += conj(m.w[0][c]) * z2[c];
        z2cw += conj(m.w[1][c]) * z2[c];
      }
      (void)z2w;
      Xw[r] += q1 * (z1w / (I * W - m.lam[0]) * m.v[0][r] + z1cw / (I * W - conj(m.lam[0])) * conj(m.v[0][r]) +
                     z2cw / (I * W - conj(m.lam[1])) * conj(m.v[1][r]));
    }
    printf("%.6g %.6g %.6g %.6g %.6g %.6g   %.6g %.6g\n", F, 2 * lin * cabs(m.v[1][1]), 2 * a2 * cabs(m.v[1][1]),
           2 * b1 * cabs(m.v[0][1]), 2 * a2 * cabs(m.v[1][0]), 2 * b1 * cabs(m.v[0][0]), 2 * cabs(Xw[1]),
           2 * cabs(Xw[0]));
    if (k < 400) {
      double row[7] = {F, 2 * b1 * cabs(m.v[0][1]), 2 * cabs(Xw[1]), 2 * b1 * cabs(m.v[0][0]), 2 * cabs(Xw[0]),
                       2 * a2 * cabs(m.v[1][1]), 2 * a2 * cabs(m.v[1][0])};
      memcpy(ms_out[k], row, sizeof row);
    }
  }
  return 0;
}

/* Amplitudes vs Fy: the prediction (lines) and whirl transients (markers, rows of DATA:
 * Fy t0 t1 a1x a1y a2x a2y mean_x mean_y as ir_post.py prints them after Fy). */
static int plot(double C, double Q0, double kd, double kp, const char *data, const char *out) {
  double nd[64][9];
  int n = 0;
  FILE *f = fopen(data, "r");
  if (!f) return 1;
  while (n < 64 && fscanf(f, "%lf %lf %lf %lf %lf %lf %lf %lf %lf", &nd[n][0], &nd[n][1], &nd[n][2], &nd[n][3],
                          &nd[n][4], &nd[n][5], &nd[n][6], &nd[n][7], &nd[n][8]) == 9)
    n++;
  fclose(f);
  double fhi = 0;
  for (int i = 0; i < n; i++) fhi = fmax(fhi, nd[i][0]);
  enum { NP = 301 };
  static char buf[NP][32];
  char *fs[NP];
  for (int i = 0; i < NP; i++) {
    snprintf(buf[i], sizeof buf[i], "%.9g", 1.05 * fhi * i / (NP - 1));
    fs[i] = buf[i];
  }
  FILE *save = stdout;
  stdout = fopen("/dev/null", "w");
  int rc = predict(C, Q0, kd, kp, NP, fs);
  fclose(stdout);
  stdout = save;
  if (rc) return rc;
  whirl_plot *p = whirl_plot_new(440, 420, 2);
  whirl_plot_title(p, "Seed 000, 1:2 internal resonance of whirl's off-centre film (eps0 = 0.90): forced at W = omega2");
  whirl_plot_share_x(p, 1);
  double Fx[NP], c[6][NP], mx[64], my[4][64];
  for (int i = 0; i < NP; i++) {
    Fx[i] = ms_out[i][0];
    for (int j = 0; j < 6; j++) c[j][i] = ms_out[i][1 + j];
  }
  for (int i = 0; i < n; i++) {
    mx[i] = nd[i][0];
    my[0][i] = nd[i][4]; /* a1y */
    my[1][i] = nd[i][6]; /* a2y */
    my[2][i] = nd[i][3]; /* a1x */
    my[3][i] = nd[i][5]; /* a2x */
  }
  const char *yl[2] = {"y amplitude [c]", "x amplitude [c]"};
  for (int pn = 0; pn < 2; pn++) {
    whirl_plot_axes(p, pn, pn ? "forcing amplitude Fy [m c spin^2]" : NULL, yl[pn], WHIRL_PLOT_GRID);
    whirl_plot_line(p, pn, Fx, c[2 * pn], NP,
                    &(whirl_plot_style){.color = whirl_plot_palette(1), .label = "W/2 (mode 1), multiple scales"});
    whirl_plot_line(p, pn, Fx, c[2 * pn + 1], NP,
                    &(whirl_plot_style){.color = whirl_plot_palette(0), .label = "W, multiple scales"});
    whirl_plot_line(p, pn, Fx, c[4 + pn], NP,
                    &(whirl_plot_style){.color = whirl_plot_palette(0), .dash = WHIRL_PLOT_DASHED,
                                        .label = "W, mode-2 part (saturates)"});
    whirl_plot_line(p, pn, mx, my[2 * pn], (size_t)n,
                    &(whirl_plot_style){.color = whirl_plot_palette(1), .width = -1, .marker = WHIRL_PLOT_MARKER_CIRCLE,
                                        .label = "W/2, whirl transient"});
    whirl_plot_line(p, pn, mx, my[2 * pn + 1], (size_t)n,
                    &(whirl_plot_style){.color = whirl_plot_palette(0), .width = -1, .marker = WHIRL_PLOT_MARKER_SQUARE,
                                        .label = "W, whirl transient"});
    whirl_plot_legend(p, pn, WHIRL_PLOT_BEST);
  }
  whirl_error err = {0};
  rc = whirl_plot_save(p, out, &err) != WHIRL_OK;
  if (rc) fprintf(stderr, "seed000_ir: %s\n", err.message);
  whirl_plot_free(p);
  return rc;
}

int main(int argc, char **argv) {
  if (argc == 8 && !strcmp(argv[1], "plot"))
    return plot(atof(argv[2]), atof(argv[3]), atof(argv[4]), atof(argv[5]), argv[6], argv[7]);
  if (argc == 5 && !strcmp(argv[1], "tune")) return tune(atof(argv[2]), atof(argv[3]), atof(argv[4]));
  if (argc >= 6 && !strcmp(argv[1], "predict"))
    return predict(atof(argv[2]), atof(argv[3]), atof(argv[4]), atof(argv[5]), argc - 6, argv + 6);
  fprintf(stderr, "usage: seed000_ir tune C Q0 KD | predict C Q0 KD KP F...\n");
  return 2;
}
