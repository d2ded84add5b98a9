/* whirl: static deflection K q = f (include/whirl/static.h).
 *
 * 1. Connected components of the graph of K (union-find over the stored
 *    pattern, treated as undirected): a rotor's axial, torsional and two
 *    lateral planes usually fall apart into separate components, and an
 *    unloaded component (say the free axial motion of a rotor loaded only by
 *    lateral gravity) has the solution 0 and is left out of the solve.
 * 2. Each loaded component is checked for an unsupported rigid-body motion:
 *    the smallest singular value of K Q, Q an orthonormal basis of the six
 *    rigid motions (translations x, y, z; rotations about x, y, z through the
 *    component's mean z) restricted to the component, against the size of K.
 *    Its singular vector says which direction is free, for the message.
 * 3. All loaded components are solved together with UMFPACK; a pivot at
 *    rounding level of its column (a mechanism that is not a rigid-body
 *    motion, which step 2 cannot see) is reported as singular too. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <umfpack.h>

#include "solve/modal_impl.h"
#include "whirl/static.h"

_Static_assert(sizeof(SuiteSparse_long) == sizeof(whirl_index),
               "whirl_index must match SuiteSparse_long for the umfpack_dl_* interface");

/* A rigid motion counts as unsupported when ||K u|| <= WHIRL_STATIC_FREE_TOL
 * times the largest column norm of K in the component (unit u), and an LU
 * pivot as zero when it is below this fraction of its column.  Rounding in
 * either is a few DBL_EPSILON of that scale; a support softer than 1e-12 of
 * the shaft's own stiffness could only be resolved to a few digits anyway. */
#define WHIRL_STATIC_FREE_TOL 1e-12
#define NRIGID 6

/* Union-find with path halving. */
static size_t uf_find(size_t *parent, size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

typedef struct loaded_set {
  size_t m;        /* DOFs in loaded components */
  size_t nc;       /* loaded components */
  size_t *sel;     /* m: live index of each such DOF, grouped by component, ascending within */
  long *pos;       /* n: position in sel of each live DOF, -1 when its component is unloaded */
  size_t *cstart;  /* nc + 1: component c is sel[cstart[c] .. cstart[c + 1]) */
} loaded_set;

static void loaded_set_free(loaded_set *ls) {
  free(ls->sel);
  free(ls->pos);
  free(ls->cstart);
  memset(ls, 0, sizeof *ls);
}

static whirl_status find_loaded(const whirl_csc *K, const double *f, size_t n, loaded_set *ls) {
  memset(ls, 0, sizeof *ls);
  size_t *parent = malloc((n ? n : 1) * sizeof *parent);
  long *comp = malloc((n ? n : 1) * sizeof *comp);
  ls->pos = malloc((n ? n : 1) * sizeof *ls->pos);
  whirl_status s = WHIRL_ENOMEM;
  if (!parent || !comp || !ls->pos) goto done;
  for (size_t i = 0; i < n; i++) parent[i] = i;
  for (size_t j = 0; j < n; j++)
    for (whirl_index p = K->colptr[j]; p < K->colptr[j + 1]; p++) {
      size_t a = uf_find(parent, (size_t)K->rowind[p]), b = uf_find(parent, j);
      if (a != b) parent[a < b ? b : a] = a < b ? a : b;
    }
  /* comp[root] = index among loaded components, numbered in order of first load */
  for (size_t i = 0; i < n; i++) comp[i] = -1;
  for (size_t i = 0; i < n; i++) {
    size_t r = uf_find(parent, i);
    if (f[i] != 0.0 && comp[r] < 0) comp[r] = (long)ls->nc++;
  }
  ls->cstart = calloc(ls->nc + 1, sizeof *ls->cstart);
  if (!ls->cstart) goto done;
  for (size_t i = 0; i < n; i++) {
    long c = comp[uf_find(parent, i)];
    ls->pos[i] = c; /* component for now, position below */
    if (c >= 0) ls->cstart[c + 1]++;
  }
  for (size_t c = 0; c < ls->nc; c++) ls->cstart[c + 1] += ls->cstart[c];
  ls->m = ls->cstart[ls->nc];
  ls->sel = malloc((ls->m ? ls->m : 1) * sizeof *ls->sel);
  if (!ls->sel) goto done;
  memcpy(comp, ls->pos, n * sizeof *comp); /* reuse: component of each DOF */
  size_t *next = parent;                  /* reuse: fill pointer per component */
  for (size_t c = 0; c < ls->nc; c++) next[c] = ls->cstart[c];
  for (size_t i = 0; i < n; i++) {
    if (comp[i] < 0) continue;
    size_t p = next[comp[i]]++;
    ls->sel[p] = i;
    ls->pos[i] = (long)p;
  }
  s = WHIRL_OK;
done:
  free(parent);
  free(comp);
  if (s) loaded_set_free(ls);
  return s;
}

/* Orthonormal basis (modified Gram-Schmidt, two passes) of the rigid
 * motions of each component, in Q (m x NRIGID, column-major, ld m); nq[c]
 * columns are used for component c. */
static void rigid_basis(const whirl_system *sys, const loaded_set *ls, double *Q, int *nq,
                        double *zmin, double *zmax) {
  size_t m = ls->m;
  for (size_t c = 0; c < ls->nc; c++) {
    size_t a = ls->cstart[c], b = ls->cstart[c + 1];
    double zsum = 0.0;
    zmin[c] = INFINITY;
    zmax[c] = -INFINITY;
    for (size_t p = a; p < b; p++) {
      double z = sys->node_z[sys->full_of_live[ls->sel[p]] / WHIRL_DOF_PER_NODE];
      zsum += z;
      zmin[c] = fmin(zmin[c], z);
      zmax[c] = fmax(zmax[c], z);
    }
    double zref = zsum / (double)(b - a);
    int kept = 0;
    for (int k = 0; k < NRIGID; k++) {
      double *v = Q + m * (size_t)kept, norm0 = 0.0, norm = 0.0;
      for (size_t p = a; p < b; p++) {
        size_t full = sys->full_of_live[ls->sel[p]];
        double z = sys->node_z[full / WHIRL_DOF_PER_NODE];
        v[p] = whirl_rigid_motion_value(k, (int)(full % WHIRL_DOF_PER_NODE), z - zref);
        norm0 += v[p] * v[p];
      }
      if (norm0 == 0.0) continue;
      for (int pass = 0; pass < 2; pass++)
        for (int t = 0; t < kept; t++) {
          const double *qt = Q + m * (size_t)t;
          double dot = 0.0;
          for (size_t p = a; p < b; p++) dot += qt[p] * v[p];
          for (size_t p = a; p < b; p++) v[p] -= dot * qt[p];
        }
      for (size_t p = a; p < b; p++) norm += v[p] * v[p];
      if (norm <= 1e-20 * norm0) continue; /* dependent on the motions kept so far */
      norm = sqrt(norm);
      for (size_t p = a; p < b; p++) v[p] /= norm;
      kept++;
    }
    nq[c] = kept;
    /* clear unused columns of this component's rows */
    for (int t = kept; t < NRIGID; t++)
      for (size_t p = a; p < b; p++) Q[p + m * (size_t)t] = 0.0;
  }
}

/* Message for the free direction u (over component c's rows of sel). */
static whirl_status free_direction_error(const whirl_system *sys, const loaded_set *ls, size_t c,
                                         const double *u, double zmin, double zmax, whirl_error *err) {
  double e[WHIRL_DOF_PER_NODE] = {0}, amax[WHIRL_DOF_PER_NODE] = {0};
  for (size_t p = ls->cstart[c]; p < ls->cstart[c + 1]; p++) {
    int d = (int)(sys->full_of_live[ls->sel[p]] % WHIRL_DOF_PER_NODE);
    e[d] += u[p] * u[p];
    amax[d] = fmax(amax[d], fabs(u[p]));
  }
  double lat_x = e[WHIRL_DOF_X] + e[WHIRL_DOF_TY], lat_y = e[WHIRL_DOF_Y] + e[WHIRL_DOF_TX];
  double lat = lat_x + lat_y;
  const char *what, *fix;
  if (e[WHIRL_DOF_Z] >= lat && e[WHIRL_DOF_Z] >= e[WHIRL_DOF_TZ]) {
    what = "free in z";
    fix = "add an axial support (kzz)";
  } else if (e[WHIRL_DOF_TZ] >= lat) {
    what = "free to turn about z (torsion)";
    fix = "add a torsional support (ktor)";
  } else {
    int in_x = lat_x >= lat_y;
    double trans = amax[in_x ? WHIRL_DOF_X : WHIRL_DOF_Y];
    double tilt = amax[in_x ? WHIRL_DOF_TY : WHIRL_DOF_TX];
    double span = zmax - zmin;
    /* a rigid tilt has θ = const and lateral motion of order θ times the span */
    if (tilt > 0.0 && (span == 0.0 || tilt * span >= 1e-3 * trans)) {
      what = in_x ? "free to tilt in the x-z plane (θy)" : "free to tilt in the y-z plane (θx)";
      fix = "add a second bearing or a tilt stiffness (ktt)";
    } else {
      what = in_x ? "free to move in x" : "free to move in y";
      fix = in_x ? "add a bearing (kxx)" : "add a bearing (kyy)";
    }
  }
  return whirl_error_set(err, WHIRL_ESINGULAR, NULL, 0, 0,
                         "rotor is %s under load: %s (unsupported part at z = %.6g .. %.6g m)", what,
                         fix, zmin, zmax);
}

/* Step 2 of the file comment. */
static whirl_status check_rigid_motions(const whirl_system *sys, const loaded_set *ls, whirl_error *err) {
  size_t m = ls->m, nc = ls->nc;
  double *Q = malloc(m * NRIGID * sizeof *Q), *Y = calloc(m * NRIGID, sizeof *Y);
  double *u = malloc(m * sizeof *u), *kscale = calloc(nc, sizeof *kscale);
  double *zmin = malloc(nc * sizeof *zmin), *zmax = malloc(nc * sizeof *zmax);
  int *nq = malloc(nc * sizeof *nq);
  whirl_status s = WHIRL_ENOMEM;
  if (!Q || !Y || !u || !kscale || !zmin || !zmax || !nq) goto done;
  rigid_basis(sys, ls, Q, nq, zmin, zmax);

  /* Y = K Q over each component (K never couples two components). */
  const whirl_csc *K = &sys->K;
  size_t c = 0;
  for (size_t p = 0; p < m; p++) {
    while (p >= ls->cstart[c + 1]) c++;
    size_t j = ls->sel[p];
    double colnorm = 0.0;
    for (whirl_index e = K->colptr[j]; e < K->colptr[j + 1]; e++) {
      size_t pi = (size_t)ls->pos[K->rowind[e]];
      double kij = K->val[e];
      colnorm += kij * kij;
      for (int t = 0; t < nq[c]; t++) Y[pi + m * (size_t)t] += kij * Q[p + m * (size_t)t];
    }
    kscale[c] = fmax(kscale[c], sqrt(colnorm));
  }

  s = WHIRL_OK;
  for (c = 0; c < nc && !s; c++) {
    int k = nq[c];
    size_t a = ls->cstart[c], mc = ls->cstart[c + 1] - a;
    if (k == 0) continue;
    double sv[NRIGID], vt[NRIGID * NRIGID], superb[NRIGID];
    lapack_int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', (lapack_int)mc, k, Y + a,
                                     (lapack_int)m, sv, NULL, 1, vt, NRIGID, superb);
    if (info != 0) {
      s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "LAPACKE_dgesvd failed (info %d)", (int)info);
      break;
    }
    if (sv[k - 1] > WHIRL_STATIC_FREE_TOL * kscale[c]) continue;
    for (size_t p = a; p < a + mc; p++) {
      u[p] = 0.0;
      for (int t = 0; t < k; t++) u[p] += Q[p + m * (size_t)t] * vt[(k - 1) + NRIGID * t];
    }
    s = free_direction_error(sys, ls, c, u, zmin[c], zmax[c], err);
  }
done:
  if (s == WHIRL_ENOMEM) whirl_error_set(err, s, NULL, 0, 0, "out of memory in the static solve");
  free(Q);
  free(Y);
  free(u);
  free(kscale);
  free(zmin);
  free(zmax);
  free(nq);
  return s;
}

/* Name the DOF of pivot column j (position in sel) for messages. */
static whirl_status mechanism_error(const whirl_system *sys, const loaded_set *ls, size_t j, double ratio,
                                    whirl_error *err) {
  static const char *const dof_name[WHIRL_DOF_PER_NODE] = {"x", "y", "z", "θx", "θy", "θz"};
  size_t full = sys->full_of_live[ls->sel[j]], node = full / WHIRL_DOF_PER_NODE;
  return whirl_error_set(err, WHIRL_ESINGULAR, NULL, 0, 0,
                         "stiffness is singular for the loaded part of the rotor (pivot of %s at z = %.6g m "
                         "is %.2g of its column): a mechanism, such as two shafts joined by a bearing "
                         "without tilt stiffness (ktt)",
                         dof_name[full % WHIRL_DOF_PER_NODE], sys->node_z[node], ratio);
}

/* A pivot U_kk of P R A Q = L U that is at rounding level of the largest
 * entry of its column of R A means the matrix is singular to working
 * precision (Gaussian elimination on a singular matrix leaves such a pivot;
 * N. J. Higham, "Accuracy and Stability of Numerical Algorithms", 2002,
 * ch. 9).  UMFPACK only reports exactly zero pivots itself.  On return *col
 * is the column (position in sel) of the smallest ratio. */
static whirl_status pivot_check(const SuiteSparse_long *Ap, const SuiteSparse_long *Ai, const double *Ax,
                                size_t m, void *numeric, double *ratio, size_t *col) {
  SuiteSparse_long *Q = malloc(m * sizeof *Q), do_recip = 0;
  double *Dx = malloc(m * sizeof *Dx), *Rs = malloc(m * sizeof *Rs), *colmax = calloc(m, sizeof *colmax);
  whirl_status s = WHIRL_ENOMEM;
  if (!Q || !Dx || !Rs || !colmax) goto done;
  s = WHIRL_EINTERNAL;
  if (umfpack_dl_get_numeric(NULL, NULL, NULL, NULL, NULL, NULL, NULL, Q, Dx, &do_recip, Rs, numeric) !=
      UMFPACK_OK)
    goto done;
  for (size_t j = 0; j < m; j++)
    for (SuiteSparse_long p = Ap[j]; p < Ap[j + 1]; p++) {
      double v = fabs(Ax[p]) * (do_recip ? Rs[Ai[p]] : 1.0 / Rs[Ai[p]]);
      colmax[j] = fmax(colmax[j], v);
    }
  *ratio = INFINITY;
  *col = 0;
  for (size_t k = 0; k < m; k++) {
    size_t j = (size_t)Q[k];
    double r = colmax[j] > 0.0 ? fabs(Dx[k]) / colmax[j] : 0.0;
    if (r < *ratio) {
      *ratio = r;
      *col = j;
    }
  }
  s = WHIRL_OK;
done:
  free(Q);
  free(Dx);
  free(Rs);
  free(colmax);
  return s;
}

/* Step 3: solve the loaded DOFs together; x (m) receives the solution. */
static whirl_status solve_loaded(const whirl_system *sys, const loaded_set *ls, const double *f, double *x,
                                 whirl_error *err) {
  const whirl_csc *K = &sys->K;
  size_t m = ls->m, nnz = 0;
  for (size_t p = 0; p < m; p++) nnz += (size_t)(K->colptr[ls->sel[p] + 1] - K->colptr[ls->sel[p]]);
  SuiteSparse_long *Ap = malloc((m + 1) * sizeof *Ap), *Ai = malloc((nnz ? nnz : 1) * sizeof *Ai);
  double *Ax = malloc((nnz ? nnz : 1) * sizeof *Ax), *b = malloc(m * sizeof *b);
  void *symbolic = NULL, *numeric = NULL;
  whirl_status s = WHIRL_ENOMEM;
  if (!Ap || !Ai || !Ax || !b) goto done;
  /* pos is increasing within a component and a column's rows lie in its
   * component, so the rows stay sorted as UMFPACK requires */
  Ap[0] = 0;
  for (size_t p = 0, w = 0; p < m; p++) {
    size_t j = ls->sel[p];
    for (whirl_index e = K->colptr[j]; e < K->colptr[j + 1]; e++, w++) {
      Ai[w] = (SuiteSparse_long)ls->pos[K->rowind[e]];
      Ax[w] = K->val[e];
    }
    Ap[p + 1] = (SuiteSparse_long)w;
    b[p] = f[j];
  }
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  umfpack_dl_defaults(control);
  SuiteSparse_long st = umfpack_dl_symbolic((SuiteSparse_long)m, (SuiteSparse_long)m, Ap, Ai, Ax,
                                            &symbolic, control, info);
  if (st == UMFPACK_ERROR_out_of_memory) goto done;
  if (st != UMFPACK_OK) {
    s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "umfpack_dl_symbolic failed (status %ld)", (long)st);
    goto done;
  }
  st = umfpack_dl_numeric(Ap, Ai, Ax, symbolic, &numeric, control, info);
  if (st == UMFPACK_ERROR_out_of_memory) goto done;
  if (st != UMFPACK_OK && st != UMFPACK_WARNING_singular_matrix) {
    s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "umfpack_dl_numeric failed (status %ld)", (long)st);
    goto done;
  }
  double ratio;
  size_t col;
  if ((s = pivot_check(Ap, Ai, Ax, m, numeric, &ratio, &col))) {
    if (s == WHIRL_EINTERNAL) whirl_error_set(err, s, NULL, 0, 0, "umfpack_dl_get_numeric failed");
    goto done;
  }
  if (st == UMFPACK_WARNING_singular_matrix || ratio <= WHIRL_STATIC_FREE_TOL) {
    s = mechanism_error(sys, ls, col, ratio, err);
    goto done;
  }
  st = umfpack_dl_solve(UMFPACK_A, Ap, Ai, Ax, x, b, numeric, control, info);
  if (st != UMFPACK_OK) {
    s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "umfpack_dl_solve failed (status %ld)", (long)st);
    goto done;
  }
  s = WHIRL_OK;
done:
  if (s == WHIRL_ENOMEM) whirl_error_set(err, s, NULL, 0, 0, "out of memory in the static solve");
  umfpack_dl_free_symbolic(&symbolic);
  umfpack_dl_free_numeric(&numeric);
  free(Ap);
  free(Ai);
  free(Ax);
  free(b);
  return s;
}

whirl_status whirl_static_solve(const whirl_system *sys, const double *f, whirl_static_result **out,
                                whirl_error *err) {
  whirl_error_clear(err);
  if (!out) return WHIRL_EINVAL;
  *out = NULL;
  if (!sys) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "no system");
  if (!f) f = sys->f_static;
  size_t n = sys->n;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(f[i])) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "static load is not finite");

  whirl_static_result *r = calloc(1, sizeof *r);
  double *q = calloc(n ? n : 1, sizeof *q), *x = NULL, *res = NULL;
  loaded_set ls = {0};
  whirl_status s = WHIRL_ENOMEM;
  if (!r || !q) goto fail;
  r->n_full = sys->n_full;
  r->q = calloc(sys->n_full ? sys->n_full : 1, sizeof *r->q);
  if (!r->q) goto fail;
  if ((s = find_loaded(&sys->K, f, n, &ls))) goto fail;
  if (ls.m > 0) {
    if ((s = check_rigid_motions(sys, &ls, err))) goto fail;
    s = WHIRL_ENOMEM;
    if (!(x = malloc(ls.m * sizeof *x))) goto fail;
    if ((s = solve_loaded(sys, &ls, f, x, err))) goto fail;
    for (size_t p = 0; p < ls.m; p++) q[ls.sel[p]] = x[p];
  }
  s = WHIRL_ENOMEM;
  if (!(res = malloc((n ? n : 1) * sizeof *res))) goto fail;
  memcpy(res, f, n * sizeof *res);
  whirl_csc_gemv(&sys->K, 1.0, q, -1.0, res);
  double rr = 0.0, ff = 0.0;
  for (size_t i = 0; i < n; i++) {
    rr += res[i] * res[i];
    ff += f[i] * f[i];
  }
  r->residual = ff > 0.0 ? sqrt(rr / ff) : 0.0;
  whirl_system_expand(sys, q, r->q); /* slave nodes of rigid links move with their masters */
  free(q);
  free(x);
  free(res);
  loaded_set_free(&ls);
  *out = r;
  return WHIRL_OK;

fail:
  if (s == WHIRL_ENOMEM && err && err->code == WHIRL_OK)
    whirl_error_set(err, s, NULL, 0, 0, "out of memory in the static solve");
  free(q);
  free(x);
  free(res);
  loaded_set_free(&ls);
  whirl_static_result_free(r);
  return s;
}

void whirl_static_result_free(whirl_static_result *r) {
  if (!r) return;
  free(r->q);
  free(r);
}
