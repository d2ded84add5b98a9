/* whirl: active magnetic bearing as a PD controller with an optional
 * Bouc-Wen hysteretic part (include/whirl/nl_elements.h; seed 000 eq. 28,
 * ../shared/reference/seed-000-mhd-rotor.md).
 *
 * Per lateral axis, u = q_node - q_to (or - ground) along x or y:
 *     f_u  = -kd u' - η kp (u - u0) - (1 - η) z_u
 *     z_u' = kz u' - β |u'| |z_u|^(n-1) z_u - σ u' |z_u|^n
 * f acts on the node, -f on `to`.  η = 1 is the pure PD bearing (no
 * states); η < 1 carries z_x, z_y [N] as internal states.  The Jacobians
 * with respect to q, q' are exact (-η kp, -kd on the relative DOFs); the
 * dependence on z is the transient's (differenced) state columns, and a
 * linearisation for modal/Campbell sees the elastic part η kp only (the
 * states frozen at their value, 0 at the static operating point). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/nl_elements.h"

typedef struct mc_params {
  whirl_magnetic_control m; /* the model entry (units there) */
  size_t n_nodes;           /* 1: node to ground, 2: node (DOFs 0..5) and to (6..11) */
} mc_params;

static size_t mc_states(const void *params) {
  const mc_params *p = params;
  return p->m.eta < 1.0 ? 2 : 0;
}

/* Relative displacement and velocity along axis a (0 = x, 1 = y). */
static void mc_relative(const mc_params *p, const whirl_nl_point *x, int a, double *u, double *ud) {
  *u = x->q[a];
  *ud = x->qd ? x->qd[a] : 0.0;
  if (p->n_nodes == 2) {
    *u -= x->q[6 + a];
    if (x->qd) *ud -= x->qd[6 + a];
  }
}

static whirl_status mc_force(const void *params, const whirl_nl_point *x, double *f, double *dfdq, double *dfdqd,
                             whirl_error *err) {
  const mc_params *p = params;
  const whirl_magnetic_control *m = &p->m;
  const size_t nd = 6 * p->n_nodes;
  const double u0[2] = {m->x0, m->y0};
  const int hyst = m->eta < 1.0;
  memset(f, 0, nd * sizeof *f);
  for (int a = 0; a < 2; a++) {
    double u, ud;
    mc_relative(p, x, a, &u, &ud);
    const double z = hyst && x->s ? x->s[a] : 0.0;
    const double fa = -m->kd * ud - m->eta * m->kp * (u - u0[a]) - (1.0 - m->eta) * z;
    if (!isfinite(fa))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnetic control: non-finite force");
    f[a] = fa;
    if (p->n_nodes == 2) f[6 + a] = -fa;
  }
  double *J[2] = {dfdq, dfdqd};
  const double g[2] = {-m->eta * m->kp, -m->kd};
  for (int k = 0; k < 2; k++) {
    if (!J[k]) continue;
    memset(J[k], 0, nd * nd * sizeof *J[k]);
    for (size_t bi = 0; bi < p->n_nodes; bi++)
      for (size_t bj = 0; bj < p->n_nodes; bj++)
        for (int a = 0; a < 2; a++) J[k][(6 * bj + a) * nd + 6 * bi + a] = (bi == bj ? 1.0 : -1.0) * g[k];
  }
  return WHIRL_OK;
}

/* Bouc-Wen rate of one axis. */
double whirl_bouc_wen_rate(double kz, double beta, double sigma, double n, double ud, double z) {
  const double az = fabs(z), pn1 = n == 1.0 ? 1.0 : pow(az, n - 1.0);
  return kz * ud - beta * fabs(ud) * pn1 * z - sigma * ud * pn1 * az;
}

static whirl_status mc_rate(const void *params, const whirl_nl_point *x, double *sd, whirl_error *err) {
  const mc_params *p = params;
  const whirl_magnetic_control *m = &p->m;
  if (!(m->eta < 1.0)) return WHIRL_OK;
  for (int a = 0; a < 2; a++) {
    double u, ud;
    mc_relative(p, x, a, &u, &ud);
    const double z = x->s ? x->s[a] : 0.0;
    sd[a] = whirl_bouc_wen_rate(m->kz, m->beta, m->sigma, m->n, ud, z);
    if (!isfinite(sd[a]))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnetic control: non-finite Bouc-Wen rate");
  }
  return WHIRL_OK;
}

const whirl_nl_type whirl_nl_magnetic_control = {"magnetic_control", mc_states, mc_force, mc_rate, NULL, free};

whirl_status whirl_nl_magnetic_control_params(const whirl_magnetic_control *mc, void **params, whirl_error *err) {
  *params = NULL;
  if (!mc) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnetic control: no entry");
  const double v[] = {mc->kp, mc->kd, mc->x0, mc->y0, mc->eta, mc->kz, mc->beta, mc->sigma, mc->n};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
    if (!isfinite(v[i])) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnetic control: non-finite parameter");
  if (!(mc->eta >= 0.0 && mc->eta <= 1.0))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnetic control: eta = %g must lie in [0, 1]", mc->eta);
  if (mc->eta < 1.0 && !(mc->n >= 1.0))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "magnetic control: Bouc-Wen exponent n = %g must be >= 1",
                           mc->n);
  mc_params *p = malloc(sizeof *p);
  if (!p) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory (magnetic control)");
  p->m = *mc;
  p->n_nodes = mc->to == WHIRL_GROUND ? 1 : 2;
  *params = p;
  return WHIRL_OK;
}
