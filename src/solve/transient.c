/* whirl: transient solver on SUNDIALS IDA (include/whirl/transient.h).
 *
 * This file sets the problem up (operating point, DOF classes, unbalances,
 * base motion, events), evaluates the residual, the Jacobian (one routine
 * for both the KLU pattern and the values) and the root functions, and runs
 * IDA to each output time.  The linear solver variants are in
 * transient_ls_dense.c and transient_ls_klu.c, the torque models in
 * transient_torque.c.  SUNDIALS reference: A. C. Hindmarsh et al., "SUNDIALS:
 * Suite of nonlinear and differential/algebraic equation solvers", ACM TOMS
 * 31 (2005) 363-396; IDA user guide v6.4 (IDACalcIC, root finding). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <ida/ida.h>
#include <lapacke.h>
#include <nvector/nvector_serial.h>

#include "fe/fe_impl.h"
#include "solve/transient_impl.h"
#include "whirl/static.h"

#define DEFAULT_RTOL WHIRL_TRANSIENT_DEFAULT_RTOL
#define DEFAULT_ATOL_Q WHIRL_TRANSIENT_DEFAULT_ATOL_Q
#define DEFAULT_ATOL_V 1e-9
#define DEFAULT_ATOL_PHI 1e-6
#define DEFAULT_ATOL_SPEED 1e-6
#define DEFAULT_ATOL_S 1e-9
#define DEFAULT_MAX_STEPS 10000000L
#define DEFAULT_MIN_STEP_REL 1e-12 /* of min(t_end - t0, dt_out) */

whirl_transient_opts whirl_transient_opts_default(void) {
  whirl_transient_opts o;
  memset(&o, 0, sizeof o);
  o.spin = WHIRL_SPIN_FREE;
  o.stop_speed = 0.0;
  o.rtol = DEFAULT_RTOL;
  return o;
}

/* IDA's name of a return flag.  IDAGetReturnFlagName returns a malloc'd
 * string: it is copied to a per-thread buffer and released, so the error
 * paths do not leak (found by LeakSanitizer in test_transient_nl). */
static const char *ida_flag_name(int flag) {
  static _Thread_local char buf[64];
  char *name = IDAGetReturnFlagName(flag);
  snprintf(buf, sizeof buf, "%s", name ? name : "unknown flag");
  free(name);
  return buf;
}

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Forward-difference step for a variable of value x. */
static double fd_step(double x) { return sqrt(DBL_EPSILON) * fmax(fabs(x), 1.0); }

/* ---- context ------------------------------------------------------------------- */

static void ctx_free(tran_ctx *c) {
  free(c->vel_of);
  free(c->live_of_vel);
  free(c->s_off);
  free(c->ub);
  free(c->Kg);
  free(c->Cg);
  free(c->f_const);
  free(c->qf);
  free(c->qdf);
  free(c->u);
  free(c->a);
  free(c->f);
  free(c->f1);
  free(c->sd);
  free(c->sd1);
  free(c->sbuf);
  free(c->root_elem);
  free(c->kc);
  free(c->spd_rows);
  whirl_triplets_free(&c->tk);
  whirl_triplets_free(&c->tc);
  whirl_csc_free(&c->pattern);
}

/* Net torque T = Σ drive - Σ resist and dT/dΩ. */
static double net_torque(const tran_ctx *c, double t, double speed, double *dT) {
  double T = 0.0, d = 0.0;
  for (size_t k = 0; k < c->opts->n_torques; k++) {
    const whirl_torque *tq = &c->opts->torques[k];
    double dk, v = whirl_torque_eval(tq, t, speed, &dk);
    double sg = tq->role == WHIRL_TORQUE_DRIVE ? 1.0 : -1.0;
    T += sg * v;
    d += sg * dk;
  }
  if (dT) *dT = d;
  return T;
}

/* Velocities, accelerations, spin and ground motion at (t, y, y'); scatters
 * q and the velocities to the full numbering for the nonlinear elements. */
static void eval_point(tran_ctx *c, double t, const double *y, const double *yp) {
  const size_t n = c->n;
  c->t = t;
  for (size_t i = 0; i < n; i++) {
    long m = c->vel_of[i];
    c->u[i] = m >= 0 ? y[n + (size_t)m] : yp[i];
    c->a[i] = m >= 0 ? yp[n + (size_t)m] : 0.0;
  }
  if (c->free_spin) {
    c->phi = y[c->i_phi];
    c->speed = y[c->i_speed];
    c->speed_d = yp[c->i_speed];
  } else {
    c->phi = c->opts->phi0 + c->opts->speed0 * (t - c->opts->t0);
    c->speed = c->opts->speed0;
    c->speed_d = 0.0;
  }
  if (c->has_base)
    for (int d = 0; d < 6; d++) {
      if (c->base_amp[d] == 0.0) { /* most runs shake one direction: skip the others' sin/cos */
        c->ground_q[d] = c->ground_qd[d] = 0.0;
        continue;
      }
      double arg = c->base_nu * t + c->base_phase[d];
      c->ground_q[d] = c->base_amp[d] * sin(arg);
      c->ground_qd[d] = c->base_amp[d] * c->base_nu * cos(arg);
    }
  /* bearing coefficients at the current spin speed (only their entries are rewritten) */
  if (c->spd) whirl_system_speed_values(c->sys, c->speed, c->K.val, c->C.val);
  if (c->sys->n_nl) { /* slave DOFs of rigid links included: elements there read them */
    whirl_system_expand(c->sys, y, c->qf);
    whirl_system_expand(c->sys, c->u, c->qdf);
  }
}

static whirl_system_point sys_point(const tran_ctx *c, const double *y) {
  whirl_system_point x = {.t = c->t, .q = c->qf, .qd = c->qdf, .phi = c->phi, .phid = c->speed,
                          .s = c->n_s ? y + c->i_s : NULL,
                          .q_ground = c->has_base ? c->ground_q : NULL,
                          .qd_ground = c->has_base ? c->ground_qd : NULL};
  return x;
}

/* Record a failure inside a callback (IDA only sees the return code). */
static int cb_fail(tran_ctx *c, whirl_status s, int recoverable) {
  if (!c->cb_status) c->cb_status = s;
  return recoverable ? 1 : -1;
}

/* The root of an element whose margin is <= 0 at the current point (after
 * eval_point), or -1.  Elements may refuse states past their event (rings
 * that would intersect); a failed trial step there is the event, not an
 * integrator failure. */
static long violated_root(tran_ctx *c, const double *y) {
  whirl_system_point x = sys_point(c, y);
  for (size_t r = 0; r < c->n_roots; r++) {
    if ((long)r == c->stop_root) continue;
    size_t e = c->root_elem[r];
    const whirl_nl_element *el = &c->sys->nl[e];
    double qe[WHIRL_NL_MAX_DOF], qde[WHIRL_NL_MAX_DOF];
    whirl_nl_point pt;
    whirl_system_nl_point(c->sys, e, &x, c->s_off[e], qe, qde, &pt);
    const char *what = NULL;
    if (!(el->type->margin(el->params, &pt, &what) > 0.0)) return (long)r;
  }
  return -1;
}

/* ---- residual ---------------------------------------------------------------------- */

static int residual(realtype t, N_Vector yy, N_Vector ypv, N_Vector rr, void *user) {
  tran_ctx *c = user;
  const whirl_system *sys = c->sys;
  const double *y = NV_DATA_S(yy), *yp = NV_DATA_S(ypv);
  double *r = NV_DATA_S(rr);
  const size_t n = c->n;
  eval_point(c, t, y, yp);

  /* force rows: M a + (C + Ω G) u + K q - f = 0 */
  whirl_csc_gemv(&sys->M, 1.0, c->a, 0.0, r);
  whirl_csc_gemv(&c->C, 1.0, c->u, 1.0, r);
  if (c->opts->rayleigh_beta > 0.0) whirl_csc_gemv(c->K_beta, c->opts->rayleigh_beta, c->u, 1.0, r);
  if (c->speed != 0.0) whirl_csc_gemv(&sys->G, c->speed, c->u, 1.0, r);
  whirl_csc_gemv(&c->K, 1.0, y, 1.0, r);
  for (size_t i = 0; i < n; i++) r[i] -= c->f_const[i];
  const double W = c->speed, W2 = W * W, Wd = c->speed_d;
  double coupling = 0.0; /* unbalance reaction torque in the spin equation [N m] */
  for (size_t k = 0; k < c->n_ub; k++) {
    const tran_unbalance *b = &c->ub[k];
    double th = c->phi + b->beta, cs = cos(th), sn = sin(th);
    double fxy[2] = {b->me * (W2 * cs + Wd * sn), b->me * (W2 * sn - Wd * cs)}, acc[2] = {0.0, 0.0};
    for (int a = 0; a < 2; a++)
      for (size_t j = 0; j < b->n[a]; j++) {
        r[b->l[a][j]] -= b->coef[a][j] * fxy[a];
        acc[a] += b->coef[a][j] * c->a[b->l[a][j]];
      }
    coupling += b->me * (acc[1] * cs - acc[0] * sn);
  }
  if (c->has_base)
    for (int d = 0; d < 6; d++) {
      if (c->base_amp[d] == 0.0) continue;
      double arg = c->base_nu * t + c->base_phase[d];
      double ug = c->base_amp[d] * sin(arg), vg = c->base_amp[d] * c->base_nu * cos(arg);
      const double *kg = c->Kg + (size_t)d * n, *cg = c->Cg + (size_t)d * n;
      for (size_t i = 0; i < n; i++) r[i] -= kg[i] * ug + cg[i] * vg;
    }
  if (c->opts->force) {
    memset(c->f, 0, n * sizeof *c->f);
    if (c->opts->force(t, c->f, c->opts->force_ctx)) {
      whirl_error_set(&c->cb_err, WHIRL_EINVAL, NULL, 0, 0, "transient: the external force failed at t = %.9g s", t);
      return cb_fail(c, WHIRL_EINVAL, 0);
    }
    for (size_t i = 0; i < n; i++) r[i] -= c->f[i];
  }
  if (sys->n_nl) {
    memset(c->f, 0, n * sizeof *c->f);
    whirl_system_point x = sys_point(c, y);
    whirl_status s = whirl_system_nl_eval(sys, &x, c->f, NULL, NULL, c->n_s ? c->sd : NULL, &c->cb_err);
    if (s) {
      c->pending_root = violated_root(c, y);
      return cb_fail(c, s, 1); /* recoverable: IDA retries with a smaller step */
    }
    c->pending_root = -1;
    for (size_t i = 0; i < n; i++) r[i] -= c->f[i];
  }
  /* kinematic rows q' - v = 0 */
  for (size_t m = 0; m < c->n_m; m++) r[n + m] = yp[c->live_of_vel[m]] - y[n + m];
  /* spin rows */
  if (c->free_spin) {
    r[c->i_phi] = yp[c->i_phi] - y[c->i_speed];
    r[c->i_speed] = c->Jp * yp[c->i_speed] + (c->opts->no_unbalance_torque ? 0.0 : coupling) -
                    net_torque(c, t, W, NULL);
  }
  for (size_t k = 0; k < c->n_s; k++) r[c->i_s + k] = yp[c->i_s + k] - c->sd[k];
  for (size_t i = 0; i < c->n_eq; i++)
    if (!isfinite(r[i])) {
      whirl_error_set(&c->cb_err, WHIRL_EINVAL, NULL, 0, 0, "transient: non-finite residual at t = %.9g s", t);
      return cb_fail(c, WHIRL_EINVAL, 1);
    }
  return 0;
}

/* ---- Jacobian ------------------------------------------------------------------------ */

/* Where Jacobian entries go: the IDA matrix (values) or triplets (the KLU
 * pattern, values ignored).  One routine fills both, so the pattern always
 * covers the values.  Every entry is given as its two parts, dF/dy (a) and
 * dF/dy' (b), and enters as wy a + cj b: IDA's iteration matrix has wy = 1;
 * wy = 0, cj = 1 gives dF/dy' alone, the matrix of the consistent initial
 * derivatives (F is affine in y' when every DOF has mass). */
typedef struct jac_sink {
  tran_ctx *c;
  SUNMatrix A;          /* values mode */
  whirl_triplets *pat;  /* pattern mode */
  double cj;            /* IDA's c_j [1/s] */
  double wy;            /* weight of dF/dy: 1, or 0 for dF/dy' alone */
  whirl_status status;
} jac_sink;

static void put2(jac_sink *k, size_t i, size_t j, double dy, double dyp) {
  if (k->pat) {
    if (!k->status) k->status = whirl_triplets_add(k->pat, i, j, 1.0);
    return;
  }
  double v = k->wy * dy + k->cj * dyp;
  if (v != 0.0) k->c->ls->add(k->c, k->A, i, j, v);
}

/* dF/dy only */
static void put(jac_sink *k, size_t i, size_t j, double dy) { put2(k, i, j, dy, 0.0); }

/* dF_i/d(velocity of live DOF j) = v: the column of v_j (a dF/dy entry), or
 * for a massless DOF, whose velocity is q_j', the dF/dy' entry of q_j. */
static void put_u(jac_sink *k, size_t i, size_t j, double v) {
  long m = k->c->vel_of[j];
  if (m >= 0) put2(k, i, k->c->n + (size_t)m, v, 0.0);
  else put2(k, i, j, 0.0, v);
}

static void put_csc(jac_sink *k, const whirl_csc *A, double alpha, int velocity) {
  if (!A->colptr) return;
  for (size_t j = 0; j < A->ncol; j++)
    for (whirl_index p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
      if (velocity) put_u(k, (size_t)A->rowind[p], j, alpha * A->val[p]);
      else put(k, (size_t)A->rowind[p], j, alpha * A->val[p]);
    }
}

/* Live DOFs and coefficients of element DOF d (two at a slave node of a
 * rigid link, none when eliminated). */
static size_t elem_terms(const whirl_system *sys, const whirl_nl_element *e, size_t d, size_t live[2], double c[2]) {
  return whirl_system_dof_terms(sys, WHIRL_DOF_PER_NODE * e->node[d / WHIRL_DOF_PER_NODE] + d % WHIRL_DOF_PER_NODE,
                                live, c);
}

/* Forward-difference column of the element forces: F = ... - f_nl, so
 * dF/dx = -(f_nl(x + h) - f_nl(x)) / h, on the rows of the elements' DOFs. */
static void nl_fd_column(jac_sink *k, const double *y, size_t col, int which) {
  tran_ctx *c = k->c;
  const whirl_system *sys = c->sys;
  if (k->pat) {
    for (size_t e = 0; e < sys->n_nl; e++)
      for (size_t d = 0; d < whirl_nl_ndof(&sys->nl[e]); d++) {
        size_t li[2];
        double cf[2];
        size_t nt = elem_terms(sys, &sys->nl[e], d, li, cf);
        for (size_t t = 0; t < nt; t++) put(k, li[t], col, 1.0);
      }
    return;
  }
  whirl_system_point x = sys_point(c, y);
  double h = fd_step(which ? x.phid : x.phi);
  if (which) x.phid += h;
  else x.phi += h;
  memset(c->f1, 0, c->n * sizeof *c->f1);
  whirl_status s = whirl_system_nl_eval(sys, &x, c->f1, NULL, NULL, NULL, &c->cb_err);
  if (s) {
    k->status = s;
    return;
  }
  for (size_t i = 0; i < c->n; i++)
    if (c->f1[i] != c->f[i]) put(k, i, col, -(c->f1[i] - c->f[i]) / h);
}

/* Columns of element e's internal states (its forces and state rates) and
 * its state rates' dependence on its DOFs and the spin, by forward
 * differences on the element alone. */
static void nl_state_block(jac_sink *k, const double *y, size_t e) {
  tran_ctx *c = k->c;
  const whirl_system *sys = c->sys;
  const whirl_nl_element *el = &sys->nl[e];
  size_t nd = whirl_nl_ndof(el), ns = el->type->n_states ? el->type->n_states(el->params) : 0;
  if (ns == 0) return;
  size_t row0 = c->i_s + c->s_off[e];
  if (k->pat) {
    for (size_t a = 0; a < ns; a++) {
      for (size_t b = 0; b < ns; b++) put(k, row0 + a, row0 + b, 1.0);
      for (size_t d = 0; d < nd; d++) {
        size_t li[2];
        double cf[2];
        size_t nt = elem_terms(sys, el, d, li, cf);
        for (size_t t = 0; t < nt; t++) {
          put(k, li[t], row0 + a, 1.0);   /* force on DOF li vs state a */
          put(k, row0 + a, li[t], 1.0);   /* rate a vs q_li */
          put_u(k, row0 + a, li[t], 1.0); /* rate a vs velocity li */
        }
      }
      if (c->free_spin) {
        put(k, row0 + a, c->i_phi, 1.0);
        put(k, row0 + a, c->i_speed, 1.0);
      }
    }
    return;
  }
  whirl_system_point x = sys_point(c, y);
  double qe[WHIRL_NL_MAX_DOF], qde[WHIRL_NL_MAX_DOF], f0[WHIRL_NL_MAX_DOF], f1[WHIRL_NL_MAX_DOF];
  whirl_nl_point pt;
  whirl_system_nl_point(sys, e, &x, c->s_off[e], qe, qde, &pt);
  double *s = c->sbuf, *g0 = c->sd, *g1 = c->sd1; /* element-sized slices */
  memcpy(s, pt.s, ns * sizeof *s);
  pt.s = s;
  whirl_status st = el->type->force(el->params, &pt, f0, NULL, NULL, &c->cb_err);
  if (!st) st = el->type->state_rate(el->params, &pt, g0, &c->cb_err);
  /* d/d(state b): force rows and rate rows */
  for (size_t b = 0; b < ns && !st; b++) {
    double h = fd_step(s[b]), keep = s[b];
    s[b] += h;
    st = el->type->force(el->params, &pt, f1, NULL, NULL, &c->cb_err);
    if (!st) st = el->type->state_rate(el->params, &pt, g1, &c->cb_err);
    s[b] = keep;
    if (st) break;
    for (size_t d = 0; d < nd; d++) {
      size_t li[2];
      double cf[2];
      size_t nt = elem_terms(sys, el, d, li, cf);
      for (size_t t = 0; t < nt; t++) put(k, li[t], row0 + b, -cf[t] * (f1[d] - f0[d]) / h);
    }
    for (size_t a = 0; a < ns; a++) put(k, row0 + a, row0 + b, -(g1[a] - g0[a]) / h);
  }
  /* rates vs the element's displacements and velocities */
  for (size_t d = 0; d < nd && !st; d++) {
    size_t li[2];
    double cf[2];
    size_t nt = elem_terms(sys, el, d, li, cf); /* d(rate)/d(q_live) = Σ_d d(rate)/d(qe_d) coef */
    if (nt == 0) continue;
    for (int vel = 0; vel < 2 && !st; vel++) {
      double *z = vel ? qde : qe, h = fd_step(z[d]), keep = z[d];
      z[d] += h;
      st = el->type->state_rate(el->params, &pt, g1, &c->cb_err);
      z[d] = keep;
      for (size_t a = 0; a < ns && !st; a++) {
        double v = -(g1[a] - g0[a]) / h;
        for (size_t t = 0; t < nt; t++) {
          if (vel) put_u(k, row0 + a, li[t], cf[t] * v);
          else put(k, row0 + a, li[t], cf[t] * v);
        }
      }
    }
  }
  /* rates vs φ and Ω */
  for (int w = 0; w < 2 && c->free_spin && !st; w++) {
    double *z = w ? &pt.phid : &pt.phi, h = fd_step(*z), keep = *z;
    *z += h;
    st = el->type->state_rate(el->params, &pt, g1, &c->cb_err);
    *z = keep;
    for (size_t a = 0; a < ns && !st; a++) put(k, row0 + a, w ? c->i_speed : c->i_phi, -(g1[a] - g0[a]) / h);
  }
  if (st) k->status = st;
}

static void jac_fill(jac_sink *k, double t, const double *y, const double *yp) {
  tran_ctx *c = k->c;
  const whirl_system *sys = c->sys;
  const size_t n = c->n;
  if (!k->pat) eval_point(c, t, y, yp);
  const double W = c->speed, Wd = c->speed_d;

  /* force rows: K q, (C + Ω G) u, M v' */
  put_csc(k, &c->K, 1.0, 0);
  put_csc(k, &c->C, 1.0, 1);
  if (c->opts->rayleigh_beta > 0.0) put_csc(k, c->K_beta, c->opts->rayleigh_beta, 1);
  put_csc(k, &sys->G, k->pat ? 1.0 : W, 1);
  if (sys->M.colptr)
    for (size_t j = 0; j < n; j++) {
      long m = c->vel_of[j];
      if (m < 0) continue; /* a massless DOF has an empty M column */
      for (whirl_index p = sys->M.colptr[j]; p < sys->M.colptr[j + 1]; p++)
        put2(k, (size_t)sys->M.rowind[p], n + (size_t)m, 0.0, sys->M.val[p]);
    }
  /* kinematic rows q' - v */
  for (size_t m = 0; m < c->n_m; m++) {
    put2(k, n + m, c->live_of_vel[m], 0.0, 1.0);
    put(k, n + m, n + m, -1.0);
  }
  /* Ω column of the force rows: G u */
  if (c->free_spin && sys->G.colptr)
    for (size_t j = 0; j < n; j++)
      for (whirl_index p = sys->G.colptr[j]; p < sys->G.colptr[j + 1]; p++)
        put(k, (size_t)sys->G.rowind[p], c->i_speed, sys->G.val[p] * c->u[j]);
  /* ... and (dK/dΩ) q + (dC/dΩ) u of speed-dependent bearings (the interpolant's derivative) */
  if (c->free_spin && c->spd) {
    memset(c->f1, 0, n * sizeof *c->f1);
    memset(c->spd_rows, 0, n);
    whirl_system_speed_dforce(sys, W, k->pat ? NULL : y, k->pat ? NULL : c->u, k->pat ? NULL : c->f1, c->spd_rows);
    for (size_t i = 0; i < n; i++)
      if (c->spd_rows[i]) put(k, i, c->i_speed, c->f1[i]);
  }
  /* unbalance: force rows vs φ, Ω, Ω'; its reaction in the spin row */
  if (c->free_spin)
    for (size_t b = 0; b < c->n_ub; b++) {
      const tran_unbalance *ub = &c->ub[b];
      double th = c->phi + ub->beta, cs = cos(th), sn = sin(th), me = ub->me;
      /* per axis a (x, y): d(force)/dφ, d(force)/dΩ, d(force)/dΩ' */
      const double dphi[2] = {-me * (-W * W * sn + Wd * cs), -me * (W * W * cs + Wd * sn)};
      const double dW[2] = {-2.0 * me * W * cs, -2.0 * me * W * sn}, dWd[2] = {-me * sn, me * cs};
      const double dacc[2] = {-me * sn, me * cs}; /* coupling = me (a_y cos - a_x sin) */
      double acc[2] = {0.0, 0.0};
      for (int a = 0; a < 2; a++)
        for (size_t j = 0; j < ub->n[a]; j++) {
          size_t l = ub->l[a][j];
          double cf = ub->coef[a][j];
          acc[a] += cf * c->a[l];
          put(k, l, c->i_phi, cf * dphi[a]);
          put2(k, l, c->i_speed, cf * dW[a], cf * dWd[a]);
          if (!c->opts->no_unbalance_torque) put2(k, c->i_speed, n + (size_t)c->vel_of[l], 0.0, cf * dacc[a]);
        }
      if (!c->opts->no_unbalance_torque) put(k, c->i_speed, c->i_phi, me * (-acc[1] * sn - acc[0] * cs));
    }
  /* spin rows */
  if (c->free_spin) {
    double dT;
    net_torque(c, t, W, &dT);
    put2(k, c->i_phi, c->i_phi, 0.0, 1.0);
    put(k, c->i_phi, c->i_speed, -1.0);
    put2(k, c->i_speed, c->i_speed, -dT, c->Jp);
  }
  /* nonlinear elements */
  if (sys->n_nl) {
    if (k->pat) {
      for (size_t e = 0; e < sys->n_nl; e++) {
        size_t nd = whirl_nl_ndof(&sys->nl[e]);
        for (size_t a = 0; a < nd; a++) {
          size_t la[2], lb[2];
          double ca[2], cb[2];
          size_t na = elem_terms(sys, &sys->nl[e], a, la, ca);
          for (size_t ta = 0; ta < na; ta++)
            for (size_t b = 0; b < nd; b++) {
              size_t nb = elem_terms(sys, &sys->nl[e], b, lb, cb);
              for (size_t tb = 0; tb < nb; tb++) {
                put(k, la[ta], lb[tb], 1.0);
                put_u(k, la[ta], lb[tb], 1.0);
              }
            }
        }
      }
    } else {
      c->tk.nnz = c->tc.nnz = 0;
      memset(c->f, 0, n * sizeof *c->f);
      whirl_system_point x = sys_point(c, y);
      whirl_status s = whirl_system_nl_eval(sys, &x, c->f, &c->tk, &c->tc, NULL, &c->cb_err);
      if (s) {
        k->status = s;
        return;
      }
      for (size_t p = 0; p < c->tk.nnz; p++) put(k, (size_t)c->tk.row[p], (size_t)c->tk.col[p], c->tk.val[p]);
      for (size_t p = 0; p < c->tc.nnz; p++) put_u(k, (size_t)c->tc.row[p], (size_t)c->tc.col[p], c->tc.val[p]);
    }
    if (c->free_spin) {
      nl_fd_column(k, y, c->i_phi, 0);
      nl_fd_column(k, y, c->i_speed, 1);
    }
    for (size_t e = 0; e < sys->n_nl && !k->status; e++) nl_state_block(k, y, e);
    for (size_t a = 0; a < c->n_s; a++) put2(k, c->i_s + a, c->i_s + a, 0.0, 1.0);
  }
}

whirl_status tran_jac_pattern(tran_ctx *c, whirl_triplets *t) {
  size_t cap = 4 * (whirl_csc_nnz(&c->sys->K) + whirl_csc_nnz(&c->sys->M) + whirl_csc_nnz(&c->sys->C) +
                    whirl_csc_nnz(&c->sys->G)) + 4 * c->n_eq + 300 * c->sys->n_nl + 16;
  whirl_status s = whirl_triplets_init(t, c->n_eq, c->n_eq, cap);
  if (s) return s;
  jac_sink k = {.c = c, .A = NULL, .pat = t, .cj = 1.0, .wy = 1.0, .status = WHIRL_OK};
  jac_fill(&k, c->opts->t0, NULL, NULL);
  /* the diagonal always, so KLU sees a structurally full pattern */
  for (size_t i = 0; i < c->n_eq && !k.status; i++) put(&k, i, i, 1.0);
  return k.status;
}

static int jacobian(realtype t, realtype cj, N_Vector yy, N_Vector ypv, N_Vector rr, SUNMatrix J, void *user,
                    N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)rr;
  (void)t1;
  (void)t2;
  (void)t3;
  tran_ctx *c = user;
  c->ls->begin(c, J);
  jac_sink k = {.c = c, .A = J, .pat = NULL, .cj = cj, .wy = 1.0, .status = WHIRL_OK};
  jac_fill(&k, t, NV_DATA_S(yy), NV_DATA_S(ypv));
  return k.status ? cb_fail(c, k.status, 1) : 0;
}

/* Consistent initial derivatives with y0 fixed.  When every live DOF has
 * mass, F is affine in y' (the elements see v, a state), so one solve with
 * A = dF/dy' gives them exactly: y'0 = -A^{-1} F(t0, y0, 0).  (IDACalcIC's
 * Newton iteration on y' carries dF/dy in its matrix and converges at the
 * rate (ω_max / c_j)², which fails for stiff shaft meshes.) */
static whirl_status initial_derivatives(tran_ctx *c, SUNMatrix A, SUNLinearSolver LS, N_Vector y, N_Vector yp,
                                        N_Vector rhs, whirl_error *err) {
  const double t0 = c->opts->t0;
  N_VConst(0.0, yp);
  if (residual(t0, y, yp, rhs, c)) {
    if (err) *err = c->cb_err;
    return c->cb_status ? c->cb_status : WHIRL_EINVAL;
  }
  N_VScale(-1.0, rhs, rhs);
  c->ls->begin(c, A);
  jac_sink k = {.c = c, .A = A, .pat = NULL, .cj = 1.0, .wy = 0.0, .status = WHIRL_OK};
  jac_fill(&k, t0, NV_DATA_S(y), NV_DATA_S(yp));
  if (k.status) {
    if (err) *err = c->cb_err;
    return k.status;
  }
  if (SUNLinSolInitialize(LS) || SUNLinSolSetup(LS, A))
    return whirl_error_set(err, WHIRL_ESINGULAR, NULL, 0, 0,
                           "transient: the mass matrix (with Jp) is singular: no consistent initial accelerations");
  if (SUNLinSolSolve(LS, A, yp, rhs, 0.0))
    return whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "transient: initial accelerations: solve failed");
  for (size_t i = 0; i < c->n_eq; i++)
    if (!isfinite(NV_DATA_S(yp)[i]))
      return whirl_error_set(err, WHIRL_ESINGULAR, NULL, 0, 0, "transient: non-finite initial accelerations");
  return WHIRL_OK;
}

/* ---- events ------------------------------------------------------------------------ */

static int roots(realtype t, N_Vector yy, N_Vector ypv, realtype *g, void *user) {
  tran_ctx *c = user;
  const double *y = NV_DATA_S(yy);
  eval_point(c, t, y, NV_DATA_S(ypv));
  whirl_system_point x = sys_point(c, y);
  for (size_t r = 0; r < c->n_roots; r++) {
    if ((long)r == c->stop_root) {
      g[r] = c->speed - c->stop_speed;
      continue;
    }
    size_t e = c->root_elem[r];
    const whirl_nl_element *el = &c->sys->nl[e];
    double qe[WHIRL_NL_MAX_DOF], qde[WHIRL_NL_MAX_DOF];
    whirl_nl_point pt;
    whirl_system_nl_point(c->sys, e, &x, c->s_off[e], qe, qde, &pt);
    const char *what = NULL;
    g[r] = el->type->margin(el->params, &pt, &what);
    if (!isfinite(g[r])) {
      whirl_error_set(&c->cb_err, WHIRL_EINVAL, NULL, 0, 0, "transient: element %zu (%s) returned a non-finite margin",
                      e + 1, el->type->name);
      return cb_fail(c, WHIRL_EINVAL, 0);
    }
  }
  return 0;
}

static void ida_error_handler(int code, const char *module, const char *function, char *msg, void *user) {
  (void)module;
  tran_ctx *c = user;
  if (code < 0) snprintf(c->ida_msg, sizeof c->ida_msg, "%s: %s", function, msg);
}

/* ---- set-up ------------------------------------------------------------------------- */

static whirl_status check_opts(const whirl_system *sys, const whirl_transient_opts *o, whirl_error *err) {
#define BAD(...) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, __VA_ARGS__)
  if (!isfinite(o->t0) || !isfinite(o->t_end) || !(o->t_end > o->t0)) BAD("transient: t_end must be finite and > t0");
  if (!isfinite(o->dt_out) || !(o->dt_out > 0.0)) BAD("transient: dt_out must be > 0");
  if (!isfinite(o->speed0) || !isfinite(o->phi0)) BAD("transient: speed0 and phi0 must be finite");
  if (o->spin != WHIRL_SPIN_FREE && o->spin != WHIRL_SPIN_PRESCRIBED) BAD("transient: unknown spin mode");
  if (!isfinite(o->Jp) || o->Jp < 0.0) BAD("transient: Jp must be >= 0 (0 = the system's)");
  if (!isfinite(o->rayleigh_beta) || o->rayleigh_beta < 0.0) BAD("transient: rayleigh_beta must be >= 0");
  if (isnan(o->stop_speed)) BAD("transient: stop_speed is NaN");
  if (o->n_torques && !o->torques) BAD("transient: n_torques > 0 without torques");
  for (size_t k = 0; k < o->n_torques; k++) {
    whirl_status s = whirl_torque_check(&o->torques[k], err);
    if (s) return s;
  }
  if (o->n_unbalances && !o->unbalances) BAD("transient: n_unbalances > 0 without unbalances");
  double tol[] = {o->rtol, o->atol_q, o->atol_v, o->atol_phi, o->atol_speed, o->atol_s, o->max_step, o->min_step};
  for (size_t k = 0; k < sizeof tol / sizeof tol[0]; k++)
    if (!isfinite(tol[k]) || tol[k] < 0.0) BAD("transient: tolerances, max_step and min_step must be finite and >= 0");
  if (o->max_steps < 0) BAD("transient: max_steps must be >= 0");
  if (o->max_order < 0 || o->max_order > 5) BAD("transient: max_order must be in 0..5");
  if (o->n_probes && !o->probes) BAD("transient: n_probes > 0 without probes");
  for (size_t p = 0; p < o->n_probes; p++)
    if (o->probes[p] >= sys->n_nodes) BAD("transient: probe %zu: node index %zu out of range", p + 1, o->probes[p]);
  if (o->ls != WHIRL_TRANSIENT_LS_AUTO && o->ls != WHIRL_TRANSIENT_LS_DENSE && o->ls != WHIRL_TRANSIENT_LS_KLU)
    BAD("transient: unknown linear solver");
  if (o->base) {
    const whirl_transient_base_motion *b = o->base;
    if (!isfinite(b->freq) || !(b->freq > 0.0)) BAD("transient: base motion frequency must be > 0");
    for (int d = 0; d < 6; d++)
      if (!isfinite(b->amp[d]) || !isfinite(b->phase[d])) BAD("transient: base motion amplitudes must be finite");
    if (b->n_bearings && !b->bearings) BAD("transient: base motion without its bearings");
  }
  return WHIRL_OK;
#undef BAD
}

/* Operating point (n_full): q_init, or the static solution of the full
 * (nonlinear) system at rest. */
static whirl_status operating_point(const whirl_system *sys, const whirl_transient_opts *o, double *q,
                                    whirl_error *err) {
  if (o->q_init) {
    for (size_t i = 0; i < sys->n_full; i++)
      if (!isfinite(o->q_init[i]))
        return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "transient: q_init[%zu] is not finite", i);
    memcpy(q, o->q_init, sys->n_full * sizeof *q);
    return WHIRL_OK;
  }
  whirl_static_result *st = NULL;
  /* at the initial speed: an oil film carries its load only when spinning */
  whirl_status s = whirl_static_solve_nonlinear_at(sys, NULL, o->speed0, &st, NULL, err);
  if (s) {
    if (err) {
      char m[WHIRL_ERROR_MSG_MAX];
      snprintf(m, sizeof m, "%s", err->message);
      whirl_error_set(err, s, err->file[0] ? err->file : NULL, err->line, err->col,
                      "transient: no static operating point to start from (pass q_init): %.400s", m);
    }
    return s;
  }
  memcpy(q, st->q, sys->n_full * sizeof *q);
  whirl_static_result_free(st);
  return WHIRL_OK;
}

/* The constant force that keeps q_op in equilibrium in the linearised
 * model: f_nl(q_op) + K_nl q_op with K_nl = K_lin - K. */
static whirl_status linear_bias(const whirl_system *sys, const whirl_system *lin, const double *q_op, double speed,
                                double *f, whirl_error *err) {
  double *ql = malloc((sys->n + 1) * sizeof *ql);
  if (!ql) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
  for (size_t i = 0; i < sys->n; i++) ql[i] = q_op[sys->full_of_live[i]];
  whirl_status s = whirl_system_nl_forces(sys, q_op, NULL, speed, f, NULL, NULL, err);
  if (!s) {
    whirl_csc_gemv(&lin->K, 1.0, ql, 1.0, f);
    whirl_csc_gemv(&sys->K, -1.0, ql, 1.0, f);
  }
  free(ql);
  return s;
}

/* Σ over bearings to ground of K_b, C_b (live rows) per direction d. */
static whirl_status base_matrices(tran_ctx *c, const whirl_transient_base_motion *b, whirl_error *err) {
  const whirl_system *sys = c->sys;
  c->Kg = calloc(6 * c->n + 1, sizeof *c->Kg);
  c->Cg = calloc(6 * c->n + 1, sizeof *c->Cg);
  if (!c->Kg || !c->Cg) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
  for (size_t k = 0; k < b->n_bearings; k++) {
    const whirl_bearing *br = &b->bearings[k];
    if (br->to != WHIRL_GROUND) continue;
    if (br->node >= sys->n_nodes)
      return whirl_error_set(err, WHIRL_EINVAL, NULL, br->pos.line, br->pos.col,
                             "transient: base motion: bearing %zu node out of range", k + 1);
    double Kb[36], Cb[36];
    whirl_fe_bearing_at(br, c->opts->speed0, Kb, Cb); /* speed tables at the initial speed */
    for (int d = 0; d < 6; d++)
      for (int i = 0; i < 6; i++) {
        size_t li[2];
        double cf[2]; /* rows of a slave node of a rigid link act on its master (Tᵀ) */
        size_t nt = whirl_system_dof_terms(sys, 6 * br->node + (size_t)i, li, cf);
        for (size_t t = 0; t < nt; t++) {
          c->Kg[(size_t)d * c->n + li[t]] += cf[t] * Kb[i + 6 * d];
          c->Cg[(size_t)d * c->n + li[t]] += cf[t] * Cb[i + 6 * d];
        }
      }
  }
  memcpy(c->base_amp, b->amp, sizeof c->base_amp);
  memcpy(c->base_phase, b->phase, sizeof c->base_phase);
  c->base_nu = b->freq;
  c->has_base = 1;
  return WHIRL_OK;
}

static whirl_status setup_ctx(tran_ctx *c, const whirl_system *sys, const whirl_transient_opts *o,
                              whirl_error *err) {
  const size_t n = sys->n;
  c->sys = sys;
  c->opts = o;
  c->K = sys->K;
  c->C = sys->C;
  if ((c->spd = whirl_system_speed_dependent(sys))) {
    /* own copies of the K and C values, rewritten at each spin speed (eval_point) */
    size_t nk = whirl_csc_nnz(&sys->K), nc = whirl_csc_nnz(&sys->C);
    c->kc = malloc((nk + nc + 1) * sizeof *c->kc);
    c->spd_rows = malloc(n + 1);
    if (!c->kc || !c->spd_rows) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
    if (nk) memcpy(c->kc, sys->K.val, nk * sizeof *c->kc);
    if (nc) memcpy(c->kc + nk, sys->C.val, nc * sizeof *c->kc);
    c->K.val = c->kc;
    c->C.val = c->kc + nk;
    whirl_system_speed_values(sys, o->speed0, c->K.val, c->C.val);
  }
  c->n = n;
  c->free_spin = o->spin == WHIRL_SPIN_FREE;
  c->stop_root = -1;
  c->pending_root = -1;
  c->vel_of = malloc((n + 1) * sizeof *c->vel_of);
  c->live_of_vel = malloc((n + 1) * sizeof *c->live_of_vel);
  c->s_off = calloc(sys->n_nl + 1, sizeof *c->s_off);
  c->f_const = calloc(n + 1, sizeof *c->f_const);
  c->qf = calloc(sys->n_full + 1, sizeof *c->qf);
  c->qdf = calloc(sys->n_full + 1, sizeof *c->qdf);
  c->u = calloc(n + 1, sizeof *c->u);
  c->a = calloc(n + 1, sizeof *c->a);
  c->f = calloc(n + 1, sizeof *c->f);
  c->f1 = calloc(n + 1, sizeof *c->f1);
  if (!c->vel_of || !c->live_of_vel || !c->s_off || !c->f_const || !c->qf || !c->qdf || !c->u || !c->a ||
      !c->f || !c->f1)
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
  /* massive DOFs: positive mass diagonal (M is symmetric positive
   * semi-definite, so a zero diagonal means a zero row and column) */
  for (size_t i = 0; i < n; i++) {
    double mii = whirl_csc_get(&sys->M, i, i);
    c->vel_of[i] = mii > 0.0 ? (long)c->n_m : -1;
    if (mii > 0.0) c->live_of_vel[c->n_m++] = i;
  }
  size_t pos = n + c->n_m;
  if (c->free_spin) {
    c->i_phi = pos++;
    c->i_speed = pos++;
  }
  c->i_s = pos;
  for (size_t e = 0; e < sys->n_nl; e++) {
    const whirl_nl_element *el = &sys->nl[e];
    size_t ns = el->type->n_states ? el->type->n_states(el->params) : 0;
    if (ns && !el->type->state_rate)
      return whirl_error_set(err, WHIRL_EINVAL, NULL, el->pos.line, el->pos.col,
                             "transient: element %zu (%s) has %zu states but no state_rate", e + 1, el->type->name, ns);
    c->s_off[e] = c->n_s;
    c->n_s += ns;
    if (ns > c->max_ns) c->max_ns = ns;
  }
  c->n_eq = c->i_s + c->n_s;
  c->sd = calloc(c->n_s + 1, sizeof *c->sd);
  c->sd1 = calloc(c->n_s + 1, sizeof *c->sd1);
  c->sbuf = calloc(c->max_ns + 1, sizeof *c->sbuf);
  if (!c->sd || !c->sd1 || !c->sbuf) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
  whirl_status s;
  if (sys->n_nl && ((s = whirl_triplets_init(&c->tk, n, n, 144 * sys->n_nl)) ||
                    (s = whirl_triplets_init(&c->tc, n, n, 144 * sys->n_nl))))
    return whirl_error_set(err, s, NULL, 0, 0, "transient: out of memory");

  /* spin */
  c->Jp = o->Jp > 0.0 ? o->Jp : sys->total_Jp;
  if (c->free_spin && !(c->Jp > 0.0))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "transient: the rotor has no polar inertia for the spin equation "
                           "(give the masses Jp, set opts.Jp, or prescribe the speed)");
  c->stop_speed = o->stop_speed;

  /* unbalances: live, massive x and y */
  c->ub = calloc(o->n_unbalances + 1, sizeof *c->ub);
  if (!c->ub) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
  for (size_t k = 0; k < o->n_unbalances; k++) {
    const whirl_unbalance *u = &o->unbalances[k];
    if (u->node >= sys->n_nodes || !isfinite(u->me) || !isfinite(u->phase))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, u->pos.line, u->pos.col,
                             "transient: unbalance %zu: bad node or values", k + 1);
    tran_unbalance *b = &c->ub[c->n_ub];
    *b = (tran_unbalance){.me = u->me, .beta = u->phase};
    int massive = 1;
    for (int a = 0; a < 2; a++) { /* x, y; at a slave node of a rigid link, the master's DOFs */
      b->n[a] = whirl_system_dof_terms(sys, 6 * u->node + (size_t)a, b->l[a], b->coef[a]);
      if (b->n[a] == 0) massive = 0;
      for (size_t t = 0; t < b->n[a]; t++)
        if (c->vel_of[b->l[a][t]] < 0) massive = 0;
    }
    if (!massive)
      return whirl_error_set(err, WHIRL_EINVAL, NULL, u->pos.line, u->pos.col,
                             "transient: unbalance %zu: its node has no mass in x and y (at a slave node of a "
                             "rigid link: the master's x, y and tilts need mass)",
                             k + 1);
    c->n_ub++;
  }
  if (o->base && (s = base_matrices(c, o->base, err))) return s;

  /* constant force: f_static (+ the bias of a linearised model, added by the caller) */
  for (size_t i = 0; i < n; i++) c->f_const[i] = sys->f_static[i];

  /* events: elements with a margin, then the stop speed */
  c->root_elem = calloc(sys->n_nl + 2, sizeof *c->root_elem);
  if (!c->root_elem) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
  for (size_t e = 0; e < sys->n_nl; e++)
    if (sys->nl[e].type->margin) c->root_elem[c->n_roots++] = e;
  if (c->free_spin && o->stop_speed >= 0.0 && o->speed0 > o->stop_speed) c->stop_root = (long)c->n_roots++;
  return WHIRL_OK;
}

whirl_status whirl_transient_static_offset(const whirl_system *sys, const whirl_offset *terms, size_t n_terms,
                                           double *q_offset, whirl_error *err) {
  return whirl_transient_static_offset_at(sys, 0.0, terms, n_terms, q_offset, err);
}

whirl_status whirl_transient_static_offset_at(const whirl_system *sys, double speed, const whirl_offset *terms,
                                              size_t n_terms, double *q_offset, whirl_error *err) {
  if (!sys || (n_terms && (!terms || !q_offset)))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "offset: no system or no terms");
  if (!isfinite(speed)) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "offset: non-finite speed");
  whirl_static_result *op = NULL, *def = NULL;
  whirl_system *lin = NULL;
  /* K, C of speed-dependent bearings at that speed (as the transient's set-up) */
  whirl_system_view sp;
  if (whirl_system_view_at_speed(sys, speed, &sp))
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
  double *f = calloc(sys->n + 1, sizeof *f);
  if (!f) {
    whirl_system_view_free(&sp);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
  }
  whirl_status s = WHIRL_OK;
  const whirl_system *tan = &sp.sys;
  if (sys->n_nl) {
    /* the tangent at the operating point at `speed`: an oil film has a
     * stiffness (and a load capacity) only while the journal spins */
    if ((s = whirl_static_solve_nonlinear_at(&sp.sys, NULL, speed, &op, NULL, err))) {
      char m[WHIRL_ERROR_MSG_MAX];
      snprintf(m, sizeof m, "%s", err ? err->message : "");
      if (err)
        whirl_error_set(err, s, err->file[0] ? err->file : NULL, err->line, err->col,
                        "offset: no static operating point at %.6g rad/s to push from: %.400s", speed, m);
      goto done;
    }
    if ((s = whirl_system_linearize(&sp.sys, op->q, speed, &lin, err))) goto done;
    tan = lin;
  }
  /* unit-load shapes, one per term; then the sizes that put every listed DOF
   * exactly at its value (A alpha = value, A[i][k] = shape k at DOF i) */
  /* shapes, A, alpha, column maxima, then LAPACK's pivots (lapack_int fits in a double) */
  double *shapes = n_terms ? calloc(n_terms * sys->n_full + n_terms * n_terms + 3 * n_terms, sizeof *shapes) : NULL;
  if (n_terms && !shapes) {
    s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
    goto done;
  }
  double *A = shapes ? shapes + n_terms * sys->n_full : NULL, *alpha = A ? A + n_terms * n_terms : NULL;
  for (size_t k = 0; k < n_terms && !s; k++) {
    const whirl_offset *t = &terms[k];
    size_t li[2];
    double cf[2];
    size_t nt = t->node < sys->n_nodes && t->dof >= 0 && t->dof < 6
                    ? whirl_system_dof_terms(sys, 6 * t->node + (size_t)t->dof, li, cf)
                    : 0;
    if (nt == 0 || !isfinite(t->value)) {
      s = whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "offset %zu: no such DOF or a non-finite value", k + 1);
      break;
    }
    memset(f, 0, sys->n * sizeof *f);
    for (size_t i = 0; i < nt; i++) f[li[i]] += cf[i]; /* unit load [N or N m] there (Tᵀ at a slave node) */
    if ((s = whirl_static_solve(tan, f, &def, err))) break;
    double at = def->q[6 * t->node + (size_t)t->dof];
    if (!(fabs(at) > 0.0) || !isfinite(at)) {
      s = whirl_error_set(err, WHIRL_ESINGULAR, NULL, 0, 0, "offset %zu: a load there does not move the node", k + 1);
      break;
    }
    memcpy(shapes + k * sys->n_full, def->q, sys->n_full * sizeof *shapes);
    whirl_static_result_free(def);
    def = NULL;
  }
  if (!s && n_terms) {
    for (size_t i = 0; i < n_terms; i++) {
      alpha[i] = terms[i].value;
      for (size_t k = 0; k < n_terms; k++) A[i + n_terms * k] = shapes[k * sys->n_full + 6 * terms[i].node + (size_t)terms[i].dof];
    }
    /* LU with partial pivoting (LAPACK); a pivot below 1e-12 of its column's
     * largest entry means two terms prescribe the same motion */
    double *colmax = alpha + n_terms;
    for (size_t c = 0; c < n_terms; c++) {
      colmax[c] = 0.0;
      for (size_t r = 0; r < n_terms; r++) colmax[c] = fmax(colmax[c], fabs(A[r + n_terms * c]));
    }
    lapack_int *ipiv = (lapack_int *)(colmax + n_terms), nt = (lapack_int)n_terms;
    lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, nt, nt, A, nt, ipiv);
    for (size_t c = 0; c < n_terms && !s; c++)
      if (info < 0 || !(fabs(A[c + n_terms * c]) > 1e-12 * colmax[c]) || !isfinite(A[c + n_terms * c]))
        s = whirl_error_set(err, WHIRL_ESINGULAR, NULL, 0, 0,
                            "offset: the terms are not independent (offset %zu repeats a DOF or is fixed by the "
                            "others)", c + 1);
    if (!s && LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', nt, 1, A, nt, ipiv, alpha, nt))
      s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "offset: LAPACK dgetrs failed");
    for (size_t k = 0; k < n_terms && !s; k++)
      for (size_t i = 0; i < sys->n_full; i++) q_offset[i] += alpha[k] * shapes[k * sys->n_full + i];
  }
  free(shapes);
done:
  whirl_static_result_free(def);
  whirl_static_result_free(op);
  whirl_system_free(lin);
  whirl_system_view_free(&sp);
  free(f);
  return s;
}

/* ---- results ---------------------------------------------------------------------------- */

void whirl_trajectory_free(whirl_trajectory *tr) {
  if (!tr) return;
  free(tr->t);
  free(tr->probe);
  free(tr->probe_label);
  free(tr->probe_z);
  free(tr->q);
  free(tr->qd);
  free(tr->s);
  free(tr->phi);
  free(tr->speed);
  free(tr->q_operating);
  free(tr);
}

long whirl_trajectory_probe(const whirl_trajectory *tr, size_t fe_node) {
  for (size_t p = 0; p < tr->n_probes; p++)
    if (tr->probe[p] == fe_node) return (long)p;
  return -1;
}

static whirl_status trajectory_new(const whirl_system *sys, const whirl_transient_opts *o, size_t cap,
                                   const double *q_op, whirl_trajectory **out, whirl_error *err) {
  size_t np = o->n_probes ? o->n_probes : sys->n_nodes, w = 6 * np;
  double values = (double)cap * (double)(w * (o->store_velocity ? 2 : 1) + 3 + whirl_system_nl_n_states(sys));
  if (values > (double)WHIRL_TRANSIENT_MAX_VALUES)
    return whirl_error_set(err, WHIRL_ELIMIT, NULL, 0, 0,
                           "transient: %zu samples of %zu probes would store %.3g values (limit %zu): "
                           "raise dt_out or record fewer probes",
                           cap, np, values, (size_t)WHIRL_TRANSIENT_MAX_VALUES);
  whirl_trajectory *tr = calloc(1, sizeof *tr);
  if (!tr) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
  tr->n_probes = np;
  tr->probe = malloc(np * sizeof *tr->probe);
  tr->probe_label = malloc(np * sizeof *tr->probe_label);
  tr->probe_z = malloc(np * sizeof *tr->probe_z);
  tr->q_operating = malloc(w * sizeof *tr->q_operating);
  tr->t = malloc(cap * sizeof *tr->t);
  tr->phi = malloc(cap * sizeof *tr->phi);
  tr->speed = malloc(cap * sizeof *tr->speed);
  tr->q = malloc(cap * w * sizeof *tr->q);
  if (o->store_velocity) tr->qd = malloc(cap * w * sizeof *tr->qd);
  tr->n_states = whirl_system_nl_n_states(sys); /* hysteresis loops, restarts (Lyapunov segments) */
  if (tr->n_states) tr->s = malloc(cap * tr->n_states * sizeof *tr->s);
  if (!tr->probe || !tr->probe_label || !tr->probe_z || !tr->q_operating || !tr->t || !tr->phi || !tr->speed ||
      !tr->q || (o->store_velocity && !tr->qd) || (tr->n_states && !tr->s)) {
    whirl_trajectory_free(tr);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory for %zu samples", cap);
  }
  for (size_t p = 0; p < np; p++) {
    size_t node = o->n_probes ? o->probes[p] : p;
    tr->probe[p] = node;
    tr->probe_label[p] = sys->node_label[node];
    tr->probe_z[p] = sys->node_z[node];
    for (int d = 0; d < 6; d++) tr->q_operating[6 * p + d] = q_op[6 * node + d];
  }
  tr->linearized = o->linearize != 0;
  *out = tr;
  return WHIRL_OK;
}

static void record(tran_ctx *c, whirl_trajectory *tr, double t, const double *y, const double *yp) {
  size_t k = tr->n_samples++, w = 6 * tr->n_probes;
  eval_point(c, t, y, yp);
  tr->t[k] = t;
  tr->phi[k] = c->phi;
  tr->speed[k] = c->speed;
  for (size_t j = 0; j < tr->n_states && j < c->n_s; j++) tr->s[k * tr->n_states + j] = y[c->i_s + j];
  for (size_t p = 0; p < tr->n_probes; p++)
    for (int d = 0; d < 6; d++) {
      size_t li[2];
      double cf[2];
      size_t nt = whirl_system_dof_terms(c->sys, 6 * tr->probe[p] + (size_t)d, li, cf); /* slaves: rigid motion */
      double q = 0.0, v = 0.0;
      for (size_t j = 0; j < nt; j++) {
        q += cf[j] * y[li[j]];
        v += cf[j] * c->u[li[j]];
      }
      tr->q[k * w + 6 * p + (size_t)d] = q;
      if (tr->qd) tr->qd[k * w + 6 * p + (size_t)d] = v;
    }
}

static void fill_stats(void *mem, tran_ctx *c, SUNMatrix A, whirl_transient_stats *st) {
  IDAGetNumSteps(mem, &st->n_steps);
  IDAGetNumResEvals(mem, &st->n_res_evals);
  IDAGetNumJacEvals(mem, &st->n_jac_evals);
  IDAGetNumLinSolvSetups(mem, &st->n_lin_setups);
  IDAGetNumNonlinSolvIters(mem, &st->n_nonlin_iters);
  IDAGetNumNonlinSolvConvFails(mem, &st->n_nonlin_fails);
  IDAGetNumErrTestFails(mem, &st->n_err_fails);
  if (c->n_roots) IDAGetNumGEvals(mem, &st->n_root_evals);
  IDAGetLastOrder(mem, &st->last_order);
  IDAGetLastStep(mem, &st->last_step);
  IDAGetCurrentTime(mem, &st->t_reached);
  st->n_eq = c->n_eq;
  st->n_massless = c->n - c->n_m;
  st->jac_nnz = c->ls->nnz(c, A);
  st->ls = (int)c->ls->kind;
}

/* The event at a root: which function fired (the state at the root, y, was
 * just evaluated by eval_point). */
static void make_event(tran_ctx *c, const int *found, double t, const double *y, whirl_transient_event *ev) {
  memset(ev, 0, sizeof *ev);
  ev->t = t;
  ev->speed = c->speed;
  for (size_t r = 0; r < c->n_roots; r++) {
    if (!found[r]) continue;
    if ((long)r == c->stop_root) {
      ev->kind = WHIRL_EVENT_STOP_SPEED;
      snprintf(ev->what, sizeof ev->what, "stop speed");
      snprintf(ev->message, sizeof ev->message, "t = %.6g s: the spin speed fell to %.6g rad/s (stop speed)", t,
               c->stop_speed);
      return;
    }
    size_t e = c->root_elem[r];
    const whirl_nl_element *el = &c->sys->nl[e];
    const char *what = NULL;
    double qe[WHIRL_NL_MAX_DOF], qde[WHIRL_NL_MAX_DOF];
    whirl_nl_point pt;
    whirl_system_point x = sys_point(c, y);
    whirl_system_nl_point(c->sys, e, &x, c->s_off[e], qe, qde, &pt);
    (void)el->type->margin(el->params, &pt, &what); /* for its name of the event */
    ev->kind = WHIRL_EVENT_ELEMENT;
    ev->element = e;
    ev->pos = el->pos;
    snprintf(ev->type, sizeof ev->type, "%s", el->type->name ? el->type->name : "element");
    snprintf(ev->what, sizeof ev->what, "%s", what ? what : "event");
    if (el->pos.line > 0)
      snprintf(ev->message, sizeof ev->message, "t = %.6g s, %.6g rad/s: %s (model line %d:%d): %s", t, c->speed,
               ev->type, el->pos.line, el->pos.col, ev->what);
    else
      snprintf(ev->message, sizeof ev->message, "t = %.6g s, %.6g rad/s: %s (element %zu): %s", t, c->speed,
               ev->type, e + 1, ev->what);
    return;
  }
}

/* ---- the solve ------------------------------------------------------------------------------ */

whirl_status whirl_transient_solve(const whirl_system *sys0, const whirl_transient_opts *o, whirl_trajectory **out,
                                   whirl_error *err) {
  double t_start = now_seconds();
  if (!out) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "transient: no output");
  *out = NULL;
  if (!sys0 || !o) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "transient: no system or options");
  whirl_status s = check_opts(sys0, o, err);
  if (s) return s;

  tran_ctx c;
  memset(&c, 0, sizeof c);
  whirl_system_view at0;
  memset(&at0, 0, sizeof at0);
  whirl_system *lin = NULL;
  whirl_trajectory *tr = NULL;
  SUNContext sun = NULL;
  N_Vector y = NULL, yp = NULL, atol = NULL, id = NULL;
  SUNMatrix A = NULL;
  SUNLinearSolver LS = NULL;
  void *mem = NULL;
  int *found = NULL;
  double *q_op = calloc(sys0->n_full + 1, sizeof *q_op);
  if (!q_op) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");

  /* Speed-dependent bearings: the set-up (operating point, linearisation,
   * base-motion rows) sees K, C at speed0; the residual updates them to the
   * current spin speed. */
  if ((s = whirl_system_view_at_speed(sys0, o->speed0, &at0))) {
    s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "transient: out of memory");
    goto done;
  }
  sys0 = &at0.sys;
  if ((s = operating_point(sys0, o, q_op, err))) goto done;
  const whirl_system *sys = sys0;
  if (o->linearize && sys0->n_nl) {
    if ((s = whirl_system_linearize(sys0, q_op, o->speed0, &lin, err))) goto done;
    sys = lin;
  }
  if ((s = setup_ctx(&c, sys, o, err))) goto done;
  c.K_beta = &sys0->K; /* same live DOFs as the linearised copy */
  if (lin && (s = linear_bias(sys0, lin, q_op, o->speed0, c.f_const, err))) goto done;

  /* output times t0 + k dt_out, the last one t_end; one extra slot for an event */
  double span = o->t_end - o->t0;
  double n_int_d = ceil(span / o->dt_out - 1e-9);
  if (!(n_int_d < 1e12)) {
    s = whirl_error_set(err, WHIRL_ELIMIT, NULL, 0, 0, "transient: too many output samples");
    goto done;
  }
  size_t n_int = n_int_d < 1.0 ? 1 : (size_t)n_int_d;
  if ((s = trajectory_new(sys, o, n_int + 2, q_op, &tr, err))) goto done;

  /* IDA */
  s = WHIRL_EINTERNAL;
  if (SUNContext_Create(NULL, &sun)) goto ida_fail;
  sunindextype N = (sunindextype)c.n_eq;
  y = N_VNew_Serial(N, sun);
  yp = N_VNew_Serial(N, sun);
  atol = N_VNew_Serial(N, sun);
  id = N_VNew_Serial(N, sun);
  if (!y || !yp || !atol || !id) goto ida_fail;
  /* fused vector kernels: IDA's predictor, interpolation and error test
   * then make one pass over the state per combination (IDA's own vector
   * operations were most of a seed-001 spin-down's time); IDA clones y */
  if (N_VEnableFusedOps_Serial(y, SUNTRUE) || N_VEnableFusedOps_Serial(yp, SUNTRUE)) goto ida_fail;
  double *y0 = NV_DATA_S(y), *yp0 = NV_DATA_S(yp), *at = NV_DATA_S(atol), *idv = NV_DATA_S(id);
  memset(yp0, 0, c.n_eq * sizeof *yp0);
  for (size_t i = 0; i < c.n; i++) {
    size_t full = sys->full_of_live[i];
    y0[i] = q_op[full] + (o->q_offset ? o->q_offset[full] : 0.0);
    long m = c.vel_of[i];
    double v0 = o->qd_init ? o->qd_init[full] : 0.0;
    if (m >= 0) y0[c.n + (size_t)m] = v0;
    yp0[i] = v0; /* q' = v; a guess for a massless DOF, which IDACalcIC corrects */
  }
  /* a slave DOF of a rigid link may carry an offset only as its master's
   * rigid motion (as whirl_transient_static_offset and a rigid translation
   * give it): anything else could not be represented */
  for (size_t k = 0; k < sys->n_dep; k++) {
    const whirl_dof_dep *dp = &sys->dep[k];
    const double *vec[2] = {o->q_offset, o->qd_init};
    for (int which = 0; which < 2; which++) {
      if (!vec[which]) continue;
      double want = 0.0, scale = fabs(vec[which][dp->full]);
      for (int t = 0; t < dp->n_terms; t++) {
        double v = vec[which][dp->master[t]] * (dp->live[t] >= 0 ? dp->coef[t] : 0.0);
        want += v;
        scale = fmax(scale, fabs(v));
      }
      if (fabs(vec[which][dp->full] - want) > 1e-9 * scale) {
        s = whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                            "transient: initial %s on DOF %zu of node %ld, a slave of rigid link %zu, is not the "
                            "rigid-body motion of its master (%.6g expected, %.6g given): give it at the master",
                            which ? "velocity" : "offset", dp->full % 6, sys->node_label[dp->full / 6], dp->link + 1,
                            want, vec[which][dp->full]);
        goto done;
      }
    }
  }
  if (o->q_offset || o->qd_init)
    for (size_t f = 0; f < sys->n_full; f++)
      if (sys->live_of_full[f] < 0 && !(sys->dep_of_full && sys->dep_of_full[f] >= 0) &&
          ((o->q_offset && o->q_offset[f] != 0.0) || (o->qd_init && o->qd_init[f] != 0.0))) {
        s = whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                            "transient: initial offset or velocity on DOF %zu of node %ld, which the model does not "
                            "have (no mass and no stiffness there)",
                            f % 6, sys->node_label[f / 6]);
        goto done;
      }
  if (c.free_spin) {
    y0[c.i_phi] = o->phi0;
    y0[c.i_speed] = o->speed0;
    yp0[c.i_phi] = o->speed0;
  }
  for (size_t k = 0; k < c.n_s; k++) y0[c.i_s + k] = o->s_init ? o->s_init[k] : 0.0;
  for (size_t i = 0; i < c.n_eq; i++)
    if (!isfinite(y0[i])) {
      s = whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "transient: non-finite initial state (entry %zu)", i);
      goto done;
    }

  /* tolerances and the differential/algebraic split */
  double rtol = o->rtol > 0.0 ? o->rtol : DEFAULT_RTOL;
  double aq = o->atol_q > 0 ? o->atol_q : DEFAULT_ATOL_Q, av = o->atol_v > 0 ? o->atol_v : DEFAULT_ATOL_V;
  for (size_t i = 0; i < c.n_eq; i++) {
    at[i] = i < c.n ? aq : i < c.n + c.n_m ? av : DEFAULT_ATOL_S;
    idv[i] = 1.0;
  }
  if (c.free_spin) {
    at[c.i_phi] = o->atol_phi > 0 ? o->atol_phi : DEFAULT_ATOL_PHI;
    at[c.i_speed] = o->atol_speed > 0 ? o->atol_speed : DEFAULT_ATOL_SPEED;
  }
  for (size_t k = 0; k < c.n_s; k++) at[c.i_s + k] = o->atol_s > 0 ? o->atol_s : DEFAULT_ATOL_S;
  if (c.n_m < c.n) {
    /* a massless DOF is differential when its row has damping on it (a
     * first-order equation), algebraic otherwise */
    double *cdiag = calloc(c.n + 1, sizeof *cdiag);
    if (!cdiag) goto ida_fail;
    for (size_t i = 0; i < c.n; i++)
      cdiag[i] = fabs(whirl_csc_get(&sys->C, i, i)) + o->rayleigh_beta * fabs(whirl_csc_get(c.K_beta, i, i));
    if (sys->n_nl) {
      eval_point(&c, o->t0, y0, yp0);
      c.tc.nnz = 0;
      whirl_system_point x = sys_point(&c, y0);
      if ((s = whirl_system_nl_eval(sys, &x, NULL, NULL, &c.tc, NULL, err))) {
        free(cdiag);
        goto done;
      }
      for (size_t p = 0; p < c.tc.nnz; p++)
        if (c.tc.row[p] == c.tc.col[p]) cdiag[c.tc.row[p]] += fabs(c.tc.val[p]);
    }
    for (size_t i = 0; i < c.n; i++)
      if (c.vel_of[i] < 0 && cdiag[i] == 0.0) idv[i] = 0.0;
    free(cdiag);
  }

  /* events: margins must start positive */
  if (c.n_roots) {
    found = calloc(c.n_roots, sizeof *found);
    double *g = calloc(c.n_roots, sizeof *g);
    if (!found || !g) {
      free(g);
      goto ida_fail;
    }
    if (roots(o->t0, y, yp, g, &c)) {
      free(g);
      s = c.cb_status ? c.cb_status : WHIRL_EINVAL;
      if (err) *err = c.cb_err;
      goto done;
    }
    for (size_t r = 0; r < c.n_roots; r++)
      if ((long)r != c.stop_root && !(g[r] > 0.0)) {
        const whirl_nl_element *el = &sys->nl[c.root_elem[r]];
        free(g);
        s = whirl_error_set(err, WHIRL_EINVAL, NULL, el->pos.line, el->pos.col,
                            "transient: element %zu (%s) starts outside its validity range (margin <= 0 at t0)",
                            c.root_elem[r] + 1, el->type->name);
        goto done;
      }
    free(g);
  }

  /* linear solver */
  if (o->ls == WHIRL_TRANSIENT_LS_DENSE) c.ls = &whirl_tran_ls_dense;
  else if (o->ls == WHIRL_TRANSIENT_LS_KLU) c.ls = &whirl_tran_ls_klu;
  else c.ls = c.n_eq <= WHIRL_TRANSIENT_DENSE_MAX ? &whirl_tran_ls_dense : &whirl_tran_ls_klu;
  if ((s = c.ls->create(&c, sun, y, &A, &LS, err))) goto done;

  s = WHIRL_EINTERNAL;
  mem = IDACreate(sun);
  if (!mem) goto ida_fail;
  IDASetErrHandlerFn(mem, ida_error_handler, &c);
  if (IDAInit(mem, residual, o->t0, y, yp) || IDASetUserData(mem, &c) || IDASVtolerances(mem, rtol, atol) ||
      IDASetId(mem, id) || IDASetLinearSolver(mem, LS, A) || IDASetJacFn(mem, jacobian) ||
      IDASetStopTime(mem, o->t_end))
    goto ida_fail;
  if (o->max_step > 0.0 && IDASetMaxStep(mem, o->max_step)) goto ida_fail;
  if (o->max_order > 0 && IDASetMaxOrd(mem, o->max_order)) goto ida_fail;
  if (IDASetMinStep(mem, o->min_step > 0.0 ? o->min_step : DEFAULT_MIN_STEP_REL * fmin(span, o->dt_out)))
    goto ida_fail;
  if (c.n_roots) {
    int *dir = malloc(c.n_roots * sizeof *dir);
    if (!dir) goto ida_fail;
    for (size_t r = 0; r < c.n_roots; r++) dir[r] = -1; /* margin decreasing through 0, speed falling */
    int bad = IDARootInit(mem, (int)c.n_roots, roots) || IDASetRootDirection(mem, dir);
    free(dir);
    if (bad) goto ida_fail;
  }

  if (c.n_m == c.n) {
    N_Vector rhs = N_VClone(y);
    if (!rhs) goto ida_fail;
    s = initial_derivatives(&c, A, LS, y, yp, rhs, err);
    N_VDestroy(rhs);
    if (s) goto done;
    if (IDAReInit(mem, o->t0, y, yp)) {
      s = WHIRL_EINTERNAL;
      goto ida_fail;
    }
  } else {
    /* massless DOFs: IDACalcIC, with y'_d and the algebraic y_a unknown.
     * tout1 only sets its step scale (h = 1e-3 (tout1 - t0), c_j = 1/h);
     * a tiny one keeps the iteration matrix dominated by c_j dF/dy', so its
     * Newton iteration converges even for stiff meshes (see above). */
    double t1 = 1e-9 * fmin(o->dt_out, span);
    int flag = IDACalcIC(mem, IDA_YA_YDP_INIT, o->t0 + t1);
    if (flag < 0) {
      s = c.cb_status ? c.cb_status : WHIRL_ENOCONV;
      whirl_error_set(err, s, NULL, 0, 0, "transient: no consistent initial state (IDACalcIC %s%s%s%s%s)",
                      ida_flag_name(flag), c.ida_msg[0] ? ": " : "", c.ida_msg, c.cb_status ? "; " : "",
                      c.cb_status ? c.cb_err.message : "");
      goto done;
    }
  }
  if (c.n_m < c.n) IDAGetConsistentIC(mem, y, yp);
  record(&c, tr, o->t0, NV_DATA_S(y), NV_DATA_S(yp));
  if (o->progress) o->progress(o->t0, o->t0, o->t_end, o->progress_ctx);

  long max_steps = o->max_steps > 0 ? o->max_steps : DEFAULT_MAX_STEPS;
  s = WHIRL_OK;
  for (size_t k = 1; k <= n_int; k++) {
    double tout = k == n_int ? o->t_end : o->t0 + (double)k * o->dt_out, tret = tout;
    long steps = 0;
    IDAGetNumSteps(mem, &steps);
    if (steps >= max_steps) {
      s = whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                          "transient: %ld internal steps reached (max_steps) at t = %.6g s", steps, tr->t[tr->n_samples - 1]);
      break;
    }
    IDASetMaxNumSteps(mem, max_steps - steps);
    int flag = IDASolve(mem, tout, &tret, y, yp, IDA_NORMAL);
    if (flag == IDA_ROOT_RETURN) {
      IDAGetRootInfo(mem, found);
      if (tret > tr->t[tr->n_samples - 1]) record(&c, tr, tret, NV_DATA_S(y), NV_DATA_S(yp));
      else eval_point(&c, tret, NV_DATA_S(y), NV_DATA_S(yp));
      make_event(&c, found, tret, NV_DATA_S(y), &tr->event);
      break;
    }
    if (flag < 0 && c.pending_root >= 0) {
      /* the element refused the states past its event: IDA shrank the
       * step until it failed, so the last accepted state lies at the
       * event to within a tiny fraction of the step */
      double tcur = tret;
      IDAGetCurrentTime(mem, &tcur);
      if (tcur > tr->t[tr->n_samples - 1] && !IDAGetDky(mem, tcur, 0, y) && !IDAGetDky(mem, tcur, 1, yp))
        record(&c, tr, tcur, NV_DATA_S(y), NV_DATA_S(yp));
      else
        eval_point(&c, tr->t[tr->n_samples - 1], NV_DATA_S(y), NV_DATA_S(yp));
      memset(found, 0, c.n_roots * sizeof *found);
      found[c.pending_root] = -1;
      make_event(&c, found, tr->t[tr->n_samples - 1], NV_DATA_S(y), &tr->event);
      size_t len = strlen(tr->event.message);
      snprintf(tr->event.message + len, sizeof tr->event.message - len,
               " (the element refuses states past it; located at the last accepted step)");
      c.cb_status = WHIRL_OK;
      break;
    }
    if (flag < 0) {
      s = c.cb_status && c.cb_status != WHIRL_EINVAL ? c.cb_status : WHIRL_ENOCONV;
      double tcur = tret;
      IDAGetCurrentTime(mem, &tcur);
      whirl_error_set(err, s, NULL, 0, 0, "transient: IDA failed at t = %.9g s (%s%s%.200s)%s%.200s", tcur,
                      ida_flag_name(flag), c.ida_msg[0] ? ": " : "", c.ida_msg,
                      c.cb_status ? "; last callback error: " : "", c.cb_status ? c.cb_err.message : "");
      break;
    }
    record(&c, tr, tout, NV_DATA_S(y), NV_DATA_S(yp));
    if (o->progress) o->progress(tout, o->t0, o->t_end, o->progress_ctx);
  }
  fill_stats(mem, &c, A, &tr->stats);
  tr->stats.rtol = rtol;
  if (!s && c.pattern_miss)
    s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0,
                        "transient: %ld Jacobian entries fell outside the KLU pattern (a bug)", c.pattern_miss);
  goto done;

ida_fail:
  if (s == WHIRL_OK) s = WHIRL_EINTERNAL;
  whirl_error_set(err, s, NULL, 0, 0, "transient: SUNDIALS set-up failed%s%s", c.ida_msg[0] ? ": " : "", c.ida_msg);
done:
  if (tr) tr->stats.seconds = now_seconds() - t_start;
  if (s == WHIRL_OK || (s == WHIRL_ENOCONV && tr && tr->n_samples > 0)) {
    *out = tr; /* a failed integration keeps its samples up to the failure */
  } else {
    whirl_trajectory_free(tr);
  }
  if (mem) IDAFree(&mem);
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (y) N_VDestroy(y);
  if (yp) N_VDestroy(yp);
  if (atol) N_VDestroy(atol);
  if (id) N_VDestroy(id);
  if (sun) SUNContext_Free(&sun);
  free(found);
  free(q_op);
  ctx_free(&c);
  whirl_system_free(lin);
  whirl_system_view_free(&at0);
  return s;
}
