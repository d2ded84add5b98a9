/* whirl transient: torque models of the spin equation (include/whirl/transient.h).
 *
 * Tabulated torques interpolate linearly or with the monotone piecewise
 * cubic Hermite interpolant (Fritsch & Carlson 1980, pchip), both from
 * include/whirl/interp.h, the one table interpolation of whirl (also used by
 * the speed-dependent bearing coefficients); constant outside the table. */
#include <math.h>

#include "whirl/interp.h"
#include "whirl/transient.h"

/* Table value and derivative at s; constant outside the table. */
static double table_eval(const whirl_torque *tq, double s, double *ds) {
  if (tq->interp == WHIRL_INTERP_LINEAR) return whirl_interp_linear(tq->x, tq->y, tq->n, s, ds);
  return whirl_interp_monotone(tq->x, tq->y, tq->n, s, ds);
}

double whirl_torque_eval(const whirl_torque *tq, double t, double speed, double *dT_dspeed) {
  if (dT_dspeed) *dT_dspeed = 0.0;
  switch (tq->kind) {
  case WHIRL_TORQUE_CONSTANT:
    return tq->value;
  case WHIRL_TORQUE_VISCOUS:
    if (dT_dspeed) *dT_dspeed = tq->value;
    return tq->value * speed;
  case WHIRL_TORQUE_TABLE_SPEED:
    return table_eval(tq, speed, dT_dspeed);
  case WHIRL_TORQUE_TABLE_TIME:
    return table_eval(tq, t, NULL); /* depends on t only: no speed derivative */
  }
  return NAN;
}

whirl_status whirl_torque_check(const whirl_torque *tq, whirl_error *err) {
  switch (tq->kind) {
  case WHIRL_TORQUE_CONSTANT:
  case WHIRL_TORQUE_VISCOUS:
    if (!isfinite(tq->value))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "torque: value must be finite");
    break;
  case WHIRL_TORQUE_TABLE_SPEED:
  case WHIRL_TORQUE_TABLE_TIME:
    if (tq->n < 2 || !tq->x || !tq->y)
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "torque table: needs at least 2 points");
    if (tq->interp != WHIRL_INTERP_LINEAR && tq->interp != WHIRL_INTERP_MONOTONE)
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "torque table: unknown interpolation");
    for (size_t i = 0; i < tq->n; i++) {
      if (!isfinite(tq->x[i]) || !isfinite(tq->y[i]))
        return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "torque table: point %zu is not finite", i + 1);
      if (i > 0 && !(tq->x[i] > tq->x[i - 1]))
        return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                               "torque table: abscissae must increase strictly (point %zu)", i + 1);
    }
    break;
  default:
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "torque: unknown kind %d", (int)tq->kind);
  }
  if (tq->role != WHIRL_TORQUE_RESIST && tq->role != WHIRL_TORQUE_DRIVE)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "torque: unknown role %d", (int)tq->role);
  return WHIRL_OK;
}
