/* whirl: modal back ends for the undamped, non-gyroscopic problem.
 *
 * When D = C + Ω G is exactly zero and K, M are symmetric (the front end
 * checks), λ² M u + K u = 0 is the symmetric-definite problem
 *
 *     K φ = ω² M φ,   λ = ±i ω,  u = φ real,
 *
 * half the size of the companion form, with real arithmetic and symmetric
 * solvers.  Both back ends require K positive semi-definite (with its null
 * space the rigid motions of modal_rigid.c) and return WHIRL_EUNSUPPORTED
 * otherwise, so that the front end solves the general problem.  Each ω² >= 0 is one mode λ = i ω (ζ = 0); a negative ω² (a
 * negative stiffness, e.g. an unstable magnetic bearing) is the real pair
 * λ = ±sqrt(-ω²), both reported, as the general back ends do.
 *
 * Dense: LAPACK dsygvd (itype 1, divide and conquer) on the inverted pencil
 *
 *     M̃ φ = θ B φ,   B = K̃ + σ² M̃ + α (M̃ R)(M̃ R)ᵀ,   θ = 1 / (ω² + σ²),
 *
 * with σ the shared rule's shift and the rigid null space R (M̃-orthonormal,
 * K̃ R = 0) lifted to ω² = α, which does not disturb the rest: the flexible
 * eigenvectors are M̃-orthogonal to R, so B acts on them as K̃ + σ² M̃ and
 * their ω are unchanged.  The lifted modes are recognised by their overlap
 * with R, not by their value.  α = |σ| ω_scale (= 4e-6 ω_scale², between
 * σ² and ω_scale²): large enough that the rigid θ = 1/(σ² + α) do not
 * dominate the spectrum (as 1/σ² would), small enough that the rounding of
 * the dense rank-k term, ~eps α |M̃ R|² per entry, stays far below the
 * flexible stiffness (measured on a 120-element free-free beam: α =
 * ω_scale² leaves the two bending planes' first frequency 1.7e-10 apart,
 * α = |σ| ω_scale 2e-14).  dsygvd factorises B by dpotrf: B must be
 * positive definite, i.e. K positive semi-definite with its null space in R;
 * otherwise (a negative stiffness) info > n and the front end solves the
 * general problem.  Why not dsygvd on (K̃, M̃) directly: it returns ω² with
 * absolute errors eps ‖M̃⁻¹ K̃‖ ~ eps ω_max², i.e. relative errors eps
 * (ω_max / ω)² in the low modes (measured 1.1e-9 at 806 rad/s on a
 * 60-element beam, growing as h⁻⁴), whereas the inverted pencil gives θ
 * with absolute errors ~eps θ_max = eps / ω_1²: the low modes, the wanted
 * ones, accurate to what the Cholesky factor of the ill-conditioned B allows
 * (1e-10 on the 120-element beam, against 1e-14 for the sparse back end,
 * whose solves are componentwise backward stable).  A singular M̃
 * (massless DOFs) is fine here: its n_massless zero θ are dropped.
 *
 * Sparse: ARPACK dsaupd/dseupd, shift-invert mode 3 (bmat = 'G', B = M̃,
 * OP = (K̃ - s M̃)⁻¹ M̃, which = 'LM'), at s = -σ² with σ from the shared
 * shift rule (modal_op.c), so the factorised matrix K̃ + σ² M̃ is the
 * general back end's P(σ) for D = 0.  CHOLMOD factorises it (supernodal
 * Cholesky, AMD ordering); failure to be positive definite (K indefinite)
 * sends the front end to the general sparse back end.  The rigid null space
 * (ω² = 0, ν = 1/σ², the largest) is deflated with the M̃-orthogonal
 * projector Π = R Rᵀ M̃ (modal_op.c): OP_d x = (I - Π) (K̃ + σ² M̃)⁻¹ (I - Πᵀ) M̃ x,
 * which keeps OP_d M̃-symmetric, as mode 3 requires; the rigid modes are
 * reported from R.  Completeness is exact on the real line: ARPACK returns
 * the nev largest ν = 1 / (ω² + σ²), i.e. the nev smallest ω².  Mode 3
 * allows a semi-definite M̃ (massless DOFs): dseupd purifies the Ritz
 * vectors of their ν = 0 components.
 *
 * Multiple eigenvalues (the two bending planes of an axisymmetric rotor at
 * rest) are found by implicitly restarted Lanczos only through rounding, one
 * copy at a time; the test suite checks the double frequencies of a free-free
 * beam. */
#include "solve/modal_impl.h"

#include <arpack/arpack.h>
#include <cblas.h>
#include <cholmod.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define WHIRL_SYM_TOL 1e-12        /* ARPACK relative Ritz value tolerance */
#define WHIRL_SYM_MAXITER 1000     /* implicit restarts per run */
#define WHIRL_SYM_NEV_MARGIN 4     /* extra Ritz values beyond n_modes */
#define WHIRL_SYM_NCV_EXTRA 10     /* ncv = 2 nev + this, capped at n */
#define WHIRL_SYM_MAX_RUNS 5       /* runs with growing nev */
#define WHIRL_SYM_RCOND_MIN 1e-14  /* CHOLMOD rcond estimate below this: singular */

_Static_assert(sizeof(whirl_index) == sizeof(SuiteSparse_long),
               "whirl_index must match SuiteSparse_long for the cholmod_l_* interface");

/* Append the mode(s) of ω² with real eigenvector phi (scaled DOFs). */
static whirl_status push_omega2(whirl_modal_eigs *out, double w2, const double *phi) {
  if (w2 >= 0.0) return whirl_modal_eigs_push(out, sqrt(w2) * I, phi, NULL, 1.0, 1);
  whirl_status s = whirl_modal_eigs_push(out, sqrt(-w2), phi, NULL, 1.0, 1);
  return s ? s : whirl_modal_eigs_push(out, -sqrt(-w2), phi, NULL, 1.0, 1);
}

typedef struct theta_key {
  double key;
  size_t idx;
} theta_key;

static int cmp_theta(const void *a, const void *b) {
  const theta_key *x = a, *y = b;
  if (x->key != y->key) return x->key < y->key ? -1 : 1;
  return (x->idx > y->idx) - (x->idx < y->idx);
}

whirl_status whirl_modal_symmetric_dense_eigs(const whirl_modal_problem *p, size_t n_modes,
                                              double shift, whirl_modal_eigs *out,
                                              whirl_modal_stats *stats, whirl_error *err) {
  (void)n_modes; /* the whole spectrum is computed; the front end selects */
  size_t n = p->n, k = p->n_rigid;
  memset(out, 0, sizeof *out);
  double *a = calloc(n * n, sizeof *a), *b = calloc(n * n, sizeof *b);
  double *w = malloc(n * sizeof *w), *mr = NULL, *ov = NULL;
  theta_key *key = NULL;
  char *skip = NULL;
  whirl_status s = WHIRL_ENOMEM;
  if (!a || !b || !w) goto nomem;
  double sigma = 0.0;
  whirl_modal_shift(p, shift, 0, &sigma); /* the shared rule's first shift */
  double lift = k > 0 ? fabs(sigma) * p->omega_scale : 0.0; /* α, see the file comment */
  whirl_csc_add_to_dense(&p->M, 1.0, a, n);
  whirl_csc_add_to_dense(&p->K, 1.0, b, n);
  whirl_csc_add_to_dense(&p->M, sigma * sigma, b, n);
  if (k > 0) { /* B += α (M̃ R)(M̃ R)ᵀ: lower triangle, as dsygvd reads it */
    mr = malloc(n * k * sizeof *mr);
    if (!mr) goto nomem;
    for (size_t j = 0; j < k; j++) whirl_csc_gemv(&p->M, 1.0, p->rigid + j * n, 0.0, mr + j * n);
    cblas_dsyrk(CblasColMajor, CblasLower, CblasNoTrans, (int)n, (int)k, lift, mr, (int)n, 1.0, b,
                (int)n);
  }
  lapack_int info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'L', (lapack_int)n, a, (lapack_int)n,
                                   b, (lapack_int)n, w);
  stats->n_factor++;
  stats->shift = sigma;
  if (info > (lapack_int)n) { /* dpotrf of B failed: K + σ² M not positive definite */
    s = WHIRL_EUNSUPPORTED;
    goto done;
  }
  if (info != 0) {
    s = whirl_error_set(err, info > 0 ? WHIRL_ENOCONV : WHIRL_EINTERNAL, NULL, 0, 0,
                        "modal: LAPACK dsygvd failed (info %d)", (int)info);
    goto done;
  }
  free(b);
  b = NULL;
  /* Drop the n_massless smallest θ (θ = 0: infinite ω) and the k lifted
   * rigid motions, recognised by their M̃-overlap with R: φ = r / sqrt(σ² +
   * α) has (σ² + α) ‖Rᵀ M̃ φ‖² = 1, a flexible φ (M̃-orthogonal to R) 0. */
  key = malloc(n * sizeof *key);
  skip = calloc(n, 1);
  ov = malloc((k ? k : 1) * sizeof *ov);
  if (!key || !skip || !ov) goto nomem;
  for (size_t j = 0; j < n; j++) {
    key[j].key = w[j];
    key[j].idx = j;
  }
  qsort(key, n, sizeof *key, cmp_theta);
  for (size_t j = 0; j < p->n_massless && j < n; j++) skip[key[j].idx] = 1;
  for (size_t j = 0; j < n; j++) {
    double o = 0.0;
    if (k > 0) {
      cblas_dgemv(CblasColMajor, CblasTrans, (int)n, (int)k, 1.0, mr, (int)n, a + j * n, 1, 0.0,
                  ov, 1);
      o = (sigma * sigma + lift) * cblas_ddot((int)k, ov, 1, ov, 1);
    }
    key[j].key = -o;
    key[j].idx = j;
  }
  qsort(key, n, sizeof *key, cmp_theta);
  for (size_t j = 0; j < k && j < n; j++) skip[key[j].idx] = 1;

  if ((s = whirl_modal_eigs_init(out, n, n + 4))) goto nomem;
  for (size_t j = 0; j < n; j++) {
    if (skip[j] || !(w[j] > 0.0)) continue;
    if ((s = push_omega2(out, 1.0 / w[j] - sigma * sigma, a + j * n))) goto nomem;
  }
  if ((s = whirl_modal_eigs_push_rigid(p, out)) || (s = whirl_modal_collapse_rigid(p, out)))
    goto nomem;
  stats->n_rigid = k;
  stats->method = WHIRL_MODAL_DENSE;
  s = WHIRL_OK;
  goto done;
nomem:
  s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0,
                      "modal: out of memory for the dense symmetric %zu x %zu problem", n, n);
done:
  if (s) whirl_modal_eigs_free(out);
  free(a);
  free(b);
  free(w);
  free(mr);
  free(ov);
  free(key);
  free(skip);
  return s;
}

/* ---- sparse: CHOLMOD + dsaupd mode 3 ----------------------------------- */

typedef struct sym_ctx {
  const whirl_modal_problem *p;
  whirl_csc P;                  /* K̃ + σ² M̃ (both triangles; CHOLMOD reads the lower) */
  cholmod_common cm;
  cholmod_factor *L;
  cholmod_dense *X, *Yw, *Ew;   /* solve2 output and workspace */
  whirl_modal_deflation defl;   /* Π = V Yᵀ = R (M̃ R)ᵀ */
  whirl_modal_deflation defl_t; /* Πᵀ: V and Y swapped (not owned) */
  double *b;                    /* n */
  long n_op;
} sym_ctx;

static void sym_release(sym_ctx *c) {
  if (c->L) cholmod_l_free_factor(&c->L, &c->cm);
  if (c->X) cholmod_l_free_dense(&c->X, &c->cm);
  if (c->Yw) cholmod_l_free_dense(&c->Yw, &c->cm);
  if (c->Ew) cholmod_l_free_dense(&c->Ew, &c->cm);
  whirl_csc_free(&c->P);
}

/* Factorise K̃ + σ² M̃: WHIRL_EUNSUPPORTED when not positive definite,
 * WHIRL_ESINGULAR when too ill-conditioned. */
static whirl_status sym_factor(sym_ctx *c, double sigma2, whirl_modal_stats *stats) {
  const whirl_modal_problem *p = c->p;
  sym_release(c);
  whirl_status s = whirl_csc_axpby(1.0, &p->K, sigma2, &p->M, &c->P);
  if (s) return s;
  cholmod_sparse A;
  memset(&A, 0, sizeof A);
  A.nrow = A.ncol = p->n;
  A.nzmax = whirl_csc_nnz(&c->P);
  A.p = c->P.colptr;
  A.i = c->P.rowind;
  A.x = c->P.val;
  A.stype = -1; /* symmetric, lower triangle used */
  A.itype = CHOLMOD_LONG;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  c->L = cholmod_l_analyze(&A, &c->cm);
  if (!c->L) return c->cm.status == CHOLMOD_OUT_OF_MEMORY ? WHIRL_ENOMEM : WHIRL_EINTERNAL;
  cholmod_l_factorize(&A, c->L, &c->cm);
  stats->n_factor++;
  if (c->cm.status == CHOLMOD_OUT_OF_MEMORY) return WHIRL_ENOMEM;
  if (c->cm.status == CHOLMOD_NOT_POSDEF) return WHIRL_EUNSUPPORTED;
  if (c->cm.status != CHOLMOD_OK) return WHIRL_EINTERNAL;
  if (!(cholmod_l_rcond(c->L, &c->cm) >= WHIRL_SYM_RCOND_MIN)) return WHIRL_ESINGULAR;
  return WHIRL_OK;
}

/* y = OP_d x given b = M̃ x (see the file comment). */
static whirl_status sym_solve(sym_ctx *c, const double *mx, double *y) {
  size_t n = c->p->n;
  memcpy(c->b, mx, n * sizeof *c->b);
  whirl_modal_deflate(&c->defl_t, c->b, n, 1);
  cholmod_dense B;
  memset(&B, 0, sizeof B);
  B.nrow = B.d = B.nzmax = n;
  B.ncol = 1;
  B.x = c->b;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_l_solve2(CHOLMOD_A, c->L, &B, NULL, &c->X, NULL, &c->Yw, &c->Ew, &c->cm))
    return c->cm.status == CHOLMOD_OUT_OF_MEMORY ? WHIRL_ENOMEM : WHIRL_EINTERNAL;
  memcpy(y, c->X->x, n * sizeof *y);
  whirl_modal_deflate(&c->defl, y, n, 1);
  c->n_op++;
  return WHIRL_OK;
}

/* One dsaupd/dseupd run for nev eigenvalues; called with the ARPACK lock. */
static whirl_status sym_run(sym_ctx *c, double sigma2, a_int nev, a_int ncv, whirl_modal_eigs *out,
                            int *complete, whirl_modal_stats *stats, whirl_error *err) {
  const whirl_modal_problem *p = c->p;
  a_int n = (a_int)p->n, lworkl = ncv * (ncv + 8);
  double *resid = malloc((size_t)n * sizeof *resid);
  double *v = malloc((size_t)n * (size_t)ncv * sizeof *v);
  double *workd = malloc(3 * (size_t)n * sizeof *workd);
  double *workl = malloc((size_t)lworkl * sizeof *workl);
  double *d = malloc((size_t)nev * sizeof *d);
  a_int *select = calloc((size_t)ncv, sizeof *select);
  double *mx = malloc((size_t)n * sizeof *mx);
  whirl_status s = WHIRL_ENOMEM;
  *complete = 0;
  if (!resid || !v || !workd || !workl || !d || !select || !mx) goto nomem;

  /* Start vector OP r (r pseudo-random, fixed seed): in range(OP_d), so
   * free of null(M̃) and rigid components. */
  whirl_modal_arpack_random(workd, (size_t)n);
  whirl_csc_gemv(&p->M, 1.0, workd, 0.0, mx);
  if ((s = sym_solve(c, mx, resid))) goto lib;

  a_int iparam[11] = {0}, ipntr[11] = {0}, ido = 0, info = 1;
  iparam[0] = 1; /* exact shifts */
  iparam[2] = WHIRL_SYM_MAXITER;
  iparam[6] = 3; /* shift-invert */
  for (;;) {
    dsaupd_c(&ido, "G", n, "LM", nev, WHIRL_SYM_TOL, resid, ncv, v, n, iparam, ipntr, workd, workl,
             lworkl, &info);
    double *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
    if (ido == -1) { /* y = OP x */
      whirl_csc_gemv(&p->M, 1.0, x, 0.0, mx);
      if ((s = sym_solve(c, mx, y))) goto lib;
    } else if (ido == 1) { /* y = OP x with M̃ x given */
      if ((s = sym_solve(c, workd + ipntr[2] - 1, y))) goto lib;
    } else if (ido == 2) { /* y = M̃ x */
      whirl_csc_gemv(&p->M, 1.0, x, 0.0, y);
    } else {
      break;
    }
  }
  stats->n_arpack_iter += iparam[2];
  stats->n_arpack_runs++;
  if (info < 0) {
    s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "modal: ARPACK dsaupd error %d",
                        (int)info);
    goto done;
  }
  a_int nconv = iparam[4];
  if (nconv <= 0) {
    s = WHIRL_OK;
    goto done;
  }
  a_int info2 = 0;
  double *z = v; /* Ritz vectors overwrite the Lanczos basis */
  dseupd_c(1, "A", select, d, z, n, -sigma2, "G", n, "LM", nev, WHIRL_SYM_TOL, resid, ncv, v, n,
           iparam, ipntr, workd, workl, lworkl, &info2);
  if (info2 != 0) {
    s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "modal: ARPACK dseupd error %d",
                        (int)info2);
    goto done;
  }
  for (a_int j = 0; j < nconv; j++)
    if ((s = push_omega2(out, d[j], z + (size_t)j * (size_t)n))) goto nomem;
  *complete = info == 0 && nconv >= nev;
  s = WHIRL_OK;
  goto done;
lib:
  if (s == WHIRL_ENOMEM) goto nomem;
  s = whirl_error_set(err, s, NULL, 0, 0, "modal: CHOLMOD solve failed");
  goto done;
nomem:
  s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "modal: out of memory in ARPACK set-up");
done:
  free(resid);
  free(v);
  free(workd);
  free(workl);
  free(d);
  free(select);
  free(mx);
  return s;
}

whirl_status whirl_modal_symmetric_sparse_eigs(const whirl_modal_problem *p, size_t n_modes,
                                               double shift, whirl_modal_eigs *out,
                                               whirl_modal_stats *stats, whirl_error *err) {
  size_t n = p->n;
  memset(out, 0, sizeof *out);
  size_t n_flex = n_modes > p->n_rigid ? n_modes - p->n_rigid : 0;
  if (n < 3 || n_flex + 1 > n - 1) return WHIRL_EUNSUPPORTED; /* dsaupd: nev < n */
  sym_ctx c;
  memset(&c, 0, sizeof c);
  c.p = p;
  cholmod_l_start(&c.cm);
  c.cm.print = 0; /* statuses are checked here; no messages on stdout */
  c.b = malloc(n * sizeof *c.b);
  whirl_status s;
  if (!c.b) {
    s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "modal: out of memory");
    goto done;
  }
  /* Shared shift rule; ±σ give the same K̃ + σ² M̃, so each σ² once. */
  s = WHIRL_ESINGULAR;
  double sigma = 0.0, last2 = -1.0;
  for (int k = 0; s == WHIRL_ESINGULAR && whirl_modal_shift(p, shift, k, &sigma); k++) {
    if (sigma * sigma == last2) continue;
    last2 = sigma * sigma;
    s = sym_factor(&c, last2, stats);
  }
  if (s == WHIRL_EUNSUPPORTED) goto done; /* the front end falls back */
  if (s == WHIRL_ESINGULAR) {
    s = whirl_error_set(err, s, NULL, 0, 0, "modal: K + σ² M is singular at σ = %g rad/s", sigma);
    goto done;
  }
  if (s) {
    s = whirl_error_set(err, s, NULL, 0, 0, "modal: CHOLMOD factorisation failed (%s)",
                        whirl_status_string(s));
    goto done;
  }
  stats->shift = sigma;
  if ((s = whirl_modal_deflation_symmetric(p, &c.defl))) {
    s = whirl_error_set(err, s, NULL, 0, 0, "modal: out of memory");
    goto done;
  }
  c.defl_t = c.defl;
  c.defl_t.V = c.defl.Y;
  c.defl_t.Y = c.defl.V;

  size_t nev = n_flex + WHIRL_SYM_NEV_MARGIN;
  for (int run = 0; run < WHIRL_SYM_MAX_RUNS; run++) {
    if (nev > n - 1) nev = n - 1;
    size_t ncv = 2 * nev + WHIRL_SYM_NCV_EXTRA;
    if (ncv > n) ncv = n;
    whirl_modal_eigs_free(out);
    if ((s = whirl_modal_eigs_init(out, n, nev + p->n_rigid + 2))) {
      s = whirl_error_set(err, s, NULL, 0, 0, "modal: out of memory");
      goto done;
    }
    int complete = 1;
    if (n_flex > 0) {
      whirl_modal_arpack_lock();
      s = sym_run(&c, last2, (a_int)nev, (a_int)ncv, out, &complete, stats, err);
      whirl_modal_arpack_unlock();
      if (s) goto done;
    }
    if ((s = whirl_modal_eigs_push_rigid(p, out)) || (s = whirl_modal_collapse_rigid(p, out))) {
      s = whirl_error_set(err, s, NULL, 0, 0, "modal: out of memory");
      goto done;
    }
    if (complete && out->count >= n_modes) goto done;
    if (nev == n - 1) break;
    nev *= 2;
  }
  s = whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                      "modal: ARPACK (Lanczos) did not deliver the %zu lowest modes", n_modes);
done:
  stats->n_op += c.n_op;
  stats->n_rigid = p->n_rigid;
  stats->method = WHIRL_MODAL_SPARSE;
  if (s) whirl_modal_eigs_free(out);
  sym_release(&c);
  cholmod_l_finish(&c.cm);
  whirl_modal_deflation_free(&c.defl);
  free(c.b);
  return s;
}
