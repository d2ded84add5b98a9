/* whirl: the wandering-trajectories chaos criterion of seed 000 (eq. 29 as
 * re-derived in ../shared/reference/seed-000-mhd-rotor.md).
 *
 * Two trajectories x(t), x̃(t) from initial conditions a small distance
 * apart are compared over the kept interval [t1, T] (the first part of the
 * run, 2/3 in the seed, is the transient).  With A_x = ½ (max x - min x)
 * over [t1, T], the motion is chaotic in x when |x(t*) - x̃(t*)| > κ A_x for
 * some t* in [t1, T], 0 < κ < 1.  A regular attractor draws both
 * trajectories onto the same periodic (or quasi-periodic, phase-locked)
 * motion, so their difference decays; on a chaotic attractor it grows to
 * the size of the attractor.  Evaluated at the samples. */
#include <math.h>
#include <stddef.h>

#include "whirl/sweep.h"

int whirl_chaos_wandering(const double *a, const double *b, size_t n, size_t stride, double kappa, double noise,
                          double *amp, double *div, double *mean) {
  double lo = INFINITY, hi = -INFINITY, d = 0.0, sum = 0.0;
  if (stride == 0) stride = 1;
  for (size_t k = 0; k < n; k++) {
    double x = a[k * stride];
    lo = fmin(lo, x);
    hi = fmax(hi, x);
    sum += x;
    if (b) d = fmax(d, fabs(x - b[k * stride]));
  }
  double A = n ? 0.5 * (hi - lo) : NAN;
  if (amp) *amp = A;
  if (div) *div = b && n ? d : NAN;
  if (mean) *mean = n ? sum / (double)n : NAN;
  return b && n && d > kappa * A && d > noise;
}

double whirl_chaos_noise_floor(double amp, double mean, double rtol, double atol) {
  return 10.0 * (rtol * (fabs(mean) + 2.0 * amp) + atol);
}
