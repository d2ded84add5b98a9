/* whirl: static operating point with nonlinear elements (include/whirl/static.h).
 *
 * Magnet stacks lift a vertical rotor off its pivot, oil films carry the
 * journal weight at an eccentricity: the operating point about which modal
 * and Campbell analyses linearise is the solution of
 *     r(q) = f + f_nl(q) - K q = 0,
 * found by Newton's method with the tangent K_t = K - df_nl/dq, i.e. the
 * linearised system of whirl_system_linearize, whose solve already handles
 * unloaded free directions. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/static.h"

/* ||r||_2 of the residual f + f_nl(q) - K q on live DOFs; q in full numbering. */
static whirl_status residual(const whirl_system *sys, const double *f, double speed, const double *q_full,
                             double *ql, double *r, double *norm, whirl_error *err) {
  for (size_t k = 0; k < sys->n; k++) ql[k] = q_full[sys->full_of_live[k]];
  memcpy(r, f, sys->n * sizeof *r);
  whirl_csc_gemv(&sys->K, -1.0, ql, 1.0, r);
  whirl_status s = whirl_system_nl_forces(sys, q_full, NULL, speed, r, NULL, NULL, err);
  if (s) return s;
  double acc = 0.0;
  for (size_t k = 0; k < sys->n; k++) acc += r[k] * r[k];
  *norm = sqrt(acc);
  return isfinite(*norm) ? WHIRL_OK
                         : whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                                           "static operating point: non-finite nonlinear force");
}

whirl_status whirl_static_solve_nonlinear(const whirl_system *sys, const double *f, whirl_static_result **out,
                                          int *iterations, whirl_error *err) {
  return whirl_static_solve_nonlinear_at(sys, f, 0.0, out, iterations, err);
}

whirl_status whirl_static_solve_nonlinear_at(const whirl_system *sys, const double *f, double speed,
                                             whirl_static_result **out, int *iterations, whirl_error *err) {
  if (iterations) *iterations = 0;
  if (!isfinite(speed)) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "static operating point: non-finite speed");
  if (!sys || !out) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no system");
  *out = NULL;
  if (!f) f = sys->f_static;
  if (sys->n_nl == 0) return whirl_static_solve(sys, f, out, err);

  whirl_status s = WHIRL_ENOMEM;
  whirl_static_result *res = calloc(1, sizeof *res);
  double *q = calloc(sys->n_full, sizeof *q), *trial = calloc(sys->n_full, sizeof *trial);
  double *ql = calloc(sys->n + 1, sizeof *ql), *r = calloc(sys->n + 1, sizeof *r);
  if (!res || !q || !trial || !ql || !r) goto fail;
  double rnorm;
  if ((s = residual(sys, f, speed, q, ql, r, &rnorm, err))) goto fail;
  double fscale = 0.0; /* ||f||_2, the residual's scale as in whirl_static_solve */
  for (size_t k = 0; k < sys->n; k++) fscale += f[k] * f[k];
  fscale = sqrt(fscale);
  int it = 0, converged = rnorm == 0.0;
  while (!converged && it < WHIRL_STATIC_NEWTON_MAX) {
    it++;
    whirl_system *tangent = NULL;
    whirl_static_result *step = NULL;
    if ((s = whirl_system_linearize(sys, q, speed, &tangent, err))) goto fail;
    s = whirl_static_solve(tangent, r, &step, err);
    whirl_system_free(tangent);
    if (s) goto fail;
    /* Damped update: halve until the residual does not grow (at most 30
     * times).  A trial an element refuses (an oil film past contact, ε >= 1,
     * after a full step from the centre) counts as a larger residual. */
    double lambda = 1.0, tnorm = INFINITY, dmax = 0.0, qmax = 0.0;
    for (int h = 0; h < 30; h++, lambda *= 0.5) {
      for (size_t i = 0; i < sys->n_full; i++) trial[i] = q[i] + lambda * step->q[i];
      s = residual(sys, f, speed, trial, ql, r, &tnorm, err);
      if (s == WHIRL_EINVAL && h < 29) {
        whirl_error_clear(err);
        s = WHIRL_OK;
        tnorm = INFINITY;
        continue;
      }
      if (s) break;
      if (tnorm <= rnorm || tnorm < 1e-14 * fscale) break;
    }
    for (size_t i = 0; i < sys->n_full; i++) {
      dmax = fmax(dmax, fabs(lambda * step->q[i]));
      qmax = fmax(qmax, fabs(trial[i]));
    }
    whirl_static_result_free(step);
    if (s) goto fail;
    memcpy(q, trial, sys->n_full * sizeof *q);
    rnorm = tnorm;
    converged = dmax <= 1e-12 * qmax || dmax < 1e-15;
  }
  if (!converged) {
    s = whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                        "static operating point: Newton did not converge in %d iterations "
                        "(residual %.3g N): the nonlinear elements may have no equilibrium near the "
                        "nominal position",
                        it, rnorm);
    goto fail;
  }
  res->n_full = sys->n_full;
  res->q = q;
  res->residual = fscale > 0.0 ? rnorm / fscale : rnorm;
  free(trial);
  free(ql);
  free(r);
  if (iterations) *iterations = it;
  *out = res;
  return WHIRL_OK;
fail:
  if (s == WHIRL_ENOMEM && err && err->code == WHIRL_OK)
    whirl_error_set(err, s, NULL, 0, 0, "out of memory in the static operating point");
  free(res);
  free(q);
  free(trial);
  free(ql);
  free(r);
  return s;
}
