/* whirl: sparse modal back end for the general problem — ARPACK
 * shift-invert with an UMFPACK LU.
 *
 * Operator.  ARPACK (dnaupd/dneupd, regular mode 1, bmat = 'I', which =
 * 'LM') iterates on the deflated shift-invert operator of modal_impl.h in
 * z' = [u; v/γ]:
 *
 *     OP_d w = (I - Π) OP' (I - Π) w,   OP' [w1; w2] = [x; (w1 + σ x)/γ],
 *     x = -P(σ)⁻¹ (M (γ w2 + σ w1) + D w1),
 *
 * one UMFPACK solve (the factorisation of P(σ) is computed once and kept
 * for the whole solve; no iterative refinement, see whirl_modal_arpack_eigs),
 * two sparse products and two rank-q projections per application.  γ is the
 * Rayleigh quotient of the start vector, and the run is repeated once at
 * γ* = sqrt(|λ_lo| |λ_hi|) of the wanted band when that is more than a
 * factor WHIRL_ARPACK_GAMMA_RATIO away (modal_op.c).
 * The largest |ν| are the eigenvalues nearest σ (shift rule: modal_op.c),
 * λ = σ + 1/ν; the rigid modes are the deflated null space of K, reported
 * exactly.
 *
 * Subspace.  nev = 2 (n_modes - n_rigid) + WHIRL_ARPACK_NEV_MARGIN Ritz
 * values (a mode is a conjugate pair of ν), ncv = 2 nev + WHIRL_ARPACK_NCV_EXTRA
 * Arnoldi vectors.  The cost of a run is dominated by orthogonalising each new
 * vector against the basis, ~4 (2n) ncv flops per application (memory bound),
 * and by dneupd's (2n) ncv² for the Ritz vectors; the Ritz vectors overwrite
 * the Arnoldi basis (Z = V, allowed by dneupd when no Schur basis is needed),
 * so no second 2n x nev array is touched.
 *
 * Completeness.  ARPACK returns the nev eigenvalues nearest σ; every
 * eigenvalue not returned has |λ - σ| >= R = max |λ_found - σ| (reduced to
 * the nearest rejected Ritz value, if any), hence |λ| >= R - |σ|.  The
 * n_modes smallest-|λ| modes are therefore known once n_modes accepted modes
 * (rigid ones included) have |λ| <= R - |σ|; otherwise nev is doubled and
 * ARPACK restarted (the factorisation is kept).
 *
 * Spurious pairs.  Ritz pairs whose backward error (modal_impl.h) exceeds
 * WHIRL_MODAL_RESIDUAL_MAX are rejected.  With a singular M, OP has a
 * nilpotent part at ν = 0 (infinite λ); the start vector is OP² r for a
 * fixed pseudo-random r, which removes it for Jordan chains up to length 2.
 *
 * ARPACK is not reentrant: each run holds whirl_modal_arpack_lock. */
#include "solve/modal_impl.h"

#include <arpack/arpack.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <umfpack.h>

#define WHIRL_ARPACK_RCOND_MIN 1e-14 /* UMFPACK min|U_ii| / max|U_ii| below this: singular */
#define WHIRL_ARPACK_TOL 1e-12      /* ARPACK relative Ritz value tolerance */
#define WHIRL_ARPACK_MAXITER 1000   /* implicit restarts per run */
#define WHIRL_ARPACK_NEV_MARGIN 6   /* extra Ritz values beyond 2 n_modes */
#define WHIRL_ARPACK_NCV_EXTRA 20   /* ncv = 2 nev + this, capped at 2 n */
#define WHIRL_ARPACK_MAX_RUNS 5     /* ARPACK runs with growing nev */
#define WHIRL_ARPACK_GAMMA_RATIO 4.0 /* γ within this factor of γ* is kept */

_Static_assert(sizeof(whirl_index) == sizeof(SuiteSparse_long),
               "whirl_index must match SuiteSparse_long for the umfpack_dl_* interface");

typedef struct op_ctx {
  const whirl_modal_problem *p;
  double sigma, gamma;
  whirl_modal_deflation defl;
  int deflated;
  whirl_csc P; /* K + σ D + σ² M */
  void *symbolic, *numeric;
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  double *w, *rhs, *tmp; /* 2n, n, n */
  long n_op;
} op_ctx;

static void op_release_factor(op_ctx *c) {
  if (c->numeric) umfpack_dl_free_numeric(&c->numeric);
  if (c->symbolic) umfpack_dl_free_symbolic(&c->symbolic);
  whirl_csc_free(&c->P);
}

/* Factorise P(sigma).  WHIRL_ESINGULAR when singular or too ill-conditioned. */
static whirl_status op_factor(op_ctx *c, double sigma, whirl_modal_stats *stats) {
  const whirl_modal_problem *p = c->p;
  op_release_factor(c);
  c->sigma = sigma;
  whirl_csc t;
  whirl_status s = whirl_csc_axpby(1.0, &p->K, sigma, &p->D, &t);
  if (s) return s;
  s = whirl_csc_axpby(1.0, &t, sigma * sigma, &p->M, &c->P);
  whirl_csc_free(&t);
  if (s) return s;
  SuiteSparse_long n = (SuiteSparse_long)p->n;
  const SuiteSparse_long *ap = (const SuiteSparse_long *)c->P.colptr;
  const SuiteSparse_long *ai = (const SuiteSparse_long *)c->P.rowind;
  SuiteSparse_long st = umfpack_dl_symbolic(n, n, ap, ai, c->P.val, &c->symbolic, c->control, c->info);
  if (st == UMFPACK_OK)
    st = umfpack_dl_numeric(ap, ai, c->P.val, c->symbolic, &c->numeric, c->control, c->info);
  stats->n_factor++;
  if (st == UMFPACK_ERROR_out_of_memory) return WHIRL_ENOMEM;
  if (st == UMFPACK_WARNING_singular_matrix ||
      (st == UMFPACK_OK && !(c->info[UMFPACK_RCOND] >= WHIRL_ARPACK_RCOND_MIN)))
    return WHIRL_ESINGULAR;
  return st == UMFPACK_OK ? WHIRL_OK : WHIRL_EINTERNAL;
}

/* out = OP_d in (2 n each), see the file comment. */
static whirl_status op_apply(op_ctx *c, const double *in, double *out) {
  const whirl_modal_problem *p = c->p;
  size_t n = p->n;
  memcpy(c->w, in, 2 * n * sizeof *c->w);
  whirl_modal_deflate(&c->defl, c->w, 2 * n, 1);
  const double *w1 = c->w, *w2 = c->w + n;
  for (size_t i = 0; i < n; i++) c->tmp[i] = c->gamma * w2[i] + c->sigma * w1[i];
  whirl_csc_gemv(&p->M, -1.0, c->tmp, 0.0, c->rhs);
  whirl_csc_gemv(&p->D, -1.0, w1, 1.0, c->rhs);
  SuiteSparse_long st = umfpack_dl_solve(UMFPACK_A, (const SuiteSparse_long *)c->P.colptr,
                                         (const SuiteSparse_long *)c->P.rowind, c->P.val, out,
                                         c->rhs, c->numeric, c->control, c->info);
  c->n_op++;
  if (st != UMFPACK_OK && st != UMFPACK_WARNING_singular_matrix) return WHIRL_EINTERNAL;
  for (size_t i = 0; i < n; i++) out[n + i] = (w1[i] + c->sigma * out[i]) / c->gamma;
  whirl_modal_deflate(&c->defl, out, 2 * n, 1);
  return WHIRL_OK;
}

void whirl_modal_arpack_random(double *r, size_t n) {
  uint64_t seed = 0x9E3779B97F4A7C15u;
  for (size_t i = 0; i < n; i++) {
    seed = seed * 6364136223846793005u + 1442695040888963407u;
    r[i] = (double)(seed >> 11) / 4503599627370496.0 - 1.0;
  }
}

/* r (2n) pseudo-random; the start vector of ARPACK is OP_d² r. */
static void start_vector(const op_ctx *c, double *r) { whirl_modal_arpack_random(r, 2 * c->p->n); }

/* One ARPACK run for nev eigenvalues of OP_d.  Appends accepted pairs (λ
 * with Im λ >= 0, displacement part) to `out` and returns through *radius
 * the completeness radius R of the file comment (0 when not all nev wanted
 * Ritz values converged).  Called with the ARPACK lock held. */
static whirl_status arpack_run(op_ctx *c, a_int nev, a_int ncv, whirl_modal_eigs *out,
                               double *radius, whirl_modal_stats *stats, whirl_error *err) {
  const whirl_modal_problem *p = c->p;
  size_t n = p->n;
  a_int n2 = (a_int)(2 * n), lworkl = 3 * ncv * ncv + 6 * ncv;
  double *resid = malloc((size_t)n2 * sizeof *resid);
  double *v = malloc((size_t)n2 * (size_t)ncv * sizeof *v);
  double *workd = malloc(3 * (size_t)n2 * sizeof *workd);
  double *workl = malloc((size_t)lworkl * sizeof *workl);
  double *dr = malloc((size_t)(nev + 1) * sizeof *dr), *di = malloc((size_t)(nev + 1) * sizeof *di);
  double *workev = malloc(3 * (size_t)ncv * sizeof *workev);
  a_int *select = calloc((size_t)ncv, sizeof *select);
  double *work = malloc(6 * n * sizeof *work);
  double complex *uc = malloc(n * sizeof *uc);
  whirl_status s = WHIRL_ENOMEM;
  *radius = 0.0;
  if (!resid || !v || !workd || !workl || !dr || !di || !workev || !select || !work || !uc)
    goto nomem;

  /* Start vector OP² r (see start_vector). */
  start_vector(c, workd);
  if ((s = op_apply(c, workd, workd + n2)) || (s = op_apply(c, workd + n2, resid))) goto lib;

  a_int iparam[11] = {0}, ipntr[14] = {0}, ido = 0, info = 1;
  iparam[0] = 1; /* exact shifts */
  iparam[2] = WHIRL_ARPACK_MAXITER;
  iparam[6] = 1; /* mode 1: OP is the user's operator */
  for (;;) {
    dnaupd_c(&ido, "I", n2, "LM", nev, WHIRL_ARPACK_TOL, resid, ncv, v, n2, iparam, ipntr, workd,
             workl, lworkl, &info);
    if (ido != -1 && ido != 1) break;
    if ((s = op_apply(c, workd + ipntr[0] - 1, workd + ipntr[1] - 1))) goto lib;
  }
  stats->n_arpack_iter += iparam[2];
  stats->n_arpack_runs++;
  if (info < 0) {
    s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "modal: ARPACK dnaupd error %d",
                        (int)info);
    goto done;
  }
  int all_converged = info == 0;
  if (iparam[4] <= 0) { /* nothing converged: caller retries with a larger subspace */
    s = WHIRL_OK;
    goto done;
  }
  /* Z = V: the Ritz vectors overwrite the first nev + 1 Arnoldi vectors. */
  a_int info2 = 0;
  double *z = v;
  dneupd_c(1, "A", select, dr, di, z, n2, 0.0, 0.0, workev, "I", n2, "LM", nev, WHIRL_ARPACK_TOL,
           resid, ncv, v, n2, iparam, ipntr, workd, workl, lworkl, &info2);
  if (info2 != 0) {
    s = whirl_error_set(err, WHIRL_EINTERNAL, NULL, 0, 0, "modal: ARPACK dneupd error %d",
                        (int)info2);
    goto done;
  }
  a_int nconv = iparam[4];
  if (nconv < nev) all_converged = 0;
  double r_found = 0.0, r_bad = HUGE_VAL;
  for (a_int j = 0; j < nconv; j++) {
    double complex nu = dr[j] + di[j] * I;
    int pair = di[j] != 0.0;
    if (pair && (di[j] < 0.0 || j + 1 >= nconv)) continue; /* incomplete pair */
    double dist = cabs(nu) > 0.0 ? 1.0 / cabs(nu) : HUGE_VAL; /* |λ - σ| */
    /* Eigenvector of ν (Im ν > 0) is z_j + i z_{j+1}; its λ = σ + 1/ν has
     * Im λ = -Im ν / |ν|² < 0, so report the conjugate pair member. */
    double complex lambda = c->sigma + 1.0 / conj(nu);
    const double *zr = z + (size_t)j * (size_t)n2, *zi = pair ? zr + n2 : NULL;
    for (size_t i = 0; i < n; i++) uc[i] = zr[i] - (zi ? zi[i] * I : 0.0);
    if (pair) j++;
    if (!isfinite(dist)) continue;
    if (whirl_modal_backward_error(p, lambda, uc, work) > WHIRL_MODAL_RESIDUAL_MAX) {
      if (dist < r_bad) r_bad = dist;
      continue;
    }
    if (dist > r_found) r_found = dist;
    if ((s = whirl_modal_eigs_push(out, lambda, zr, zi, -1.0, 1))) goto nomem;
  }
  if (all_converged) *radius = r_found < r_bad ? r_found : r_bad;
  s = WHIRL_OK;
  goto done;
lib:
  if (s == WHIRL_ENOMEM) goto nomem;
  s = whirl_error_set(err, s, NULL, 0, 0, "modal: UMFPACK solve failed");
  goto done;
nomem:
  s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "modal: out of memory in ARPACK set-up");
done:
  free(resid);
  free(v);
  free(workd);
  free(workl);
  free(dr);
  free(di);
  free(workev);
  free(select);
  free(work);
  free(uc);
  return s;
}

/* Factorise P(σ) at the first nonsingular shift of the shared rule. */
static whirl_status factor_at(op_ctx *c, double user_shift, whirl_modal_stats *stats,
                              whirl_error *err) {
  whirl_status s = WHIRL_ESINGULAR;
  double sigma = 0.0;
  for (int k = 0; s == WHIRL_ESINGULAR && whirl_modal_shift(c->p, user_shift, k, &sigma); k++)
    s = op_factor(c, sigma, stats);
  if (s == WHIRL_ESINGULAR)
    return whirl_error_set(err, s, NULL, 0, 0,
                           "modal: K + σ D + σ² M is singular at the shift%s σ = %g rad/s",
                           user_shift == 0.0 ? "s tried, last" : "", c->sigma);
  if (s == WHIRL_ENOMEM)
    return whirl_error_set(err, s, NULL, 0, 0, "modal: out of memory factorising K + σ D + σ² M");
  if (s) return whirl_error_set(err, s, NULL, 0, 0, "modal: UMFPACK factorisation failed");
  stats->shift = c->sigma;
  return WHIRL_OK;
}

/* Velocity scale γ and the deflation, which depends on it. */
static whirl_status set_gamma(op_ctx *c, double gamma, whirl_error *err) {
  c->gamma = gamma;
  whirl_modal_deflation_free(&c->defl);
  whirl_status s = whirl_modal_deflation_companion(c->p, gamma, &c->defl, &c->deflated);
  if (s)
    return whirl_error_set(err, s, NULL, 0, 0, "modal: rigid-mode deflation failed (%s)",
                           whirl_status_string(s));
  return WHIRL_OK;
}

/* First γ: the Rayleigh quotient of the start vector OP_d² r, computed at
 * the provisional γ = ω_scale (modal_op.c). */
static whirl_status initial_gamma(op_ctx *c, whirl_error *err) {
  const whirl_modal_problem *p = c->p;
  size_t n2 = 2 * p->n;
  whirl_status s = set_gamma(c, whirl_modal_velocity_scale(p, NULL, NULL), err);
  if (s) return s;
  double *start = malloc(2 * n2 * sizeof *start);
  if (!start) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "modal: out of memory");
  start_vector(c, start);
  if ((s = op_apply(c, start, start + n2)) || (s = op_apply(c, start + n2, start))) {
    free(start);
    return whirl_error_set(err, s, NULL, 0, 0, "modal: UMFPACK solve failed");
  }
  double gamma = whirl_modal_velocity_scale(p, start, start + n2);
  free(start);
  return set_gamma(c, gamma, err);
}

/* γ* = sqrt(|λ_lo| |λ_hi|) over the non-rigid ones among the n_modes
 * smallest |λ| of e; 0 when there are none. */
static double band_gamma(const whirl_modal_eigs *e, size_t n_modes) {
  double *mag = malloc((e->count ? e->count : 1) * sizeof *mag);
  if (!mag) return 0.0;
  size_t m = 0, nr = 0;
  for (size_t k = 0; k < e->count; k++) {
    if (e->lambda[k] == 0.0) nr++;
    else mag[m++] = cabs(e->lambda[k]);
  }
  size_t want = n_modes > nr ? n_modes - nr : 0;
  double lo = HUGE_VAL, hi = 0.0;
  for (size_t t = 0; t < want && t < m; t++) { /* partial selection sort */
    size_t b = t;
    for (size_t k = t + 1; k < m; k++)
      if (mag[k] < mag[b]) b = k;
    double x = mag[b];
    mag[b] = mag[t];
    mag[t] = x;
    lo = fmin(lo, x);
    hi = fmax(hi, x);
  }
  free(mag);
  return hi > 0.0 ? sqrt(lo * hi) : 0.0;
}

/* ARPACK runs at the factorisation, doubling nev until the n_modes smallest
 * |λ| are known (completeness test in the file comment), and once more at
 * γ = γ* when the first γ was off by more than WHIRL_ARPACK_GAMMA_RATIO: a
 * Ritz value's error grows like max(γ/|λ|, |λ|/γ) (modal_op.c). */
static whirl_status solve_complete(op_ctx *c, size_t n_modes, whirl_modal_eigs *out,
                                   whirl_modal_stats *stats, whirl_error *err) {
  const whirl_modal_problem *p = c->p;
  size_t n = p->n, n2 = 2 * n, n_rigid = c->deflated ? p->n_rigid : 0;
  size_t n_flex = n_modes > n_rigid ? n_modes - n_rigid : 0;
  size_t nev = 2 * n_flex + WHIRL_ARPACK_NEV_MARGIN;
  whirl_status s = WHIRL_OK;
  int rebalanced = 0;
  for (int run = 0; run < WHIRL_ARPACK_MAX_RUNS + 1; run++) {
    if (nev > n2 - 2) nev = n2 - 2;
    size_t ncv = 2 * nev + WHIRL_ARPACK_NCV_EXTRA;
    if (ncv > n2) ncv = n2;
    whirl_modal_eigs_free(out);
    if (whirl_modal_eigs_init(out, n, nev + n_rigid))
      return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "modal: out of memory");
    double radius = HUGE_VAL;
    if (n_flex > 0) {
      whirl_modal_arpack_lock();
      s = arpack_run(c, (a_int)nev, (a_int)ncv, out, &radius, stats, err);
      whirl_modal_arpack_unlock();
      if (s) return s;
    }
    if (c->deflated) s = whirl_modal_eigs_push_rigid(p, out);
    if (!s) s = whirl_modal_collapse_rigid(p, out);
    if (s)
      return whirl_error_set(err, s, NULL, 0, 0, "modal: rigid-mode basis failed (%s)",
                             whirl_status_string(s));
    size_t known = 0;
    for (size_t k = 0; k < out->count; k++)
      if (cabs(out->lambda[k]) <= radius - fabs(c->sigma)) known++;
    if (known >= n_modes) {
      double g = band_gamma(out, n_modes);
      if (rebalanced || !(g > 0.0) ||
          (c->gamma <= WHIRL_ARPACK_GAMMA_RATIO * g && g <= WHIRL_ARPACK_GAMMA_RATIO * c->gamma))
        return WHIRL_OK;
      rebalanced = 1;
      if ((s = set_gamma(c, g, err))) return s;
      continue; /* same nev: it was enough */
    }
    if (nev == n2 - 2) break;
    nev *= 2;
  }
  return whirl_error_set(err, WHIRL_ENOCONV, NULL, 0, 0,
                         "modal: ARPACK did not deliver the %zu lowest modes (nev up to %zu)",
                         n_modes, nev);
}

whirl_status whirl_modal_arpack_eigs(const whirl_modal_problem *p, size_t n_modes, double shift,
                                     whirl_modal_eigs *out, whirl_modal_stats *stats,
                                     whirl_error *err) {
  size_t n = p->n, n2 = 2 * n;
  memset(out, 0, sizeof *out);
  /* dnaupd needs nev <= 2n - 2 and nev + 2 <= ncv <= 2n. */
  if (n2 < 4 || 2 * n_modes > n2 - 2)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "modal: %zu modes of a %zu-DOF system are too many for the sparse "
                           "method (at most %zu); use the dense method",
                           n_modes, n, n2 >= 4 ? (n2 - 2) / 2 : 0);
  op_ctx c;
  memset(&c, 0, sizeof c);
  c.p = p;
  umfpack_dl_defaults(c.control);
  /* No iterative refinement in the solves: refinement stops adaptively, so
   * the operator ARPACK sees is not one fixed linear map, and it shows:
   * with the default 2 steps the free-free beam of test_modal_sparse.c gives
   * |Re λ| / |λ| up to 1.8e-9 for its exactly imaginary eigenvalues and moves
   * by 2.5e-8 under a change of rotation unit, without them 6e-15 and 2.4e-9
   * (supported beam 8.2e-10 -> 1.8e-10), at 15% less time. */
  c.control[UMFPACK_IRSTEP] = 0;
  c.w = malloc(n2 * sizeof *c.w);
  c.rhs = malloc(n * sizeof *c.rhs);
  c.tmp = malloc(n * sizeof *c.tmp);
  whirl_status s;
  if (!c.w || !c.rhs || !c.tmp) {
    s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "modal: out of memory");
    goto done;
  }
  if ((s = factor_at(&c, shift, stats, err))) goto done;
  if ((s = initial_gamma(&c, err))) goto done;
  s = solve_complete(&c, n_modes, out, stats, err);
  stats->n_rigid = c.deflated ? p->n_rigid : 0;
done:
  stats->n_op += c.n_op;
  stats->method = WHIRL_MODAL_SPARSE;
  if (s) whirl_modal_eigs_free(out);
  op_release_factor(&c);
  whirl_modal_deflation_free(&c.defl);
  free(c.w);
  free(c.rhs);
  free(c.tmp);
  return s;
}
