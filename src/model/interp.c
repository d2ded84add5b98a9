/* whirl: one-dimensional table interpolation (include/whirl/interp.h).
 *
 * Monotone piecewise cubic Hermite interpolation: Fritsch & Carlson (SIAM J.
 * Numer. Anal. 17 (1980) 238-246), slopes of Fritsch & Butland (SIAM J. Sci.
 * Stat. Comput. 5 (1984) 300-304) with the shape-preserving three-point end
 * formula (C. Moler, Numerical Computing with MATLAB, SIAM 2004, sec. 3.4:
 * pchip).  Moved here from the transient's torque tables so that every table
 * in whirl uses this one definition. */
#include "whirl/interp.h"

#include <math.h>

static double sgn(double x) { return (x > 0) - (x < 0); }

/* Fritsch-Butland slope at interior point i (1 <= i <= n-2). */
static double interior_slope(const double *x, const double *y, size_t i) {
  double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
  double d0 = (y[i] - y[i - 1]) / h0, d1 = (y[i + 1] - y[i]) / h1;
  if (d0 * d1 <= 0.0) return 0.0;
  double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
  return (w0 + w1) / (w0 / d0 + w1 / d1);
}

/* Shape-preserving end slope from the first two intervals (h0, d0 next to the end). */
static double end_slope(double h0, double h1, double d0, double d1) {
  double d = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if (sgn(d) != sgn(d0)) return 0.0;
  if (sgn(d0) != sgn(d1) && fabs(d) > fabs(3 * d0)) return 3 * d0;
  return d;
}

static double slope(const double *x, const double *y, size_t n, size_t i) {
  if (n == 2) return (y[1] - y[0]) / (x[1] - x[0]);
  if (i == 0)
    return end_slope(x[1] - x[0], x[2] - x[1], (y[1] - y[0]) / (x[1] - x[0]), (y[2] - y[1]) / (x[2] - x[1]));
  if (i == n - 1)
    return end_slope(x[n - 1] - x[n - 2], x[n - 2] - x[n - 3], (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]),
                     (y[n - 2] - y[n - 3]) / (x[n - 2] - x[n - 3]));
  return interior_slope(x, y, i);
}

/* Interval [x[*lo], x[*lo+1]] containing s, or the held end value: returns
 * 1 and sets *v when s is outside (or at the last point). */
static int locate(const double *x, const double *y, size_t n, double s, size_t *lo_out, double *v) {
  if (!(s > x[0])) {
    *v = y[0];
    return 1;
  }
  if (!(s < x[n - 1])) {
    *v = y[n - 1];
    return 1;
  }
  size_t lo = 0, hi = n - 1; /* x[lo] <= s < x[hi] */
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (x[mid] <= s) lo = mid;
    else hi = mid;
  }
  *lo_out = lo;
  return 0;
}

double whirl_interp_linear(const double *x, const double *y, size_t n, double s, double *dyds) {
  size_t lo = 0;
  double v;
  if (dyds) *dyds = 0.0;
  if (locate(x, y, n, s, &lo, &v)) return v;
  size_t hi = lo + 1;
  double h = x[hi] - x[lo], tt = (s - x[lo]) / h;
  if (dyds) *dyds = (y[hi] - y[lo]) / h;
  return y[lo] + tt * (y[hi] - y[lo]);
}

double whirl_interp_monotone(const double *x, const double *y, size_t n, double s, double *dyds) {
  size_t lo = 0;
  double v;
  if (dyds) *dyds = 0.0;
  if (locate(x, y, n, s, &lo, &v)) return v;
  size_t hi = lo + 1;
  double h = x[hi] - x[lo], tt = (s - x[lo]) / h;
  /* cubic Hermite on [x_lo, x_hi] with end slopes m0, m1 */
  double m0 = slope(x, y, n, lo), m1 = slope(x, y, n, hi);
  double t2 = tt * tt, t3 = t2 * tt;
  double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + tt, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  if (dyds) {
    double d00 = 6 * t2 - 6 * tt, d10 = 3 * t2 - 4 * tt + 1, d01 = -6 * t2 + 6 * tt, d11 = 3 * t2 - 2 * tt;
    *dyds = (d00 * y[lo] + d01 * y[hi]) / h + d10 * m0 + d11 * m1;
  }
  return h00 * y[lo] + h10 * h * m0 + h01 * y[hi] + h11 * h * m1;
}
