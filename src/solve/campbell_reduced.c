/* whirl: the reduced basis of the Campbell sweep (docs/campbell.md,
 * "Reduced-basis sweep") — an M-orthonormal real basis V of the mode shapes
 * of full solves at anchor speeds, and its projections Vᵀ A V.
 *
 * The modes of M q'' + (C + Ω G) q' + K q = 0 over a speed range span a
 * subspace that changes slowly with Ω: at every speed the wanted
 * eigenvectors are close to combinations of the eigenvectors at a few
 * anchor speeds.  Rayleigh-Ritz on span V (the real and imaginary parts of
 * the anchors' shapes, so the projected problem stays real) gives, per
 * speed, a dense quadratic problem of size r ~ 100 instead of 6000, solved by
 * LAPACK (reentrant: parallel over speeds, unlike ARPACK).  Its accuracy is
 * not assumed: the driver (src/solve/campbell.c) checks every wanted mode's
 * first-order error estimate ‖P(λ)u‖ / |uᴴP'(λ)u| on the full matrices and
 * adds a full solve where it is too large (enrichment).
 *
 * Cost of adding k vectors to a basis of r: a few sparse products per
 * vector with M, C, G, K, and O(n r k) in BLAS 3 for the block Gram-Schmidt
 * against the old basis and the new rows and columns of the projections
 * (A V is kept, so old entries are never recomputed); within the block the
 * vectors are taken one by one (O(n k²)). */
#include "solve/campbell_impl.h"

#include <cblas.h>
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A new vector whose M-norm after orthogonalisation against V is below this
 * fraction of its M-norm before is already in span V (to the accuracy its
 * direction carries) and is dropped. */
#define CAMPBELL_RB_DROP 1e-8

void campbell_rb_free(campbell_rb *rb) {
  free(rb->V);
  free(rb->AV);
  free(rb->Ar);
  free(rb->packed);
  memset(rb, 0, sizeof *rb);
}

static whirl_status rb_grow(campbell_rb *rb, size_t need) {
  if (need <= rb->cap) return WHIRL_OK;
  size_t cap = rb->cap ? 2 * rb->cap : 64, n = rb->n;
  while (cap < need) cap *= 2;
  double *V = realloc(rb->V, n * cap * sizeof *V);
  if (!V) return WHIRL_ENOMEM;
  rb->V = V;
  double *AV = malloc(4 * n * cap * sizeof *AV), *Ar = calloc(4 * cap * cap, sizeof *Ar);
  double *packed = malloc(4 * cap * cap * sizeof *packed);
  if (!AV || !Ar || !packed) {
    free(AV);
    free(Ar);
    free(packed);
    return WHIRL_ENOMEM;
  }
  for (int a = 0; a < 4; a++) {
    if (rb->AV) memcpy(AV + (size_t)a * n * cap, rb->AV + (size_t)a * n * rb->cap, n * rb->r * sizeof *AV);
    for (size_t j = 0; j < rb->r; j++)
      for (size_t i = 0; i < rb->r; i++)
        Ar[(size_t)a * cap * cap + j * cap + i] = rb->Ar[(size_t)a * rb->cap * rb->cap + j * rb->cap + i];
  }
  free(rb->AV);
  free(rb->Ar);
  free(rb->packed);
  rb->AV = AV;
  rb->Ar = Ar;
  rb->packed = packed;
  rb->cap = cap;
  return WHIRL_OK;
}

/* The four matrices in the order of AV / Ar: M, C, G, K. */
static const whirl_csc *rb_mat(const whirl_system *sys, int a) {
  switch (a) {
  case 0: return &sys->M;
  case 1: return &sys->C;
  case 2: return &sys->G;
  default: return &sys->K;
  }
}

/* Append v (n, overwritten; already M-orthogonal to the columns before
 * `from`) when it adds a direction; n0 = vᵀ M v and k0 = ‖K v‖ before any
 * orthogonalisation; w: n scratch.  The projections follow in rb_project.
 *
 * Novelty is judged in two norms.  The M-norm alone is not enough for a
 * model with light, stiff parts (a light shaft between bearings): an
 * eigenvector's component along the shaft's own deformation is tiny in M
 * (the shaft has almost no mass) but carries stiffness forces comparable to
 * the bearings', so dropping it leaves a Ritz residual ‖K δ‖ far above the
 * eigenvalue accuracy (measured 2e-3 relative on the meshed veering rotor).
 * The vector is dropped when both its M-norm and its K-image shrink below
 * CAMPBELL_RB_DROP of their size before the orthogonalisation.  The K test
 * cannot tell such a direction from Gram-Schmidt rounding noise amplified
 * by K (a floor on the M-novelty at 1e-12 dropped the needed directions of
 * the meshed veering rotor: 46 instead of 2 full solves), so after many
 * enrichments the basis may carry noise vectors; it never exceeds n
 * columns, and the certificate judges every result regardless.  It is
 * orthogonalised in M (classical Gram-Schmidt, repeated while a pass removes
 * more than half of what is left, at most 4 passes: "twice is enough" needs
 * the repetition under heavy cancellation), so Vᵀ M V = I up to the loss of
 * orthogonality of a K-only direction; the projections are computed, never
 * assumed. */
static whirl_status rb_append(campbell_rb *rb, const whirl_system *sys, double *v, double *w, size_t from,
                              double n0, double k0) {
  size_t n = rb->n, r = rb->r;
  if (!(n0 > 0.0) || !isfinite(n0)) return WHIRL_OK; /* no mass: not a direction of the pencil */
  if (r >= n) return WHIRL_OK;                        /* the basis spans the space */
  double c[1024], *cv = r + 1 <= 1024 ? c : malloc((r + 1) * sizeof *cv);
  if (!cv) return WHIRL_ENOMEM;
  whirl_csc_gemv(&sys->M, 1.0, v, 0.0, w);
  double n1 = cblas_ddot((int)n, v, 1, w, 1);
  size_t nb = r - from; /* columns of this block already kept */
  for (int pass = 0; pass < 4 && nb > 0; pass++) {
    /* c = (M V)ᵀ v, v -= V c over the block's columns: M-orthogonal to them */
    cblas_dgemv(CblasColMajor, CblasTrans, (int)n, (int)nb, 1.0, rb->AV + from * n, (int)n, v, 1, 0.0, cv, 1);
    cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)nb, -1.0, rb->V + from * n, (int)n, cv, 1, 1.0, v, 1);
    whirl_csc_gemv(&sys->M, 1.0, v, 0.0, w);
    double nn = cblas_ddot((int)n, v, 1, w, 1);
    int again = nn < 0.25 * n1;
    n1 = nn;
    if (pass >= 1 && !again) break;
  }
  if (cv != c) free(cv);
  double *Mv = rb->AV + r * n; /* M v (in w) kept as the new column of M V */
  memcpy(Mv, w, n * sizeof *Mv);
  whirl_csc_gemv(&sys->K, 1.0, v, 0.0, w);
  double k1 = cblas_dnrm2((int)n, w, 1);
  int new_m = n1 > CAMPBELL_RB_DROP * CAMPBELL_RB_DROP * n0;
  int new_k = k0 > 0.0 && k1 > CAMPBELL_RB_DROP * k0;
  if (!(n1 > 0.0) || !(new_m || new_k)) return WHIRL_OK;
  double sc = 1.0 / sqrt(n1);
  double *vn = rb->V + r * n;
  for (size_t i = 0; i < n; i++) {
    vn[i] = sc * v[i];
    Mv[i] *= sc;
  }
  rb->r = r + 1;
  return WHIRL_OK;
}

/* Projections for the columns r0.. added since: A V for C, G, K (M V is
 * kept by rb_append), then the new column block Vᵀ (A V_new) and row block
 * V_newᵀ (A V_old) of each Ar (BLAS 3). */
static void rb_project(campbell_rb *rb, const whirl_system *sys, size_t r0) {
  size_t n = rb->n, r = rb->r, cap = rb->cap, k = r - r0;
  if (k == 0) return;
  for (int a = 0; a < 4; a++) {
    double *AVa = rb->AV + (size_t)a * n * cap, *Ara = rb->Ar + (size_t)a * cap * cap;
    if (a > 0)
      for (size_t j = r0; j < r; j++) whirl_csc_gemv(rb_mat(sys, a), 1.0, rb->V + j * n, 0.0, AVa + j * n);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, (int)r, (int)k, (int)n, 1.0, rb->V, (int)n,
                AVa + r0 * n, (int)n, 0.0, Ara + r0 * cap, (int)cap);
    if (r0 > 0)
      cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, (int)k, (int)r0, (int)n, 1.0, rb->V + r0 * n, (int)n,
                  AVa, (int)n, 0.0, Ara + r0, (int)cap);
  }
}

whirl_status campbell_rb_add(campbell_rb *rb, const whirl_system *sys, const whirl_modes *m) {
  size_t n = sys->n;
  if (rb->n == 0) {
    rb->n = n;
    rb->kval = sys->K.val;
    rb->cval = sys->C.val;
    rb->gval = sys->G.val;
    rb->mval = sys->M.val;
  }
  if (rb->n != n) return WHIRL_EINVAL;
  size_t k = 2 * m->n_modes, r0 = rb->r;
  whirl_status s = rb_grow(rb, r0 + k);
  if (s) return s;
  double *B = malloc((k ? k : 1) * n * sizeof *B), *w = malloc(n * sizeof *w);
  double *n0 = malloc((k ? k : 1) * 2 * sizeof *n0), *C = malloc((r0 ? r0 : 1) * (k ? k : 1) * sizeof *C);
  if (!B || !w || !n0 || !C) {
    s = WHIRL_ENOMEM;
    goto done;
  }
  double *k0 = n0 + k;
  for (size_t j = 0; j < m->n_modes; j++) {
    const double complex *u = m->shape + j * m->n_full;
    for (size_t i = 0; i < n; i++) {
      double complex z = u[sys->full_of_live[i]];
      B[2 * j * n + i] = creal(z);
      B[(2 * j + 1) * n + i] = cimag(z);
    }
  }
  for (size_t j = 0; j < k; j++) { /* sizes before orthogonalisation, for the novelty test */
    whirl_csc_gemv(&sys->M, 1.0, B + j * n, 0.0, w);
    n0[j] = cblas_ddot((int)n, B + j * n, 1, w, 1);
    whirl_csc_gemv(&sys->K, 1.0, B + j * n, 0.0, w);
    k0[j] = cblas_dnrm2((int)n, w, 1);
  }
  /* block classical Gram-Schmidt against the old basis, twice (BLAS 3) */
  for (int pass = 0; pass < 2 && r0 > 0 && k > 0; pass++) {
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, (int)r0, (int)k, (int)n, 1.0, rb->AV, (int)n, B, (int)n,
                0.0, C, (int)r0);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)k, (int)r0, -1.0, rb->V, (int)n, C,
                (int)r0, 1.0, B, (int)n);
  }
  /* then one by one within the block, with the novelty test */
  for (size_t j = 0; !s && j < k; j++) s = rb_append(rb, sys, B + j * n, w, r0, n0[j], k0[j]);
  if (!s) rb_project(rb, sys, r0);
done:
  free(B);
  free(w);
  free(n0);
  free(C);
  /* packed r x r copies for whirl_modal_basis */
  size_t r = rb->r, cap = rb->cap;
  for (int a = 0; !s && a < 4; a++)
    for (size_t j = 0; j < r; j++)
      memcpy(rb->packed + (size_t)a * r * r + j * r, rb->Ar + (size_t)a * cap * cap + j * cap, r * sizeof *rb->packed);
  return s;
}

whirl_status campbell_rb_solve(const campbell_rb *rb, const whirl_system *sys, const whirl_modal_opts *mo,
                               whirl_modes **out, whirl_error *err) {
  size_t n = rb->n, r = rb->r;
  whirl_modal_basis b = {.n = n, .r = r, .V = rb->V};
  double *local = NULL;
  if (sys->K.val == rb->kval && sys->C.val == rb->cval && sys->G.val == rb->gval && sys->M.val == rb->mval) {
    b.Mr = rb->packed;
    b.Cr = rb->packed + r * r;
    b.Gr = rb->packed + 2 * r * r;
    b.Kr = rb->packed + 3 * r * r;
  } else {
    /* A system of this speed only (speed-dependent bearings): project its
     * own matrices, Vᵀ A V, O(r nnz + n r²) per matrix. */
    local = malloc((4 * r * r + n * r) * sizeof *local);
    if (!local) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "campbell: out of memory");
    double *AV = local + 4 * r * r;
    for (int a = 0; a < 4; a++) {
      for (size_t j = 0; j < r; j++) whirl_csc_gemv(rb_mat(sys, a), 1.0, rb->V + j * n, 0.0, AV + j * n);
      cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, (int)r, (int)r, (int)n, 1.0, rb->V, (int)n, AV,
                  (int)n, 0.0, local + (size_t)a * r * r, (int)r);
    }
    b.Mr = local;
    b.Cr = local + r * r;
    b.Gr = local + 2 * r * r;
    b.Kr = local + 3 * r * r;
  }
  whirl_status s = whirl_modal_solve_projected(sys, mo, &b, out, err);
  free(local);
  return s;
}
