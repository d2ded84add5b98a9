/* whirl: steady-state synchronous response D(Ω) Q = F (include/whirl/response.h).
 *
 * Plan (once per call):
 *   1. Connected components of the pattern of K, M, C, G together (union-find);
 *      only components holding a loaded DOF are solved, the rest of Q is 0
 *      (exact: D is block diagonal over components and their F is 0).
 *   2. The pattern of D restricted to those DOFs, the union of the four
 *      patterns, and for each stored entry of each matrix its position in it,
 *      so that D(Ω) is filled in O(nnz) per speed by one loop over a table
 *      of (matrix, coefficient(Ω)).
 *   3. Sparse path: one UMFPACK symbolic analysis (umfpack_zl_symbolic, packed
 *      complex), then per speed a numeric LU and solve, refined with the same
 *      LU only when the backward error asks for it; the Symbolic object is
 *      read-only in umfpack_zl_numeric, so threads share it.  Dense path:
 *      D(Ω) densified and solved with LAPACK zgesv.
 *   4. whirl_response_refine: local sweeps around under-resolved peaks with
 *      the same plan, merged into the response.
 * Speeds are independent: an OpenMP loop gives each thread its own
 * workspace, and every speed's arithmetic is the same whichever thread runs
 * it, so results equal a serial run bit for bit.  Per-speed status, residual
 * and pivot ratio are reduced after the loop in speed order (the error
 * reported is that of the lowest failing speed, whatever the scheduling). */
#include "whirl/response.h"

#include <dlfcn.h>
#include <lapacke.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <umfpack.h>
#if defined(__GLIBC__) /* defined by any glibc header above */
#include <malloc.h>
#endif

#include "whirl/units.h"

_Static_assert(sizeof(SuiteSparse_long) == sizeof(whirl_index),
               "whirl_index must match SuiteSparse_long for the umfpack_zl_* interface");

/* OpenBLAS (the pthreads build Debian ships) runs large BLAS/LAPACK calls on
 * its own thread pool.  Called from several OpenMP threads at once it
 * oversubscribes the cores and spins: the dense sweep of a 52-DOF rotor took
 * 4.4 s on 2 threads instead of 0.04 s.  During every solve its pool is set
 * to one thread and restored afterwards: also in a serial run, because
 * OpenBLAS's results depend on its thread count, and a parallel sweep must
 * give the serial results bit for bit.  Looked up at run time, so that any
 * other BLAS works too (then nothing is done). */
typedef int (*blas_get_threads_fn)(void);
typedef void (*blas_set_threads_fn)(int);

static int blas_threads_set(int n) {
  void *self = dlopen(NULL, RTLD_LAZY);
  if (!self) return 0;
  blas_get_threads_fn get = (blas_get_threads_fn)(uintptr_t)dlsym(self, "openblas_get_num_threads");
  blas_set_threads_fn set = (blas_set_threads_fn)(uintptr_t)dlsym(self, "openblas_set_num_threads");
  int old = 0;
  if (get && set) {
    old = get();
    set(n);
  }
  dlclose(self);
  return old;
}

void whirl_response_malloc_tune(void) {
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

enum { MAT_K = 0, MAT_M, MAT_C, MAT_G, N_MAT };

static const whirl_csc *sys_matrix(const whirl_system *sys, int k) {
  switch (k) {
  case MAT_K: return &sys->K;
  case MAT_M: return &sys->M;
  case MAT_C: return &sys->C;
  default: return &sys->G;
  }
}

/* The factor multiplying matrix k in D(Ω) = K - Ω² M + iΩ C + iΩ² G. */
static double complex matrix_coef(int k, double w) {
  switch (k) {
  case MAT_K: return 1.0;
  case MAT_M: return -w * w;
  case MAT_C: return I * w;
  default: return I * w * w;
  }
}

typedef struct resp_plan {
  const whirl_system *sys;
  size_t m;                   /* solved DOFs */
  size_t *sel;                /* m: live index of each solved DOF (ascending) */
  long *pos;                  /* n: solved index of each live DOF, -1 outside */
  whirl_csc A;                /* pattern of D on the solved DOFs (A.val unused) */
  size_t nnz;                 /* entries of A */
  whirl_index *map[N_MAT];    /* per matrix entry: its position in A, -1 when outside */
  whirl_response_method method;
  void *symbolic;             /* UMFPACK symbolic analysis (sparse path) */
  double control[UMFPACK_CONTROL];
} resp_plan;

static void plan_free(resp_plan *p) {
  free(p->sel);
  free(p->pos);
  whirl_csc_free(&p->A);
  for (int k = 0; k < N_MAT; k++) free(p->map[k]);
  if (p->symbolic) umfpack_zl_free_symbolic(&p->symbolic);
  memset(p, 0, sizeof *p);
}

static size_t uf_find(size_t *parent, size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

/* Steps 1 and 2 of the plan for the live DOFs flagged in loaded[]. */
static whirl_status plan_pattern(resp_plan *p, const unsigned char *loaded) {
  const whirl_system *sys = p->sys;
  size_t n = sys->n;
  whirl_status s = WHIRL_ENOMEM;
  size_t *parent = malloc((n ? n : 1) * sizeof *parent);
  unsigned char *hot = calloc(n ? n : 1, 1);
  p->pos = malloc((n ? n : 1) * sizeof *p->pos);
  p->sel = malloc((n ? n : 1) * sizeof *p->sel);
  whirl_triplets t = {0};
  if (!parent || !hot || !p->pos || !p->sel) goto done;
  for (size_t i = 0; i < n; i++) parent[i] = i;
  size_t total = 0;
  for (int k = 0; k < N_MAT; k++) {
    const whirl_csc *a = sys_matrix(sys, k);
    total += whirl_csc_nnz(a);
    for (size_t j = 0; j < a->ncol; j++)
      for (whirl_index q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
        size_t r1 = uf_find(parent, (size_t)a->rowind[q]), r2 = uf_find(parent, j);
        if (r1 != r2) parent[r1 < r2 ? r2 : r1] = r1 < r2 ? r1 : r2;
      }
  }
  for (size_t i = 0; i < n; i++)
    if (loaded[i]) hot[uf_find(parent, i)] = 1;
  p->m = 0;
  for (size_t i = 0; i < n; i++) {
    p->pos[i] = hot[uf_find(parent, i)] ? (long)p->m : -1;
    if (p->pos[i] >= 0) p->sel[p->m++] = i;
  }
  if ((s = whirl_triplets_init(&t, p->m, p->m, total))) goto done;
  for (int k = 0; k < N_MAT; k++) {
    const whirl_csc *a = sys_matrix(sys, k);
    for (size_t j = 0; j < a->ncol; j++) {
      if (p->pos[j] < 0) continue;
      for (whirl_index q = a->colptr[j]; q < a->colptr[j + 1]; q++)
        if ((s = whirl_triplets_add(&t, (size_t)p->pos[a->rowind[q]], (size_t)p->pos[j], 1.0))) goto done;
    }
  }
  if ((s = whirl_csc_from_triplets(&t, &p->A))) goto done;
  p->nnz = whirl_csc_nnz(&p->A);
  /* position of every matrix entry in A: binary search in A's column */
  s = WHIRL_ENOMEM;
  for (int k = 0; k < N_MAT; k++) {
    const whirl_csc *a = sys_matrix(sys, k);
    size_t nz = whirl_csc_nnz(a);
    if (!(p->map[k] = malloc((nz ? nz : 1) * sizeof *p->map[k]))) goto done;
    for (size_t j = 0; j < a->ncol; j++)
      for (whirl_index q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
        p->map[k][q] = -1;
        if (p->pos[j] < 0) continue;
        whirl_index lo = p->A.colptr[p->pos[j]], hi = p->A.colptr[p->pos[j] + 1] - 1;
        whirl_index row = (whirl_index)p->pos[a->rowind[q]];
        while (lo <= hi) {
          whirl_index mid = lo + (hi - lo) / 2;
          if (p->A.rowind[mid] < row) lo = mid + 1;
          else if (p->A.rowind[mid] > row) hi = mid - 1;
          else {
            p->map[k][q] = mid;
            break;
          }
        }
      }
  }
  s = WHIRL_OK;
done:
  whirl_triplets_free(&t);
  free(parent);
  free(hot);
  return s;
}

/* D(Ω) on A's pattern.  kc (may be NULL: the system's values) holds the
 * values of K then C at this speed (speed-dependent bearings, system.h). */
static void plan_values(const resp_plan *p, double w, double complex *val, const double *kc) {
  memset(val, 0, p->nnz * sizeof *val);
  for (int k = 0; k < N_MAT; k++) {
    const whirl_csc *a = sys_matrix(p->sys, k);
    double complex c = matrix_coef(k, w);
    size_t nz = whirl_csc_nnz(a);
    const double *av = a->val;
    if (kc && k == MAT_K) av = kc;
    if (kc && k == MAT_C) av = kc + whirl_csc_nnz(&p->sys->K);
    for (size_t q = 0; q < nz; q++)
      if (p->map[k][q] >= 0) val[p->map[k][q]] += c * av[q];
  }
}

static whirl_status plan_init(resp_plan *p, const whirl_system *sys, const unsigned char *loaded,
                              whirl_response_method method, double w_symbolic, whirl_error *err) {
  memset(p, 0, sizeof *p);
  p->sys = sys;
  whirl_status s = plan_pattern(p, loaded);
  if (s) {
    plan_free(p);
    return whirl_error_set(err, s, NULL, 0, 0, "out of memory planning the response solve");
  }
  if (method == WHIRL_RESPONSE_AUTO)
    method = p->m <= WHIRL_RESPONSE_DENSE_MAX ? WHIRL_RESPONSE_DENSE : WHIRL_RESPONSE_SPARSE;
  p->method = method;
  if (method == WHIRL_RESPONSE_DENSE || p->m == 0) return WHIRL_OK;
  /* Symbolic analysis with the values at a representative speed (UMFPACK
   * uses them only to choose its ordering strategy; the pattern is fixed). */
  double complex *val = malloc((p->nnz ? p->nnz : 1) * sizeof *val);
  if (!val) {
    plan_free(p);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory planning the response solve");
  }
  plan_values(p, w_symbolic, val, NULL);
  umfpack_zl_defaults(p->control);
  p->control[UMFPACK_IRSTEP] = 0; /* refinement is done in plan_solve when needed */
  double info[UMFPACK_INFO];
  SuiteSparse_long st = umfpack_zl_symbolic((SuiteSparse_long)p->m, (SuiteSparse_long)p->m, p->A.colptr,
                                            p->A.rowind, (const double *)val, NULL, &p->symbolic,
                                            p->control, info);
  free(val);
  if (st != UMFPACK_OK) {
    plan_free(p);
    return whirl_error_set(err, st == UMFPACK_ERROR_out_of_memory ? WHIRL_ENOMEM : WHIRL_EINTERNAL, NULL, 0,
                           0, "umfpack_zl_symbolic failed (status %ld)", (long)st);
  }
  return WHIRL_OK;
}

/* Per-thread workspace. */
typedef struct resp_work {
  double complex *val;   /* nnz: D(Ω) */
  double complex *f;     /* m: load on the solved DOFs */
  double complex *q;     /* m: solution */
  double complex *dq;    /* m: D q, for the residual */
  double *dqabs;         /* m: |D| |q| */
  double complex *dx;    /* m: refinement correction */
  double complex *dense; /* m x m (dense path) */
  lapack_int *ipiv;      /* m (dense path) */
  double *kc;            /* nnz(K) + nnz(C): K and C at the current speed when the bearings
                            depend on speed (whirl_system_speed_values), else NULL */
} resp_work;

static void work_free(resp_work *w) {
  free(w->val);
  free(w->f);
  free(w->q);
  free(w->dq);
  free(w->dqabs);
  free(w->dx);
  free(w->dense);
  free(w->ipiv);
  free(w->kc);
  memset(w, 0, sizeof *w);
}

static int work_init(resp_work *w, const resp_plan *p) {
  memset(w, 0, sizeof *w);
  size_t m = p->m ? p->m : 1;
  w->val = malloc((p->nnz ? p->nnz : 1) * sizeof *w->val);
  w->f = malloc(m * sizeof *w->f);
  w->q = malloc(m * sizeof *w->q);
  w->dq = malloc(m * sizeof *w->dq);
  w->dqabs = malloc(m * sizeof *w->dqabs);
  w->dx = malloc(m * sizeof *w->dx);
  int ok = w->val && w->f && w->q && w->dq && w->dqabs && w->dx;
  if (ok && whirl_system_speed_dependent(p->sys)) {
    size_t nk = whirl_csc_nnz(&p->sys->K), nc = whirl_csc_nnz(&p->sys->C);
    ok = (w->kc = malloc((nk + nc ? nk + nc : 1) * sizeof *w->kc)) != NULL;
    if (ok) {
      if (nk) memcpy(w->kc, p->sys->K.val, nk * sizeof *w->kc);
      if (nc) memcpy(w->kc + nk, p->sys->C.val, nc * sizeof *w->kc);
    }
  }
  if (ok && p->method == WHIRL_RESPONSE_DENSE) {
    w->dense = malloc(m * m * sizeof *w->dense);
    w->ipiv = malloc(m * sizeof *w->ipiv);
    ok = w->dense && w->ipiv;
  }
  if (!ok) work_free(w);
  return ok;
}

/* Outcome of one solve. */
typedef struct solve_info {
  whirl_status status; /* OK, ESINGULAR, ENOMEM or EINTERNAL */
  long code;           /* UMFPACK status or LAPACK info when not OK */
  double residual;     /* backward error ||D q - f|| / || |D| |q| + |f| || (inf norms) */
  double rcond;        /* min |u_ii| / max |u_ii| */
} solve_info;

/* Backward error ||D q - f||_inf / || |D| |q| + |f| ||_inf (Rigal & Gaches
 * 1967, with infinity norms) of w->q, one pass over A; the residual
 * f - D q is left in w->dq. */
static double backward_error(const resp_plan *p, resp_work *w) {
  size_t m = p->m;
  double scale = 0.0, rnorm = 0.0;
  memset(w->dq, 0, m * sizeof *w->dq);
  memset(w->dqabs, 0, m * sizeof *w->dqabs);
  for (size_t j = 0; j < m; j++)
    for (whirl_index q = p->A.colptr[j]; q < p->A.colptr[j + 1]; q++) {
      w->dq[p->A.rowind[q]] += w->val[q] * w->q[j];
      w->dqabs[p->A.rowind[q]] += cabs(w->val[q]) * cabs(w->q[j]);
    }
  for (size_t i = 0; i < m; i++) {
    w->dq[i] = w->f[i] - w->dq[i];
    scale = fmax(scale, w->dqabs[i] + cabs(w->f[i]));
    rnorm = fmax(rnorm, cabs(w->dq[i]));
  }
  return scale > 0.0 ? rnorm / scale : 0.0;
}

static whirl_status umfpack_status(SuiteSparse_long st) {
  return st == UMFPACK_WARNING_singular_matrix ? WHIRL_ESINGULAR
         : st == UMFPACK_ERROR_out_of_memory   ? WHIRL_ENOMEM
                                               : WHIRL_EINTERNAL;
}

/* Solve D(w) q = f for w->f (already filled) into w->q. */
static solve_info plan_solve(const resp_plan *p, resp_work *w, double speed) {
  solve_info si = {WHIRL_OK, 0, 0.0, 1.0};
  size_t m = p->m;
  if (m == 0) return si;
  if (w->kc) /* bearing coefficients at this speed, per thread */
    whirl_system_speed_values(p->sys, speed, w->kc, w->kc + whirl_csc_nnz(&p->sys->K));
  plan_values(p, speed, w->val, w->kc);
  if (p->method == WHIRL_RESPONSE_DENSE) {
    memset(w->dense, 0, m * m * sizeof *w->dense);
    for (size_t j = 0; j < m; j++)
      for (whirl_index q = p->A.colptr[j]; q < p->A.colptr[j + 1]; q++)
        w->dense[(size_t)p->A.rowind[q] + m * j] = w->val[q];
    memcpy(w->q, w->f, m * sizeof *w->q);
    lapack_int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)m, 1, w->dense, (lapack_int)m, w->ipiv,
                                    w->q, (lapack_int)m);
    if (info != 0) {
      si.status = info > 0 ? WHIRL_ESINGULAR : WHIRL_EINTERNAL;
      si.code = info;
      return si;
    }
    double umin = INFINITY, umax = 0.0;
    for (size_t i = 0; i < m; i++) {
      double u = cabs(w->dense[i + m * i]);
      umin = fmin(umin, u);
      umax = fmax(umax, u);
    }
    si.rcond = umax > 0.0 ? umin / umax : 0.0;
    si.residual = backward_error(p, w);
  } else {
    double info[UMFPACK_INFO];
    void *numeric = NULL;
    SuiteSparse_long st = umfpack_zl_numeric(p->A.colptr, p->A.rowind, (const double *)w->val, NULL,
                                             p->symbolic, &numeric, p->control, info);
    if (st != UMFPACK_OK) {
      si.status = umfpack_status(st);
      si.code = (long)st;
      if (numeric) umfpack_zl_free_numeric(&numeric);
      return si;
    }
    si.rcond = info[UMFPACK_RCOND];
    /* Solve without UMFPACK's own refinement (IRSTEP = 0 in the plan: it
     * cost 18 % of the sweep and is rarely needed with threshold pivoting);
     * refine here only when the backward error says so. */
    st = umfpack_zl_solve(UMFPACK_A, p->A.colptr, p->A.rowind, (const double *)w->val, NULL, (double *)w->q,
                          NULL, (const double *)w->f, NULL, numeric, p->control, info);
    si.residual = st == UMFPACK_OK ? backward_error(p, w) : 0.0;
    for (int step = 0; st == UMFPACK_OK && step < WHIRL_RESPONSE_REFINE_STEPS &&
                       si.residual > WHIRL_RESPONSE_BACKWARD_TOL;
         step++) {
      st = umfpack_zl_solve(UMFPACK_A, p->A.colptr, p->A.rowind, (const double *)w->val, NULL,
                            (double *)w->dx, NULL, (const double *)w->dq, NULL, numeric, p->control, info);
      for (size_t i = 0; st == UMFPACK_OK && i < m; i++) w->q[i] += w->dx[i];
      if (st == UMFPACK_OK) si.residual = backward_error(p, w);
    }
    umfpack_zl_free_numeric(&numeric);
    if (st != UMFPACK_OK) {
      si.status = umfpack_status(st);
      si.code = (long)st;
      return si;
    }
  }
  if (!isfinite(si.residual)) si.status = WHIRL_ESINGULAR;
  return si;
}

/* ---- unbalance load ------------------------------------------------------ */

static whirl_status check_lateral_node(const whirl_system *sys, size_t node, const char *what, whirl_error *err) {
  if (node >= sys->n_nodes)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "%s node index %zu out of range (%zu nodes)", what, node,
                           sys->n_nodes);
  size_t live[2];
  double c[2];
  /* a slave node of a rigid link counts: its x, y follow the master's */
  if (!whirl_system_dof_terms(sys, WHIRL_DOF_PER_NODE * node + WHIRL_DOF_X, live, c) ||
      !whirl_system_dof_terms(sys, WHIRL_DOF_PER_NODE * node + WHIRL_DOF_Y, live, c)) {
    long label = sys->node_label[node];
    if (label == WHIRL_NODE_GENERATED)
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "%s at mesh node %zu: it has no lateral (x, y) DOFs",
                             what, node);
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "%s at node %ld: nothing at that node carries lateral (x, y) motion", what, label);
  }
  return WHIRL_OK;
}

whirl_status whirl_unbalance_load(const whirl_system *sys, const whirl_unbalance *ub, size_t n_ub, double speed,
                                  double complex *f, whirl_error *err) {
  if (!sys || !f || (n_ub && !ub)) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no system or load");
  for (size_t i = 0; i < sys->n; i++) f[i] = 0.0;
  for (size_t u = 0; u < n_ub; u++) {
    whirl_status s = check_lateral_node(sys, ub[u].node, "unbalance", err);
    if (s) return s;
    /* F_x = me Ω² e^{iφ}, F_y = -i F_x: the force rotating with the spin */
    double complex fx = ub[u].me * speed * speed * cexp(I * ub[u].phase);
    /* at a slave node of a rigid link the force acts on the master (Tᵀ f):
     * F_x also gives the moment d F_x on θy, F_y gives -d F_y on θx */
    size_t live[2];
    double c[2];
    size_t nx = whirl_system_dof_terms(sys, WHIRL_DOF_PER_NODE * ub[u].node + WHIRL_DOF_X, live, c);
    for (size_t t = 0; t < nx; t++) f[live[t]] += c[t] * fx;
    size_t ny = whirl_system_dof_terms(sys, WHIRL_DOF_PER_NODE * ub[u].node + WHIRL_DOF_Y, live, c);
    for (size_t t = 0; t < ny; t++) f[live[t]] += c[t] * (-I * fx);
  }
  return WHIRL_OK;
}

/* ---- sweep --------------------------------------------------------------- */

void whirl_response_free(whirl_response *r) {
  if (!r) return;
  free(r->speeds);
  free(r->probe);
  free(r->x);
  free(r->y);
  free(r);
}

static whirl_status solve_error(whirl_error *err, const solve_info *si, double speed) {
  if (si->status == WHIRL_ESINGULAR)
    return whirl_error_set(err, WHIRL_ESINGULAR, NULL, 0, 0,
                           "dynamic stiffness singular at %.6g rad/s (%.6g rpm): an undamped resonance or an "
                           "unsupported rigid motion; add damping or avoid this speed",
                           speed, speed / WHIRL_RPM_TO_RAD_S);
  if (si->status == WHIRL_ENOMEM)
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory in the response solve at %.6g rad/s",
                           speed);
  return whirl_error_set(err, si->status, NULL, 0, 0, "linear solve failed at %.6g rad/s (status %ld)", speed,
                         si->code);
}

/* Options that do not depend on the speeds. */
static whirl_status check_opts(const whirl_system *sys, const whirl_response_opts *o, whirl_error *err) {
  if (!sys || !o) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no system or options");
  if (o->n_unbalances == 0 || !o->unbalances)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no unbalance: the model has nothing to excite it");
  if (o->n_probes && !o->probes) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no probe nodes");
  whirl_status s;
  for (size_t p = 0; p < o->n_probes; p++)
    if ((s = check_lateral_node(sys, o->probes[p], "probe", err))) return s;
  for (size_t u = 0; u < o->n_unbalances; u++) {
    if ((s = check_lateral_node(sys, o->unbalances[u].node, "unbalance", err))) return s;
    if (!isfinite(o->unbalances[u].me) || !isfinite(o->unbalances[u].phase))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "unbalance %zu: me and phase must be finite", u + 1);
  }
  return WHIRL_OK;
}

static whirl_status check_speeds(const double *w, size_t n, double *wmax, whirl_error *err) {
  if (n == 0 || !w) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no speeds");
  *wmax = 0.0;
  for (size_t k = 0; k < n; k++) {
    if (!isfinite(w[k]) || w[k] < 0.0)
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "speed %zu (%g rad/s) must be finite and >= 0", k + 1,
                             w[k]);
    *wmax = fmax(*wmax, w[k]);
  }
  return WHIRL_OK;
}

/* The plan for the unbalance DOFs of o. */
static whirl_status unbalance_plan(const whirl_system *sys, const whirl_response_opts *o, double w_symbolic,
                                   resp_plan *plan, whirl_error *err) {
  unsigned char *loaded = calloc(sys->n ? sys->n : 1, 1);
  if (!loaded) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory in the unbalance response");
  for (size_t u = 0; u < o->n_unbalances; u++)
    for (int d = WHIRL_DOF_X; d <= WHIRL_DOF_Y; d++) {
      size_t live[2];
      double c[2];
      size_t nt = whirl_system_dof_terms(sys, WHIRL_DOF_PER_NODE * o->unbalances[u].node + (size_t)d, live, c);
      for (size_t t = 0; t < nt; t++) loaded[live[t]] = 1;
    }
  whirl_status s = plan_init(plan, sys, loaded, o->method, w_symbolic, err);
  free(loaded);
  return s;
}

static whirl_response *response_alloc(const double *speeds, size_t ns, const size_t *probes, size_t np) {
  whirl_response *r = calloc(1, sizeof *r);
  if (!r) return NULL;
  r->n_speeds = ns;
  r->n_probes = np;
  r->speeds = malloc((ns ? ns : 1) * sizeof *r->speeds);
  r->probe = malloc((np ? np : 1) * sizeof *r->probe);
  size_t nxy = np * ns > 0 ? np * ns : 1;
  r->x = calloc(nxy, sizeof *r->x);
  r->y = calloc(nxy, sizeof *r->y);
  if (!r->speeds || !r->probe || !r->x || !r->y) {
    whirl_response_free(r);
    return NULL;
  }
  if (ns) memcpy(r->speeds, speeds, ns * sizeof *r->speeds);
  if (np) memcpy(r->probe, probes, np * sizeof *r->probe);
  return r;
}

/* The sweep over r->speeds with plan p (OpenMP over speeds), filling r->x,
 * r->y and r->stats.  Errors are those of the lowest failing speed. */
static whirl_status sweep(const resp_plan *plan, const whirl_response_opts *o, whirl_response *r, whirl_error *err) {
  const whirl_system *sys = plan->sys;
  double t0 = omp_get_wtime();
  size_t n = sys->n, ns = r->n_speeds, np = r->n_probes;
  solve_info *info = calloc(ns ? ns : 1, sizeof *info);
  /* probe x, y as up to two terms each in the solved numbering (two for a
   * slave node of a rigid link: x_s = x_m + d θy_m); -1: stays 0 */
  long *pdof = malloc((np > 0 ? 4 * np : 1) * sizeof *pdof);
  double *pcoef = calloc(np > 0 ? 4 * np : 1, sizeof *pcoef);
  if (!info || !pdof || !pcoef) {
    free(pcoef);
    free(info);
    free(pdof);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory in the unbalance response");
  }
  for (size_t p = 0; p < np; p++) {
    for (int d = 0; d < 2; d++) {
      size_t live[2];
      double c[2];
      size_t nt = whirl_system_dof_terms(sys, WHIRL_DOF_PER_NODE * r->probe[p] + (size_t)d, live, c);
      for (size_t t = 0; t < 2; t++) {
        pdof[4 * p + 2 * (size_t)d + t] = t < nt ? plan->pos[live[t]] : -1;
        pcoef[4 * p + 2 * (size_t)d + t] = t < nt ? c[t] : 0.0;
      }
    }
  }
  int nt = o->n_threads > 0 ? o->n_threads : omp_get_max_threads();
  if ((size_t)nt > ns) nt = (int)ns;
  if (nt < 1) nt = 1;
  size_t done = 0;
  int alloc_fail = 0, blas_threads = blas_threads_set(1);
#pragma omp parallel num_threads(nt)
  {
    resp_work w;
    double complex *fl = malloc((n ? n : 1) * sizeof *fl);
    int ok = work_init(&w, plan) && fl;
    if (!ok) {
#pragma omp atomic write
      alloc_fail = 1;
    }
#pragma omp for schedule(dynamic, 1)
    for (size_t k = 0; k < ns; k++) {
      if (!ok) continue;
      double sp = r->speeds[k];
      if (sp > 0.0) {
        whirl_unbalance_load(sys, o->unbalances, o->n_unbalances, sp, fl, NULL);
        for (size_t i = 0; i < plan->m; i++) w.f[i] = fl[plan->sel[i]];
        info[k] = plan_solve(plan, &w, sp);
        if (info[k].status == WHIRL_OK)
          for (size_t p = 0; p < np; p++) {
            double complex xy[2] = {0.0, 0.0};
            for (size_t e = 0; e < 4; e++)
              if (pdof[4 * p + e] >= 0) xy[e / 2] += pcoef[4 * p + e] * w.q[pdof[4 * p + e]];
            r->x[p * ns + k] = xy[0];
            r->y[p * ns + k] = xy[1];
          }
      } else {
        info[k] = (solve_info){WHIRL_OK, 0, 0.0, NAN}; /* Ω = 0: no force, Q = 0 without a solve */
      }
      size_t d;
#pragma omp atomic capture
      d = ++done;
      if (o->progress && omp_get_thread_num() == 0) o->progress(d, ns, o->progress_ctx);
    }
    work_free(&w);
    free(fl);
  }
  free(pdof);
  free(pcoef);
  if (blas_threads > 0) blas_threads_set(blas_threads);
  whirl_status s = WHIRL_OK;
  if (alloc_fail) s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory in the unbalance response");
  r->stats = (whirl_response_stats){.n_dof = n, .n_solved = plan->m, .nnz = plan->nnz, .method = plan->method,
                                    .n_threads = nt, .min_rcond = 1.0};
  for (size_t k = 0; k < ns && !s; k++) {
    if (info[k].status) s = solve_error(err, &info[k], r->speeds[k]);
    else if (r->speeds[k] > 0.0) {
      r->stats.n_factor++;
      r->stats.max_residual = fmax(r->stats.max_residual, info[k].residual);
      r->stats.min_rcond = fmin(r->stats.min_rcond, info[k].rcond);
    }
  }
  free(info);
  r->stats.seconds = omp_get_wtime() - t0;
  return s;
}

whirl_status whirl_response_solve(const whirl_system *sys, const whirl_response_opts *o, whirl_response **out,
                                  whirl_error *err) {
  whirl_error_clear(err);
  if (!out) return WHIRL_EINVAL;
  *out = NULL;
  double wmax = 0.0;
  whirl_status s = check_opts(sys, o, err);
  if (!s) s = check_speeds(o->speeds, o->n_speeds, &wmax, err);
  if (s) return s;
  whirl_response *r = response_alloc(o->speeds, o->n_speeds, o->probes, o->n_probes);
  if (!r) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory in the unbalance response");
  resp_plan plan;
  if ((s = unbalance_plan(sys, o, 0.5 * wmax, &plan, err))) {
    whirl_response_free(r);
    return s;
  }
  s = sweep(&plan, o, r, err);
  plan_free(&plan);
  if (s) {
    whirl_response_free(r);
    return s;
  }
  *out = r;
  return WHIRL_OK;
}

/* ---- peak refinement ------------------------------------------------------ */

/* Merge the speeds of b (ascending) into a (ascending), all probes; a speed
 * already in a is skipped.  a's arrays are replaced. */
static whirl_status response_merge(whirl_response *a, const whirl_response *b) {
  size_t na = a->n_speeds, nb = b->n_speeds, np = a->n_probes, n = 0;
  whirl_response *m = response_alloc(NULL, 0, a->probe, np);
  if (!m) return WHIRL_ENOMEM;
  free(m->speeds);
  free(m->x);
  free(m->y);
  m->speeds = malloc((na + nb) * sizeof *m->speeds);
  m->x = malloc((na + nb) * (np ? np : 1) * sizeof *m->x);
  m->y = malloc((na + nb) * (np ? np : 1) * sizeof *m->y);
  if (!m->speeds || !m->x || !m->y) {
    whirl_response_free(m);
    return WHIRL_ENOMEM;
  }
  /* first pass: the merged speeds and where each comes from (+i: a, -i-1: b) */
  long *src = malloc((na + nb) * sizeof *src);
  if (!src) {
    whirl_response_free(m);
    return WHIRL_ENOMEM;
  }
  for (size_t i = 0, j = 0; i < na || j < nb;) {
    if (j >= nb || (i < na && a->speeds[i] <= b->speeds[j])) {
      if (j < nb && a->speeds[i] == b->speeds[j]) j++;
      m->speeds[n] = a->speeds[i];
      src[n++] = (long)i++;
    } else {
      m->speeds[n] = b->speeds[j];
      src[n++] = -(long)j++ - 1;
    }
  }
  m->n_speeds = n;
  for (size_t p = 0; p < np; p++)
    for (size_t k = 0; k < n; k++) {
      const whirl_response *from = src[k] >= 0 ? a : b;
      size_t i = src[k] >= 0 ? (size_t)src[k] : (size_t)(-src[k] - 1);
      m->x[p * n + k] = from->x[p * from->n_speeds + i];
      m->y[p * n + k] = from->y[p * from->n_speeds + i];
    }
  free(src);
  free(a->speeds);
  free(a->x);
  free(a->y);
  a->speeds = m->speeds;
  a->x = m->x;
  a->y = m->y;
  a->n_speeds = n;
  m->speeds = NULL;
  m->x = m->y = NULL;
  whirl_response_free(m);
  return WHIRL_OK;
}

/* Local sweep of the nw <= WHIRL_PEAK_REFINE_POINTS ascending speeds w (all
 * probes of r), merged into r; the highest peak of probe p's major semi-axis
 * on the local grid in *best (found = 0 if none). */
static whirl_status local_sweep(const resp_plan *plan, const whirl_response_opts *o, whirl_response *r, size_t p,
                                const double *w, size_t nw, whirl_peak *best, int *found, whirl_response_stats *st,
                                whirl_error *err) {
  double amp[WHIRL_PEAK_REFINE_POINTS];
  whirl_response *loc = response_alloc(w, nw, r->probe, r->n_probes);
  if (!loc) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory refining a peak");
  whirl_response_opts lo = *o;
  lo.progress = NULL;
  whirl_status s = sweep(plan, &lo, loc, err);
  st->n_factor += loc->stats.n_factor;
  st->max_residual = fmax(st->max_residual, loc->stats.max_residual);
  st->min_rcond = fmin(st->min_rcond, loc->stats.min_rcond);
  st->seconds += loc->stats.seconds;
  whirl_peak *pk = NULL;
  size_t npk = 0;
  *found = 0;
  if (!s) {
    for (size_t i = 0; i < nw; i++) {
      whirl_orbit orb;
      whirl_orbit_from_xy(loc->x[p * nw + i], loc->y[p * nw + i], &orb);
      amp[i] = orb.major;
    }
    s = whirl_find_peaks(w, amp, nw, NULL, &pk, &npk, err);
  }
  for (size_t i = 0; i < npk; i++)
    if (!*found || pk[i].amp > best->amp) {
      *best = pk[i];
      *found = 1;
    }
  free(pk);
  if (!s && response_merge(r, loc)) s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory refining a peak");
  whirl_response_free(loc);
  return s;
}

/* The peak of probe p's major semi-axis on r nearest to `speed` (found = 0
 * if r has no peak within 2 % of it). */
static whirl_status probe_peak_near(const whirl_response *r, size_t p, double speed, whirl_peak *out, int *found,
                                    whirl_error *err) {
  size_t ns = r->n_speeds;
  double *amp = malloc((ns ? ns : 1) * sizeof *amp);
  if (!amp) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory refining the peaks");
  for (size_t k = 0; k < ns; k++) {
    whirl_orbit orb;
    whirl_orbit_from_xy(r->x[p * ns + k], r->y[p * ns + k], &orb);
    amp[k] = orb.major;
  }
  whirl_peak *pk = NULL;
  size_t npk = 0;
  whirl_status s = whirl_find_peaks(r->speeds, amp, ns, NULL, &pk, &npk, err);
  *found = 0;
  for (size_t i = 0; !s && i < npk; i++)
    if (fabs(pk[i].speed - speed) <= 0.02 * speed && (!*found || fabs(pk[i].speed - speed) < fabs(out->speed - speed))) {
      *out = pk[i];
      *found = 1;
    }
  free(pk);
  free(amp);
  return s;
}

whirl_status whirl_response_refine(const whirl_system *sys, const whirl_response_opts *o, whirl_response *r,
                                   const whirl_operating_range *op, whirl_response_peaks *peaks, whirl_error *err) {
  whirl_error_clear(err);
  if (!r || !peaks) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no response or peaks");
  whirl_status s = check_opts(sys, o, err);
  if (s || r->n_speeds < 3) return s;
  for (size_t k = 1; k < r->n_speeds; k++)
    if (!(r->speeds[k] > r->speeds[k - 1]))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "refinement needs strictly ascending speeds");
  const double lo_lim = r->speeds[0], hi_lim = r->speeds[r->n_speeds - 1];
  const size_t n_before = r->n_speeds;
  double *before = malloc(n_before * sizeof *before);
  if (!before) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory refining the peaks");
  memcpy(before, r->speeds, n_before * sizeof *before);
  resp_plan plan;
  if ((s = unbalance_plan(sys, o, 0.5 * hi_lim, &plan, err))) {
    free(before);
    return s;
  }
  whirl_response_stats stats = r->stats;
  for (size_t j = 0; j < peaks->n && !s; j++) {
    const whirl_peak *pk = &peaks->peak[j];
    if (pk->band_samples >= WHIRL_PEAK_MIN_BAND_SAMPLES && !isnan(pk->af)) continue;
    if (r->n_speeds > n_before) { /* resolved already by the speeds inserted for another probe? */
      whirl_peak now = {0};
      int found = 0;
      if ((s = probe_peak_near(r, peaks->probe[j], pk->speed, &now, &found, err))) break;
      if (found && now.band_samples >= WHIRL_PEAK_REFINE_BAND && !isnan(now.af)) continue;
    }
    /* first window: the neighbouring samples of the coarse sweep (the
     * indexes still refer to it: refinement only inserts near peaks, and the
     * neighbours' speeds are looked up by value) */
    double center = pk->speed, half = 0.0;
    for (size_t k = 1; k + 1 < r->n_speeds; k++)
      if (r->speeds[k] >= center) {
        half = 0.5 * (r->speeds[k + 1] - r->speeds[k - 1]);
        break;
      }
    if (!(half > 0.0)) half = 1e-3 * (hi_lim - lo_lim);
    if (!isnan(pk->af)) half = fmax(half, pk->n2 - pk->n1);
    int have_band = 0; /* center and half describe the half-power band (not just a window) */
    for (int it = 0; it < WHIRL_PEAK_REFINE_ITER && !s; it++) {
      double w[WHIRL_PEAK_REFINE_POINTS];
      size_t nw = 0;
      for (int i = 0; i < WHIRL_PEAK_REFINE_POINTS; i++) {
        double t = -1.0 + 2.0 * i / (WHIRL_PEAK_REFINE_POINTS - 1), v;
        /* around a known band: uniform in the phase of a single-DOF
         * resonance, δ = (BW/2) tan θ with |θ| <= 80°, so the polar circle is
         * evenly sampled and half the points fall inside the band; before
         * that: uniform on the window */
        if (have_band) v = center + 0.5 * half * tan(t * WHIRL_PEAK_REFINE_THETA * WHIRL_PI / 180.0);
        else v = center + half * t;
        if (v >= lo_lim && v <= hi_lim && (nw == 0 || v > w[nw - 1])) w[nw++] = v;
      }
      if (nw < 3) break;
      whirl_peak lp = {0};
      int found = 0;
      s = local_sweep(&plan, o, r, peaks->probe[j], w, nw, &lp, &found, &stats, err);
      if (s) break;
      if (!found || isnan(lp.af)) { /* the maximum or a half-power point lies outside the window */
        if (found) center = lp.speed;
        half *= 2.0;
        have_band = 0;
        continue;
      }
      int done = have_band && lp.band_samples >= WHIRL_PEAK_REFINE_BAND;
      center = lp.speed;
      half = lp.n2 - lp.n1;
      have_band = 1;
      if (done) break;
    }
  }
  plan_free(&plan);
  r->stats = stats;
  r->stats.n_inserted += r->n_speeds - n_before;
  if (!s && r->n_speeds > n_before) {
    whirl_response_peaks_free(peaks);
    s = whirl_response_peaks_find(r, op, peaks, err);
  }
  /* refined: an inserted speed lies in the peak's half-power band or next to its maximum */
  for (size_t j = 0; !s && j < peaks->n; j++) {
    whirl_peak *pk = &peaks->peak[j];
    size_t lo = pk->index > 0 ? pk->index - 1 : 0, hi = pk->index + 1;
    for (size_t k = 0; k < r->n_speeds && !pk->refined; k++) {
      double w = r->speeds[k];
      int in_band = (w > pk->n1 && w < pk->n2) || (k >= lo && k <= hi);
      if (!in_band) continue;
      size_t a = 0, b = n_before; /* binary search in the original speeds */
      while (a < b) {
        size_t mid = a + (b - a) / 2;
        if (before[mid] < w) a = mid + 1;
        else b = mid;
      }
      pk->refined = !(a < n_before && before[a] == w);
    }
  }
  free(before);
  return s;
}

/* ---- one speed, whole vector --------------------------------------------- */

whirl_status whirl_response_harmonic(const whirl_system *sys, double speed, const double complex *f,
                                     whirl_response_method method, double complex *q_full,
                                     whirl_response_stats *stats, whirl_error *err) {
  whirl_error_clear(err);
  if (!sys || !f || !q_full) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no system, load or output");
  if (!isfinite(speed) || speed < 0.0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "speed %g rad/s must be finite and >= 0", speed);
  double t0 = omp_get_wtime();
  size_t n = sys->n;
  for (size_t i = 0; i < sys->n_full; i++) q_full[i] = 0.0;
  unsigned char *loaded = calloc(n ? n : 1, 1);
  if (!loaded) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory");
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(creal(f[i])) || !isfinite(cimag(f[i]))) {
      free(loaded);
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "load entry %zu is not finite", i);
    }
    loaded[i] = f[i] != 0.0;
  }
  resp_plan plan;
  whirl_status s = plan_init(&plan, sys, loaded, method, speed, err);
  free(loaded);
  if (s) return s;
  resp_work w;
  if (!work_init(&w, &plan)) {
    plan_free(&plan);
    return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory");
  }
  for (size_t i = 0; i < plan.m; i++) w.f[i] = f[plan.sel[i]];
  int blas_threads = blas_threads_set(1); /* the same arithmetic as in a sweep */
  solve_info si = plan_solve(&plan, &w, speed);
  if (blas_threads > 0) blas_threads_set(blas_threads);
  if (si.status) {
    s = solve_error(err, &si, speed);
  } else {
    for (size_t i = 0; i < plan.m; i++) q_full[sys->full_of_live[plan.sel[i]]] = w.q[i];
    /* slave nodes of rigid links move with their masters (real and imaginary parts) */
    whirl_system_fill_dependent(sys, (double *)(void *)q_full, 2);
    whirl_system_fill_dependent(sys, (double *)(void *)q_full + 1, 2);
  }
  if (stats) {
    *stats = (whirl_response_stats){.n_dof = n, .n_solved = plan.m, .nnz = plan.nnz, .method = plan.method,
                                    .n_threads = 1, .n_factor = plan.m > 0, .max_residual = si.residual,
                                    .min_rcond = si.rcond, .seconds = omp_get_wtime() - t0};
  }
  work_free(&w);
  plan_free(&plan);
  return s;
}

/* ---- orbits -------------------------------------------------------------- */

/* Angle in degrees wrapped into [0, 360). */
static double wrap360(double deg) {
  double v = fmod(deg, 360.0);
  if (v < 0.0) v += 360.0;
  return v >= 360.0 ? 0.0 : v;
}

void whirl_orbit_from_xy(double complex x, double complex y, whirl_orbit *o) {
  const double deg = 180.0 / WHIRL_PI;
  o->amp_x = cabs(x);
  o->amp_y = cabs(y);
  /* lag behind cos Ωt (x) and sin Ωt = cos(Ωt - 90°) (y); undefined without motion */
  o->phase_x = o->amp_x > 0.0 ? wrap360(-carg(x) * deg) : NAN;
  o->phase_y = o->amp_y > 0.0 ? wrap360(-90.0 - carg(y) * deg) : NAN;
  double complex rf = 0.5 * (x + I * y), rb = 0.5 * (x - I * y);
  o->r_forward = cabs(rf);
  o->r_backward = cabs(rb);
  o->major = o->r_forward + o->r_backward;
  o->minor = fabs(o->r_forward - o->r_backward);
  /* |z| is largest when the phasors align: direction (arg r_f - arg r_b) / 2, mod 180° */
  double a = 0.0;
  if (o->r_forward > 0.0 && o->r_backward > 0.0) a = 0.5 * (carg(rf) - carg(rb)) * deg;
  else if (o->r_forward > 0.0) a = carg(rf) * deg; /* a circle: any direction; report that of t = 0 */
  else if (o->r_backward > 0.0) a = -carg(rb) * deg;
  a = fmod(a, 180.0);
  if (a <= -90.0) a += 180.0;
  if (a > 90.0) a -= 180.0;
  o->angle = a;
  if (o->major == 0.0 || o->minor <= WHIRL_ORBIT_LINE_REL * o->major) o->whirl = WHIRL_WHIRL_NONE;
  else o->whirl = o->r_forward > o->r_backward ? WHIRL_WHIRL_FORWARD : WHIRL_WHIRL_BACKWARD;
}
