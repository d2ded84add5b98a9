/* whirl: the rigid-body null space of K from connectivity (for the modal
 * deflation, see modal_impl.h and modal_op.c).
 *
 * K never couples two connected components of its graph, so null(K) is the
 * direct sum of the components' null spaces.  For a rotor every one of them
 * is spanned by rigid-body motions of the component: translations x, y, z,
 * rotation θz about the axis, and the tilts about x and y, which with the
 * small-rotation kinematics of fe_impl.h are x = θy dz, y = -θx dz plus the
 * rotation itself.  The tilts are searched as combinations of separate
 * fields, "x = dz" and "θy = 1" (likewise y, θx), rather than with the
 * kinematic ratio built in, so that the search does not depend on the unit of
 * the rotation DOFs (a model in degrees, or the unit-rescaling test).  Per
 * component:
 *
 *   1. the candidate fields restricted to its DOFs (1 on each DOF type, dz on
 *      x and y; dz from the component's mean z), in scaled DOFs (ũ = S⁻¹ u),
 *      orthonormalised (dependent ones dropped: a plane component has only x
 *      and θy, say);
 *   2. N = null([K̃ Q; K̃ᵀ Q]) by the SVD, the singular values compared with
 *      WHIRL_MODAL_NULL_TOL times the component's largest column norm of K̃
 *      (both sides: the deflation needs left and right null vectors, and a
 *      cross-coupled bearing makes K unsymmetric only where it supports);
 *   3. a basis of Q N in the canonical order of the rigid motions (x, y, z,
 *      tilt θx, tilt θy, θz, each projected on Q N and orthogonalised
 *      against the ones kept, then any rest of N), so that a free rotor
 *      reports "x translation, y translation, ..., tilt" rather than
 *      arbitrary mixtures.
 * Finally the basis is made M̃-orthonormal in that order (Cholesky of
 * Rᵀ M̃ R), i.e. tilts about the centre of mass.  A rigid motion without mass
 * (Rᵀ M̃ R singular) would make the pencil singular; it is left to the
 * numerical path (n_rigid = 0).  Cost O(nnz(K) + n) per candidate.
 *
 * The static solve's free-direction check (src/solve/static.c) uses the same
 * rigid motions. */
#include "solve/modal_impl.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NCAND 8  /* candidate fields per component */
#define NRIGID 6 /* canonical rigid motions */

/* Union-find with path halving. */
static size_t uf_find(size_t *parent, size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

/* Candidate field k at a DOF of type d at axial distance dz [m] from the
 * component's mean z: 0..5 the constant 1 on DOF type k (x, y, z, θx, θy,
 * θz), 6 and 7 the linear fields dz on x and on y. */
static double candidate_value(int k, int d, double dz) {
  if (k < WHIRL_DOF_PER_NODE) return d == k;
  if (k == 6) return d == WHIRL_DOF_X ? dz : 0.0;
  return d == WHIRL_DOF_Y ? dz : 0.0;
}

double whirl_rigid_motion_value(int k, int d, double dz) {
  switch (k) {
  case 0: return d == WHIRL_DOF_X;
  case 1: return d == WHIRL_DOF_Y;
  case 2: return d == WHIRL_DOF_Z;
  case 3: return d == WHIRL_DOF_TX ? 1.0 : d == WHIRL_DOF_Y ? -dz : 0.0;
  case 4: return d == WHIRL_DOF_TY ? 1.0 : d == WHIRL_DOF_X ? dz : 0.0;
  default: return d == WHIRL_DOF_TZ;
  }
}

/* Gram-Schmidt (two passes) of v (length m) against the kc columns of Q
 * (leading dimension m); returns the remaining norm. */
static double orthogonalise(const double *Q, size_t m, size_t kc, double *v) {
  for (int pass = 0; pass < 2; pass++)
    for (size_t t = 0; t < kc; t++) {
      double dot = cblas_ddot((int)m, Q + t * m, 1, v, 1);
      cblas_daxpy((int)m, -dot, Q + t * m, 1, v, 1);
    }
  return cblas_dnrm2((int)m, v, 1);
}

/* Null space of component c (DOFs dof[0..m)), appended to R (n x *k). */
static whirl_status component_null(const whirl_modal_problem *p, const size_t *dof, size_t m,
                                   const long *pos, double *R, size_t *k) {
  const whirl_system *sys = p->sys;
  const whirl_csc *K = &p->K;
  size_t n = p->n;
  double Q[NCAND * 64], *Qh = NULL, *Y = NULL, *C = NULL;
  double *q = Q;
  whirl_status s = WHIRL_ENOMEM;
  if (m > 64) { /* the stack buffer covers a bare point mass or a short chain */
    Qh = malloc(NCAND * m * sizeof *Qh);
    if (!Qh) return s;
    q = Qh;
  }
  Y = calloc(2 * m * NCAND, sizeof *Y);
  C = malloc(NRIGID * m * sizeof *C);
  if (!Y || !C) goto done;

  /* 1. candidate fields (scaled DOFs), orthonormalised */
  double zsum = 0.0;
  for (size_t a = 0; a < m; a++) zsum += sys->node_z[sys->full_of_live[dof[a]] / WHIRL_DOF_PER_NODE];
  double zref = zsum / (double)m;
  size_t kc = 0;
  for (int cand = 0; cand < NCAND; cand++) {
    double *v = q + kc * m;
    for (size_t a = 0; a < m; a++) {
      size_t full = sys->full_of_live[dof[a]];
      double dz = sys->node_z[full / WHIRL_DOF_PER_NODE] - zref;
      v[a] = candidate_value(cand, (int)(full % WHIRL_DOF_PER_NODE), dz) / p->dof_scale[dof[a]];
    }
    double n0 = cblas_dnrm2((int)m, v, 1);
    if (n0 == 0.0) continue;
    double r = orthogonalise(q, m, kc, v);
    if (r <= 1e-10 * n0) continue; /* dependent on the candidates kept */
    cblas_dscal((int)m, 1.0 / r, v, 1);
    kc++;
  }
  /* the canonical rigid motions, for the ordering of step 3 */
  for (int mo = 0; mo < NRIGID; mo++)
    for (size_t a = 0; a < m; a++) {
      size_t full = sys->full_of_live[dof[a]];
      double dz = sys->node_z[full / WHIRL_DOF_PER_NODE] - zref;
      C[(size_t)mo * m + a] =
          whirl_rigid_motion_value(mo, (int)(full % WHIRL_DOF_PER_NODE), dz) / p->dof_scale[dof[a]];
    }
  if (kc == 0) {
    s = WHIRL_OK;
    goto done;
  }

  /* 2. [K̃ Q; K̃ᵀ Q] over the component (K̃ never leaves it) */
  double kscale = 0.0;
  for (size_t a = 0; a < m; a++) {
    size_t j = dof[a];
    double col = 0.0;
    for (whirl_index e = K->colptr[j]; e < K->colptr[j + 1]; e++) {
      size_t b = (size_t)pos[K->rowind[e]];
      double kij = K->val[e];
      col += kij * kij;
      for (size_t t = 0; t < kc; t++) {
        Y[t * 2 * m + b] += kij * q[t * m + a];         /* (K̃ Q)_b */
        Y[t * 2 * m + m + a] += kij * q[t * m + b];     /* (K̃ᵀ Q)_a */
      }
    }
    kscale = fmax(kscale, sqrt(col));
  }
  double sv[NCAND], vt[NCAND * NCAND], superb[NCAND];
  lapack_int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', (lapack_int)(2 * m), (lapack_int)kc,
                                   Y, (lapack_int)(2 * m), sv, NULL, 1, vt, NCAND, superb);
  if (info != 0) {
    s = WHIRL_EINTERNAL;
    goto done;
  }
  size_t first = 0; /* singular values descend: null ones are the tail */
  while (first < kc && sv[first] > WHIRL_MODAL_NULL_TOL * kscale) first++;
  size_t nn = kc - first;
  if (nn == 0) {
    s = WHIRL_OK;
    goto done;
  }
  /* N (m x nn) = Q (rows first.. of vt)ᵀ, orthonormal; stored in Y */
  double *N = Y;
  for (size_t j = 0; j < nn; j++)
    for (size_t a = 0; a < m; a++) {
      double acc = 0.0;
      for (size_t t = 0; t < kc; t++) acc += q[t * m + a] * vt[(first + j) + NCAND * t];
      N[j * m + a] = acc;
    }

  /* 3. canonical basis: the rigid motions projected on span N, in order,
   * then whatever of N they do not reach */
  double *B = N + nn * m, coef[NCAND];
  size_t kept = 0;
  for (size_t c = 0; c < NRIGID + nn && kept < nn; c++) {
    const double *src = c < NRIGID ? C + c * m : N + (c - NRIGID) * m;
    double *v = B + kept * m;
    for (size_t j = 0; j < nn; j++) coef[j] = cblas_ddot((int)m, N + j * m, 1, src, 1);
    memset(v, 0, m * sizeof *v);
    for (size_t j = 0; j < nn; j++) cblas_daxpy((int)m, coef[j], N + j * m, 1, v, 1);
    double n0 = cblas_dnrm2((int)m, v, 1), r = orthogonalise(B, m, kept, v);
    if (n0 == 0.0 || r <= 1e-6 * n0) continue;
    cblas_dscal((int)m, 1.0 / r, v, 1);
    kept++;
  }
  for (size_t j = 0; j < kept; j++) {
    double *col = R + (*k + j) * n;
    memset(col, 0, n * sizeof *col);
    for (size_t a = 0; a < m; a++) col[dof[a]] = B[j * m + a];
  }
  *k += kept;
  s = WHIRL_OK;
done:
  free(Qh);
  free(Y);
  free(C);
  return s;
}

whirl_status whirl_modal_rigid_find(whirl_modal_problem *p) {
  size_t n = p->n;
  const whirl_csc *K = &p->K;
  p->n_rigid = 0;
  p->n_null = 0;
  p->rigid = NULL;
  size_t *parent = malloc(n * sizeof *parent), *start = NULL, *dof = NULL;
  long *pos = malloc(n * sizeof *pos);
  double *R = NULL, *G = NULL, *MR = NULL;
  whirl_status s = WHIRL_ENOMEM;
  if (!parent || !pos) goto done;
  for (size_t i = 0; i < n; i++) parent[i] = i;
  for (size_t j = 0; j < n; j++)
    for (whirl_index e = K->colptr[j]; e < K->colptr[j + 1]; e++) {
      size_t a = uf_find(parent, (size_t)K->rowind[e]), b = uf_find(parent, j);
      if (a != b) parent[a < b ? b : a] = a < b ? a : b;
    }
  /* DOFs grouped by component (root = smallest DOF): counting sort */
  start = calloc(n + 1, sizeof *start);
  dof = malloc(n * sizeof *dof);
  if (!start || !dof) goto done;
  for (size_t i = 0; i < n; i++) start[uf_find(parent, i) + 1]++;
  for (size_t i = 0; i < n; i++) start[i + 1] += start[i];
  {
    size_t *fill = malloc(n * sizeof *fill);
    if (!fill) goto done;
    for (size_t i = 0; i < n; i++) fill[i] = start[i];
    for (size_t i = 0; i < n; i++) {
      size_t r = uf_find(parent, i), at = fill[r]++;
      dof[at] = i;
      pos[i] = (long)(at - start[r]); /* position within its component */
    }
    free(fill);
  }
  /* at most NCAND rigid motions per component; grow R as needed */
  size_t cap = NCAND, k = 0;
  R = malloc(n * cap * sizeof *R);
  if (!R) goto done;
  for (size_t r = 0; r < n; r++) {
    size_t m = start[r + 1] - start[r];
    if (m == 0) continue;
    if (k + NCAND > cap) {
      cap = 2 * cap + NCAND;
      double *nr = realloc(R, n * cap * sizeof *nr);
      if (!nr) goto done;
      R = nr;
    }
    if ((s = component_null(p, dof + start[r], m, pos, R, &k))) goto done;
  }
  s = WHIRL_OK;
  p->n_null = k;
  if (k == 0) goto done;

  /* M̃-orthonormal in the order found: R <- R L⁻ᵀ, Rᵀ M̃ R = L Lᵀ */
  G = malloc(k * k * sizeof *G);
  MR = malloc(n * sizeof *MR);
  s = WHIRL_ENOMEM;
  if (!G || !MR) goto done;
  for (size_t j = 0; j < k; j++) {
    whirl_csc_gemv(&p->M, 1.0, R + j * n, 0.0, MR);
    for (size_t i = 0; i < k; i++) G[j * k + i] = cblas_ddot((int)n, R + i * n, 1, MR, 1);
  }
  s = WHIRL_OK;
  if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)k, G, (lapack_int)k) != 0) goto done;
  /* R Lᵀ⁻¹: solve X Lᵀ = R for X, i.e. a right triangular solve */
  cblas_dtrsm(CblasColMajor, CblasRight, CblasLower, CblasTrans, CblasNonUnit, (int)n, (int)k, 1.0,
              G, (int)k, R, (int)n);
  p->rigid = R;
  p->n_rigid = k;
  R = NULL;
done:
  free(parent);
  free(pos);
  free(start);
  free(dof);
  free(R);
  free(G);
  free(MR);
  return s;
}
