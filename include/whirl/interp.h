/* whirl: one-dimensional table interpolation, shared by every tabulated
 * quantity (transient torque tables, speed-dependent bearing coefficients).
 *
 * The monotone piecewise cubic Hermite interpolant is that of Fritsch &
 * Carlson (SIAM J. Numer. Anal. 17 (1980) 238-246) with the slopes of
 * Fritsch & Butland (SIAM J. Sci. Stat. Comput. 5 (1984) 300-304): the
 * weighted harmonic mean of the neighbouring secants, 0 where they change
 * sign (so a local extremum of the data is one of the interpolant), and the
 * shape-preserving three-point end formula — MATLAB's pchip (C. Moler,
 * Numerical Computing with MATLAB, SIAM 2004, sec. 3.4).  On every interval
 * the interpolant stays within the two end values (no overshoot).  Slopes
 * are computed locally from the four surrounding points, so an evaluation
 * costs one bisection and no set-up; the functions are pure (reentrant).
 *
 * Tables: x strictly increasing, n >= 2, all finite (the callers check it).
 * Outside [x[0], x[n-1]] both functions hold the end value (derivative 0). */
#ifndef WHIRL_INTERP_H
#define WHIRL_INTERP_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Monotone cubic value at s; *dyds (may be NULL) gets the derivative. */
double whirl_interp_monotone(const double *x, const double *y, size_t n, double s, double *dyds);

/* Piecewise linear value at s; *dyds (may be NULL) gets the segment slope. */
double whirl_interp_linear(const double *x, const double *y, size_t n, double s, double *dyds);

#ifdef __cplusplus
}
#endif
#endif
