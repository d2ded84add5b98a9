/* whirl: evaluating and linearising the system's nonlinear elements
 * (include/whirl/nonlinear.h, system.h). */
#include <stdlib.h>
#include <string.h>

#include "fe/fe_impl.h"
#include "whirl/system.h"

size_t whirl_system_nl_n_states(const whirl_system *sys) {
  size_t n = 0;
  for (size_t k = 0; k < sys->n_nl; k++)
    if (sys->nl[k].type->n_states) n += sys->nl[k].type->n_states(sys->nl[k].params);
  return n;
}

/* Live DOFs and coefficients of element DOF d (a slave DOF of a rigid link
 * stands for its master's DOFs: force scattered with Tᵀ, Jacobian Tᵀ J T). */
static size_t elem_terms(const whirl_system *sys, const whirl_nl_element *e, size_t d, size_t live[2], double c[2]) {
  return whirl_system_dof_terms(sys, WHIRL_DOF_PER_NODE * e->node[d / WHIRL_DOF_PER_NODE] + d % WHIRL_DOF_PER_NODE,
                                live, c);
}

void whirl_system_nl_point(const whirl_system *sys, size_t k, const whirl_system_point *x, size_t s_offset,
                           double *qe, double *qde, whirl_nl_point *out) {
  const whirl_nl_element *e = &sys->nl[k];
  size_t nd = whirl_nl_ndof(e);
  /* A one-node element acts between its node and the ground: with base
   * motion it sees the relative displacement and velocity. */
  const double *qg = e->n_nodes == 1 ? x->q_ground : NULL, *qdg = e->n_nodes == 1 ? x->qd_ground : NULL;
  for (size_t d = 0; d < nd; d++) {
    size_t full = WHIRL_DOF_PER_NODE * e->node[d / WHIRL_DOF_PER_NODE] + d % WHIRL_DOF_PER_NODE;
    size_t local = d % WHIRL_DOF_PER_NODE;
    qe[d] = (x->q ? x->q[full] : 0.0) - (qg ? qg[local] : 0.0);
    qde[d] = (x->qd ? x->qd[full] : 0.0) - (qdg ? qdg[local] : 0.0);
  }
  *out = (whirl_nl_point){.t = x->t, .q = qe, .qd = qde, .phi = x->phi, .phid = x->phid,
                          .s = x->s ? x->s + s_offset : NULL};
}

whirl_status whirl_system_nl_eval(const whirl_system *sys, const whirl_system_point *x, double *f,
                                  whirl_triplets *K_nl, whirl_triplets *C_nl, double *sd, whirl_error *err) {
  size_t s_off = 0;
  for (size_t k = 0; k < sys->n_nl; k++) {
    const whirl_nl_element *e = &sys->nl[k];
    size_t nd = whirl_nl_ndof(e), ns = e->type->n_states ? e->type->n_states(e->params) : 0;
    double qe[WHIRL_NL_MAX_DOF], qde[WHIRL_NL_MAX_DOF], fe[WHIRL_NL_MAX_DOF] = {0};
    double dq[WHIRL_NL_MAX_DOF * WHIRL_NL_MAX_DOF] = {0}, dqd[WHIRL_NL_MAX_DOF * WHIRL_NL_MAX_DOF] = {0};
    whirl_nl_point pt;
    whirl_system_nl_point(sys, k, x, s_off, qe, qde, &pt);
    whirl_status s = e->type->force(e->params, &pt, fe, K_nl ? dq : NULL, C_nl ? dqd : NULL, err);
    if (s) return s;
    if (sd && ns > 0 && e->type->state_rate && (s = e->type->state_rate(e->params, &pt, sd + s_off, err)))
      return s;
    s_off += ns;
    for (size_t i = 0; i < nd; i++) {
      size_t li[2], lj[2];
      double ci[2], cj[2];
      size_t ni = elem_terms(sys, e, i, li, ci); /* 0: eliminated, the element applies nothing there */
      for (size_t a = 0; a < ni; a++) {
        if (f) f[li[a]] += ci[a] * fe[i];
        if (!K_nl && !C_nl) continue;
        for (size_t j = 0; j < nd; j++) {
          size_t nj = elem_terms(sys, e, j, lj, cj);
          for (size_t b = 0; b < nj; b++) {
            double w = ci[a] * cj[b];
            if (K_nl && (s = whirl_triplets_add(K_nl, li[a], lj[b], -w * dq[j * nd + i]))) return s;
            if (C_nl && (s = whirl_triplets_add(C_nl, li[a], lj[b], -w * dqd[j * nd + i]))) return s;
          }
        }
      }
    }
  }
  return WHIRL_OK;
}

whirl_status whirl_system_nl_forces(const whirl_system *sys, const double *q, const double *qd, double phid,
                                    double *f, whirl_triplets *K_nl, whirl_triplets *C_nl, whirl_error *err) {
  whirl_system_point x = {.t = 0.0, .q = q, .qd = qd, .phi = 0.0, .phid = phid};
  return whirl_system_nl_eval(sys, &x, f, K_nl, C_nl, NULL, err);
}

/* dst = a + the triplets' matrix (same shape). */
static whirl_status add_triplets(const whirl_csc *a, const whirl_triplets *t, whirl_csc *dst) {
  whirl_csc b;
  whirl_status s = whirl_csc_from_triplets(t, &b);
  if (s) return s;
  s = whirl_csc_axpby(1.0, a, 1.0, &b, dst);
  whirl_csc_free(&b);
  return s;
}

static whirl_status copy_csc(const whirl_csc *a, whirl_csc *dst) {
  whirl_csc zero = {a->nrow, a->ncol, NULL, NULL, NULL};
  return whirl_csc_axpby(1.0, a, 0.0, &zero, dst);
}

#define DUP_ARRAY(dst, src, count)                                              \
  do {                                                                          \
    size_t bytes_ = (count) * sizeof *(src);                                    \
    (dst) = malloc(bytes_ ? bytes_ : 1);                                        \
    if (!(dst)) goto fail;                                                      \
    if (bytes_) memcpy((dst), (src), bytes_);                                   \
  } while (0)

whirl_status whirl_system_linearize(const whirl_system *sys, const double *q0, double phid,
                                    whirl_system **out, whirl_error *err) {
  *out = NULL;
  whirl_status s = WHIRL_ENOMEM;
  whirl_triplets tk = {0}, tc = {0};
  whirl_csc Kb = {0}, Cb = {0};
  whirl_system *lin = calloc(1, sizeof *lin);
  if (!lin) goto fail;
  *lin = *sys;
  lin->node_z = NULL;
  lin->node_label = NULL;
  lin->live_of_full = NULL;
  lin->full_of_live = NULL;
  lin->dep = NULL;
  lin->dep_of_full = NULL;
  lin->f_static = NULL;
  memset(&lin->M, 0, sizeof lin->M);
  memset(&lin->C, 0, sizeof lin->C);
  memset(&lin->G, 0, sizeof lin->G);
  memset(&lin->K, 0, sizeof lin->K);
  lin->n_nl = 0;
  lin->nl = NULL;
  lin->spd = NULL;
  DUP_ARRAY(lin->node_z, sys->node_z, sys->n_nodes);
  DUP_ARRAY(lin->node_label, sys->node_label, sys->n_nodes);
  DUP_ARRAY(lin->live_of_full, sys->live_of_full, sys->n_full);
  DUP_ARRAY(lin->full_of_live, sys->full_of_live, sys->n);
  DUP_ARRAY(lin->dep, sys->dep, sys->n_dep);
  if (sys->dep_of_full) DUP_ARRAY(lin->dep_of_full, sys->dep_of_full, sys->n_full);
  DUP_ARRAY(lin->f_static, sys->f_static, sys->n);
  if ((s = whirl_triplets_init(&tk, sys->n, sys->n, 36 * sys->n_nl + 1)) ||
      (s = whirl_triplets_init(&tc, sys->n, sys->n, 36 * sys->n_nl + 1)))
    goto fail;
  if ((s = whirl_system_nl_forces(sys, q0, NULL, phid, NULL, &tk, &tc, err))) goto fail;
  /* speed-dependent bearing entries: linearise on the constant parts, then
   * bind the same tables to the new pattern at sys->speed */
  if ((s = whirl_fe_speed_base(sys, &Kb, &Cb))) goto fail;
  if ((s = copy_csc(&sys->M, &lin->M)) || (s = copy_csc(&sys->G, &lin->G)) ||
      (s = add_triplets(&Kb, &tk, &lin->K)) || (s = add_triplets(&Cb, &tc, &lin->C)))
    goto fail;
  if ((s = whirl_fe_speed_clone(sys, lin))) goto fail;
  whirl_csc_free(&Kb);
  whirl_csc_free(&Cb);
  whirl_triplets_free(&tk);
  whirl_triplets_free(&tc);
  *out = lin;
  return WHIRL_OK;
fail:
  whirl_csc_free(&Kb);
  whirl_csc_free(&Cb);
  if (s == WHIRL_OK) s = WHIRL_ENOMEM;
  if (s == WHIRL_ENOMEM && err && err->code == WHIRL_OK)
    whirl_error_set(err, s, NULL, 0, 0, "out of memory while linearising the system");
  whirl_triplets_free(&tk);
  whirl_triplets_free(&tc);
  whirl_system_free(lin);
  return s;
}
