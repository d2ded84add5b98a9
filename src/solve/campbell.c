/* whirl: Campbell driver (include/whirl/campbell.h) — modal solves per
 * speed in parallel, then rounds of tracking and refinement.
 *
 * Each round: (1) solve every new speed (OpenMP over speeds; a speed is one
 * whirl_modal_solve whose result goes into its own preallocated slot, so the
 * schedule cannot change the output); (2) merge the new points into the
 * sorted sweep; (3) compute the stale interval MACs; (4) track; (5) ask the
 * tracking pass for new speeds (bisections of ambiguous intervals, polishing
 * of crossings, critical speeds and veering minima).  Stops when nothing is
 * asked for or the budget max_inserted is spent.
 *
 * Per point, before the shapes are reduced to single precision: degenerate
 * lateral pairs (the double eigenvalues of an axisymmetric rotor, for which
 * the eigensolver returns an arbitrary basis of the eigenspace, e.g. two
 * planar modes at Ω = 0 or for a rotor without gyroscopic coupling) are put
 * into the circular basis, one purely forward and one purely backward
 * combination (see circular_basis), so that branches and whirl directions do
 * not depend on the solver's arbitrary choice. */
#include "solve/campbell_impl.h"

#include <complex.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/units.h"

/* OpenBLAS's own threads inside OpenMP threads over speeds oversubscribe
 * the cores: on the 6006-DOF benchmark a sparse solve took 2.2 times longer
 * with the default 2 OpenBLAS threads than with 1 (ARPACK makes many small
 * BLAS-2 calls).  When the library provides openblas_set_num_threads (weak
 * reference: absent from other BLAS), BLAS runs single-threaded during the
 * whole solve — also for n_threads = 1, because threaded BLAS rounds
 * differently and a parallel run must give the same bytes as a serial one —
 * and the setting is restored afterwards. */
extern int openblas_get_num_threads(void) __attribute__((weak));
extern void openblas_set_num_threads(int n) __attribute__((weak));

void whirl_campbell_opts_default(whirl_campbell_opts *o) {
  memset(o, 0, sizeof *o);
  o->n_modes = 10;
  o->method = WHIRL_MODAL_AUTO;
  o->mac_min = WHIRL_CAMPBELL_MAC_MIN;
  o->mac_margin = WHIRL_CAMPBELL_MAC_MARGIN;
  o->mac_break = WHIRL_CAMPBELL_MAC_BREAK;
  o->refine_depth = WHIRL_CAMPBELL_REFINE_DEPTH;
  o->polish_iter = WHIRL_CAMPBELL_POLISH_ITER;
}

/* ---- degenerate pairs: circular basis ------------------------------------ */

/* Gram matrices of the forward and backward parts of two shapes over the
 * lateral DOFs: per node F = (X + iY)/2, B = (X - iY)/2 for (x, y) and for
 * (θx, θy) (forward <=> B = 0, i.e. Y = -iX, src/solve/modal_impl.h).
 * gb = [<B1,B1>, <B2,B2>, <B1,B2>], gn likewise with <F,F> + <B,B>. */
static void circular_gram(size_t n_nodes, const double complex *u1, const double complex *u2,
                          double complex gb[3], double complex gn[3]) {
  for (int k = 0; k < 3; k++) gb[k] = gn[k] = 0.0;
  static const int off[2] = {WHIRL_DOF_X, WHIRL_DOF_TX};
  for (size_t nd = 0; nd < n_nodes; nd++)
    for (int g = 0; g < 2; g++) {
      size_t r = WHIRL_DOF_PER_NODE * nd + (size_t)off[g];
      double complex F1 = 0.5 * (u1[r] + I * u1[r + 1]), B1 = 0.5 * (u1[r] - I * u1[r + 1]);
      double complex F2 = 0.5 * (u2[r] + I * u2[r + 1]), B2 = 0.5 * (u2[r] - I * u2[r + 1]);
      gb[0] += conj(B1) * B1;
      gb[1] += conj(B2) * B2;
      gb[2] += conj(B1) * B2;
      gn[0] += conj(F1) * F1 + conj(B1) * B1;
      gn[1] += conj(F2) * F2 + conj(B2) * B2;
      gn[2] += conj(F1) * F2 + conj(B1) * B2;
    }
}

/* Null vector v of the 2 x 2 Hermitian (Gb - μ Gn), from the larger row. */
static void pencil_vector(const double complex gb[3], const double complex gn[3], double mu,
                          double complex v[2]) {
  double complex a11 = gb[0] - mu * gn[0], a22 = gb[1] - mu * gn[1], a12 = gb[2] - mu * gn[2];
  double r1 = cabs(a11) + cabs(a12), r2 = cabs(a22) + cabs(a12);
  if (r1 >= r2) {
    v[0] = -a12;
    v[1] = a11;
  } else {
    v[0] = a22;
    v[1] = -conj(a12);
  }
  if (cabs(v[0]) + cabs(v[1]) == 0.0) { /* Gb = μ Gn: any vector */
    v[0] = 1.0;
    v[1] = 0.0;
  }
}

/* w = v0 u1 + v1 u2, scaled to max |.| = 1 with that entry real positive. */
static void combine(size_t n, const double complex *u1, const double complex *u2,
                    const double complex v[2], double complex *w) {
  double amax = 0.0;
  size_t ref = 0;
  for (size_t i = 0; i < n; i++) {
    w[i] = v[0] * u1[i] + v[1] * u2[i];
    if (cabs(w[i]) > amax * (1.0 + 1e-9)) {
      amax = cabs(w[i]);
      ref = i;
    }
  }
  if (amax == 0.0) return;
  double complex s = conj(w[ref]) / (amax * amax);
  for (size_t i = 0; i < n; i++) w[i] *= s;
}

/* Modes k, k+1 span one eigenspace.  The backward fraction
 * μ(w) = <B,B> / (<F,F> + <B,B>) of w = v0 u1 + v1 u2 is a Rayleigh quotient
 * of the pencil (Gb, Gn); its smallest eigenvalue gives the most forward
 * combination, the largest the most backward one.  Applied only when both are
 * pure (μ_min <= tol², μ_max >= 1 - tol²).  Returns 1 when rotated.
 * work: 2 n_full double complex. */
static int circular_basis(const whirl_system *sys, whirl_modes *m, size_t k, double complex *work) {
  size_t nf = m->n_full;
  double complex *u1 = m->shape + k * nf, *u2 = m->shape + (k + 1) * nf;
  double complex gb[3], gn[3];
  circular_gram(sys->n_nodes, u1, u2, gb, gn);
  /* det(Gb - μ Gn) = a μ² + b μ + c */
  double a = creal(gn[0]) * creal(gn[1]) - creal(conj(gn[2]) * gn[2]);
  double b = -(creal(gb[0]) * creal(gn[1]) + creal(gb[1]) * creal(gn[0])) +
             2.0 * creal(conj(gb[2]) * gn[2]);
  double c = creal(gb[0]) * creal(gb[1]) - creal(conj(gb[2]) * gb[2]);
  if (!(a > 0.0)) return 0; /* no lateral motion, or the two shapes are parallel */
  double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) disc = 0.0;
  double mu_f = (-b - sqrt(disc)) / (2.0 * a), mu_b = (-b + sqrt(disc)) / (2.0 * a);
  double tol2 = WHIRL_CAMPBELL_CIRCULAR_TOL * WHIRL_CAMPBELL_CIRCULAR_TOL;
  if (!(mu_f <= tol2 && mu_b >= 1.0 - tol2)) return 0;
  double complex vf[2], vb[2];
  pencil_vector(gb, gn, mu_f, vf);
  pencil_vector(gb, gn, mu_b, vb);
  combine(nf, u1, u2, vf, work);
  combine(nf, u1, u2, vb, work + nf);
  memcpy(u1, work, nf * sizeof *u1);
  memcpy(u2, work + nf, nf * sizeof *u2);
  m->mode[k].whirl = WHIRL_WHIRL_FORWARD;
  m->mode[k + 1].whirl = WHIRL_WHIRL_BACKWARD;
  return 1;
}

/* One eigenvalue with the others' error estimates ea, eb [rad/s]
 * (campbell_impl.h). */
static int degenerate(const whirl_mode *a, const whirl_mode *b, double ea, double eb) {
  double s = fmax(cabs(a->lambda), cabs(b->lambda));
  return cabs(a->lambda - b->lambda) <= fmax(WHIRL_CAMPBELL_DEGENERATE_REL * s, WHIRL_CAMPBELL_CLUSTER_FACTOR * (ea + eb));
}

/* Both members of a pair put into the circular basis get the pair's mean
 * eigenvalue data: their difference is below the error estimate. */
static void average_pair(whirl_mode *a, whirl_mode *b) {
  double complex l = 0.5 * (a->lambda + b->lambda);
  a->lambda = b->lambda = l;
  a->freq_hz = b->freq_hz = 0.5 * (a->freq_hz + b->freq_hz);
  a->wn = b->wn = 0.5 * (a->wn + b->wn);
  a->zeta = b->zeta = 0.5 * (a->zeta + b->zeta);
  if (isfinite(a->logdec) && isfinite(b->logdec)) a->logdec = b->logdec = 0.5 * (a->logdec + b->logdec);
}

/* First-order error estimate |δλ| ≈ ‖P(λ)u‖ / |u^H P'(λ) u| of mode `md`
 * with full shape u (campbell_impl.h) [rad/s]; 0 for the exact rigid modes.
 * work: 8 n doubles. */
static double eig_error(const whirl_system *sys, double speed, const whirl_mode *md,
                        const double complex *u_full, double *work) {
  if (md->lambda == 0.0) return 0.0;
  size_t n = sys->n;
  double *ur = work, *ui = work + n, *Mr = work + 2 * n, *Mi = work + 3 * n;
  double *Dr = work + 4 * n, *Di = work + 5 * n, *Kr = work + 6 * n, *Ki = work + 7 * n;
  for (size_t i = 0; i < n; i++) {
    ur[i] = creal(u_full[sys->full_of_live[i]]);
    ui[i] = cimag(u_full[sys->full_of_live[i]]);
  }
  const double *in[2] = {ur, ui};
  double *outM[2] = {Mr, Mi}, *outD[2] = {Dr, Di}, *outK[2] = {Kr, Ki};
  for (int c = 0; c < 2; c++) {
    whirl_csc_gemv(&sys->M, 1.0, in[c], 0.0, outM[c]);
    whirl_csc_gemv(&sys->C, 1.0, in[c], 0.0, outD[c]);
    whirl_csc_gemv(&sys->G, speed, in[c], 1.0, outD[c]);
    whirl_csc_gemv(&sys->K, 1.0, in[c], 0.0, outK[c]);
  }
  double complex l = md->lambda, l2 = l * l, dp = 0.0;
  double rr = 0.0;
  for (size_t i = 0; i < n; i++) {
    double complex Mu = Mr[i] + I * Mi[i], Du = Dr[i] + I * Di[i], Ku = Kr[i] + I * Ki[i];
    double complex r = l2 * Mu + l * Du + Ku, ui_ = ur[i] + I * ui[i];
    rr += creal(r) * creal(r) + cimag(r) * cimag(r);
    dp += conj(ui_) * (2.0 * l * Mu + Du);
  }
  return cabs(dp) > 0.0 ? sqrt(rr) / cabs(dp) : HUGE_VAL;
}

/* ---- one speed ------------------------------------------------------------ */

void campbell_pt_free(campbell_pt *p) {
  if (!p) return;
  free(p->mode);
  free(p->re);
  free(p->im);
  free(p->norm2);
  free(p->err_hz);
  free(p->wanted);
  free(p->cluster);
  free(p->mac);
  whirl_modes_free(p->keep);
  free(p);
}

/* Drop a point's solution (keeping its speed and levels) to solve it again. */
static void pt_reset(campbell_pt *p) {
  free(p->mode);
  free(p->re);
  free(p->im);
  free(p->norm2);
  free(p->err_hz);
  free(p->wanted);
  free(p->cluster);
  free(p->mac);
  whirl_modes_free(p->keep);
  p->mode = NULL;
  p->re = p->im = NULL;
  p->norm2 = p->err_hz = p->mac = NULL;
  p->wanted = NULL;
  p->cluster = NULL;
  p->keep = NULL;
  p->n = p->mac_nr = 0;
  p->mac_speed = NAN;
  p->cert = 0.0;
  p->n_circ = 0;
  p->status = WHIRL_OK;
}

typedef struct rank_key {
  double mag;
  size_t idx;
} rank_key;

static int cmp_rank(const void *x, const void *y) {
  const rank_key *a = x, *b = y;
  if (a->mag != b->mag) return a->mag < b->mag ? -1 : 1;
  return (a->idx > b->idx) - (a->idx < b->idx);
}

/* Solve at p->speed and fill the point; shapes are stored scaled by
 * weight[i] = sqrt(M_ii) (see campbell_impl.h).  Errors go into p->status /
 * p->err. */
static void solve_point(const whirl_system *sys_shared, const double *weight, size_t n_solve, size_t n_want,
                        whirl_modal_method method, const campbell_rb *rb, int keep, campbell_pt *p,
                        size_t *n_circular) {
  whirl_modal_opts mo = {.speed = p->speed, .n_modes = n_solve, .method = method, .shift = 0.0};
  whirl_modes *m = NULL;
  whirl_error_clear(&p->err);
  /* This thread's view of the system at p->speed: speed-dependent bearing
   * K, C (system.h); a plain struct copy when nothing depends on speed. */
  whirl_system_view view;
  if (whirl_system_view_at_speed(sys_shared, p->speed, &view)) {
    p->status = whirl_error_set(&p->err, WHIRL_ENOMEM, NULL, 0, 0, "campbell: out of memory");
    return;
  }
  const whirl_system *sys = &view.sys;
  /* whirl_modal_solve is reentrant: it serialises the ARPACK runs (Fortran
   * SAVE state) itself and lets factorisations and post-processing of
   * different speeds overlap (include/whirl/modal.h). */
  p->full = rb == NULL;
  p->cert = 0.0;
  p->status = rb ? campbell_rb_solve(rb, sys, &mo, &m, &p->err) : whirl_modal_solve(sys, &mo, &m, &p->err);
  if (p->status) {
    whirl_system_view_free(&view);
    return;
  }
  size_t n = m->n_modes, nd = sys->n, nf = m->n_full;
  p->n = n;
  p->stats = m->stats;
  double complex *work = malloc(2 * nf * sizeof *work);
  double *rwork = malloc(campbell_nz(8 * nd) * sizeof *rwork), *e = malloc(campbell_nz(2 * n) * sizeof *e);
  rank_key *key = malloc(campbell_nz(n) * sizeof *key);
  p->re = malloc(campbell_nz(nd * n) * sizeof *p->re);
  p->im = malloc(campbell_nz(nd * n) * sizeof *p->im);
  p->norm2 = malloc(campbell_nz(n) * sizeof *p->norm2);
  p->err_hz = malloc(campbell_nz(n) * sizeof *p->err_hz);
  p->wanted = calloc(campbell_nz(n), 1);
  p->cluster = malloc(campbell_nz(n) * sizeof *p->cluster);
  if (!work || !rwork || !e || !key || !p->re || !p->im || !p->norm2 || !p->err_hz || !p->wanted ||
      !p->cluster) {
    p->status = whirl_error_set(&p->err, WHIRL_ENOMEM, NULL, 0, 0, "campbell: out of memory");
    goto done;
  }
  /* Error estimates, then degenerate clusters (consecutive in the frequency order). */
  for (size_t k = 0; k < n; k++) e[k] = eig_error(sys, p->speed, &m->mode[k], m->shape + k * nf, rwork);
  memcpy(e + n, e, n * sizeof *e); /* before the circular-basis averaging: the certificate */
  for (size_t k = 0; k < n; k++)
    p->cluster[k] = (k > 0 && degenerate(&m->mode[k - 1], &m->mode[k], e[k - 1], e[k])) ? p->cluster[k - 1] : (int)k;
  for (size_t k = 0; k + 1 < n; k++) {
    int pair = p->cluster[k + 1] == (int)k && (k + 2 >= n || p->cluster[k + 2] != (int)k);
    if (pair && p->cluster[k] == (int)k && m->mode[k].type == WHIRL_MODE_LATERAL &&
        m->mode[k + 1].type == WHIRL_MODE_LATERAL && cabs(m->mode[k].lambda) > 0.0 &&
        circular_basis(sys, m, k, work)) {
      e[k] = e[k + 1] = fmax(e[k], e[k + 1]) + 0.5 * cabs(m->mode[k].lambda - m->mode[k + 1].lambda);
      average_pair(&m->mode[k], &m->mode[k + 1]);
      (*n_circular)++;
      p->n_circ++;
    }
  }
  for (size_t k = 0; k < n; k++) p->err_hz[k] = e[k] / (2.0 * WHIRL_PI);
  /* Wanted: the n_want smallest |λ|. */
  for (size_t k = 0; k < n; k++) {
    key[k].mag = cabs(m->mode[k].lambda);
    key[k].idx = k;
  }
  qsort(key, n, sizeof *key, cmp_rank);
  for (size_t k = 0; k < n && k < n_want; k++) p->wanted[key[k].idx] = 1;
  /* Certificate of a reduced solve: the largest relative error estimate of
   * a wanted mode (rigid modes, λ = 0 exactly, have none); a reduced basis
   * that cannot supply n_want modes fails it. */
  if (rb) {
    if (n < n_want) p->cert = HUGE_VAL;
    for (size_t k = 0; k < n; k++)
      if (p->wanted[k] && cabs(m->mode[k].lambda) > 0.0) {
        double c = e[n + k] / cabs(m->mode[k].lambda);
        if (!(c <= p->cert)) p->cert = isnan(c) ? HUGE_VAL : fmax(c, p->cert);
      }
  }
  /* Shapes over the live DOFs, single precision. */
  for (size_t k = 0; k < n; k++) {
    const double complex *u = m->shape + k * nf;
    double s = 0.0;
    for (size_t i = 0; i < nd; i++) {
      double complex v = weight[i] * u[sys->full_of_live[i]];
      float re = (float)creal(v), im = (float)cimag(v);
      p->re[k * nd + i] = re;
      p->im[k * nd + i] = im;
      s += (double)re * re + (double)im * im;
    }
    p->norm2[k] = s;
  }
  p->mode = m->mode; /* keep the mode table, drop the double-precision shapes */
  m->mode = NULL;
  if (keep) { /* an anchor: its shapes go into the reduced basis */
    p->keep = m;
    m = NULL;
  }
done:
  free(work);
  free(rwork);
  free(e);
  free(key);
  whirl_modes_free(m);
  whirl_system_view_free(&view);
}

/* Solve points pts[0..n) in parallel (rb NULL: full solves, whose modes
 * are kept for the basis when keep). */
static void solve_points(const whirl_system *sys, const double *weight, size_t n_solve, size_t n_want,
                         whirl_modal_method method, const campbell_rb *rb, int keep, campbell_pt **pts,
                         size_t n, int n_threads, const whirl_campbell_opts *o, size_t *done, size_t total,
                         size_t *n_circular) {
  size_t circ = 0;
  long nn = (long)n;
#pragma omp parallel for schedule(dynamic, 1) num_threads(n_threads) reduction(+ : circ)
  for (long i = 0; i < nn; i++) {
    solve_point(sys, weight, n_solve, n_want, method, rb, keep, pts[i], &circ);
    size_t d;
#pragma omp atomic capture
    d = ++*done;
    if (o->progress && omp_get_thread_num() == 0) o->progress(o->progress_ctx, d, total);
  }
  *n_circular += circ;
}

/* ---- reduced-basis batches ------------------------------------------------ */

/* Points of a batch solved on the basis first (solve_batch). */
#define CAMPBELL_PROBES 8

/* What solve_batch needs from the driver. */
typedef struct campbell_run {
  const whirl_system *sys;
  const double *weight;
  size_t n_solve, n_want;
  whirl_modal_method method;
  int n_threads;
  const whirl_campbell_opts *o;
  size_t done, total;    /* progress */
  size_t n_circular;
  int reduced;           /* 1: reduced basis (solve_batch), 0: full solves */
  double tol;            /* certificate tolerance */
  size_t max_full;       /* full solves allowed to enrich the basis */
  campbell_rb rb;
  whirl_campbell_stats *st;
} campbell_run;

/* Solve a batch of new points (ascending speeds).  Full path: one
 * whirl_modal_solve each.  Reduced path: the first batch's end points are
 * solved fully and start the basis (anchors); every other point is solved
 * on the basis (in parallel) and accepted when its certificate (the largest
 * |δλ|/|λ| of a wanted mode) is within tol.  While some fail, the worst
 * (largest certificate, the lowest speed on ties) is solved fully, its
 * shapes are added to the basis, and the other failing points are solved
 * again; after max_full full solves the failing points are solved fully.
 * Every decision depends only on the points' results, never on the thread
 * schedule, so the output is the same for any thread count. */
static whirl_status solve_batch(campbell_run *run, campbell_pt **pts, size_t n) {
  whirl_campbell_stats *st = run->st;
  if (!run->reduced) {
    solve_points(run->sys, run->weight, run->n_solve, run->n_want, run->method, NULL, 0, pts, n,
                 run->n_threads, run->o, &run->done, run->total, &run->n_circular);
    st->n_full_solves += n;
    return WHIRL_OK;
  }
  campbell_pt **full = malloc(campbell_nz(n) * sizeof *full), **red = malloc(campbell_nz(n) * sizeof *red);
  campbell_pt **later = malloc(campbell_nz(n) * sizeof *later);
  if (!full || !red || !later) {
    free(full);
    free(red);
    free(later);
    return WHIRL_ENOMEM;
  }
  /* Probes first: with many points, every stride-th one is solved on the
   * basis (and the basis enriched) before the others, so that a basis too
   * small for the range is found out on a few points, not on all. */
  size_t nf = 0, nr = 0, nl = 0, stride = n > 2 * CAMPBELL_PROBES ? (n + CAMPBELL_PROBES - 1) / CAMPBELL_PROBES : 1;
  for (size_t i = 0; i < n; i++) {
    if (run->rb.r == 0 && (i == 0 || i + 1 == n)) full[nf++] = pts[i];
    else if (i % stride == stride / 2) red[nr++] = pts[i];
    else later[nl++] = pts[i];
  }
  whirl_status s = WHIRL_OK;
  for (;;) {
    if (nr == 0 && nf == 0 && nl > 0) { /* the probes pass: now the rest */
      memcpy(red, later, nl * sizeof *red);
      nr = nl;
      nl = 0;
    }
    if (nf > 0) {
      solve_points(run->sys, run->weight, run->n_solve, run->n_want, run->method, NULL, 1, full, nf,
                   run->n_threads, run->o, &run->done, run->total, &run->n_circular);
      st->n_full_solves += nf;
      for (size_t i = 0; i < nf; i++) { /* in speed order: the basis does not depend on threads */
        if (full[i]->keep && (s = campbell_rb_add(&run->rb, run->sys, full[i]->keep))) goto done;
        whirl_modes_free(full[i]->keep);
        full[i]->keep = NULL;
      }
      nf = 0;
    }
    if (nr == 0 && nl == 0) break;
    if (nr == 0) continue;
    solve_points(run->sys, run->weight, run->n_solve, run->n_want, run->method, &run->rb, 0, red, nr,
                 run->n_threads, run->o, &run->done, run->total, &run->n_circular);
    size_t nfail = 0, worst = 0;
    for (size_t i = 0; i < nr; i++) {
      campbell_pt *p = red[i];
      if (p->status == WHIRL_OK && p->cert <= run->tol) {
        st->n_reduced_solves++;
        if (p->cert > st->cert_max) st->cert_max = p->cert;
        continue;
      }
      if (p->status != WHIRL_OK) p->cert = HUGE_VAL;
      st->n_rejected++;
      if (nfail == 0 || p->cert > red[worst]->cert) worst = nfail;
      red[nfail++] = p;
    }
    nr = 0;
    if (nfail == 0) continue;
    run->total += nfail;
    for (size_t i = 0; i < nfail; i++) pt_reset(red[i]);
    if (st->n_full_solves >= run->max_full) { /* budget spent: the rest fully */
      memcpy(full, red, nfail * sizeof *full);
      nf = nfail;
      nr = 0;
    } else {
      full[nf++] = red[worst];
      memmove(red + worst, red + worst + 1, (nfail - worst - 1) * sizeof *red);
      nr = nfail - 1;
    }
  }
done:
  free(full);
  free(red);
  free(later);
  return s;
}

/* ---- the sweep ------------------------------------------------------------ */

static void sweep_free(campbell_sweep *sw) {
  for (size_t i = 0; i < sw->n; i++) campbell_pt_free(sw->pt[i]);
  free(sw->pt);
  memset(sw, 0, sizeof *sw);
}

static int cmp_pt(const void *x, const void *y) {
  const campbell_pt *a = *(campbell_pt *const *)x, *b = *(campbell_pt *const *)y;
  return (a->speed > b->speed) - (a->speed < b->speed);
}

/* Append new points and re-sort (speeds are distinct). */
static whirl_status sweep_add(campbell_sweep *sw, campbell_pt **pts, size_t n) {
  if (sw->n + n > sw->cap) {
    size_t cap = 2 * (sw->n + n);
    campbell_pt **q = realloc(sw->pt, cap * sizeof *q);
    if (!q) return WHIRL_ENOMEM;
    sw->pt = q;
    sw->cap = cap;
  }
  memcpy(sw->pt + sw->n, pts, n * sizeof *pts);
  sw->n += n;
  qsort(sw->pt, sw->n, sizeof *sw->pt, cmp_pt);
  return WHIRL_OK;
}

static campbell_pt *pt_new(double speed, int depth, int polish, unsigned char kind) {
  campbell_pt *p = calloc(1, sizeof *p);
  if (!p) return NULL;
  p->speed = speed;
  p->depth = depth;
  p->polish = polish;
  p->inserted = kind;
  p->mac_speed = NAN;
  return p;
}

/* First failing point in speed order (deterministic), or WHIRL_OK. */
static whirl_status first_failure(campbell_pt **pts, size_t n, whirl_error *err) {
  for (size_t i = 0; i < n; i++)
    if (pts[i]->status) {
      return whirl_error_set(err, pts[i]->status, NULL, 0, 0, "campbell: at %.9g rad/s: %.400s",
                             pts[i]->speed, pts[i]->err.message);
    }
  return WHIRL_OK;
}

static whirl_status check_opts(const whirl_system *sys, const whirl_campbell_opts *o,
                               whirl_error *err) {
  if (!sys || !o) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell: NULL argument");
  if (!o->speeds || o->n_speeds == 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell: no speeds given");
  if (o->n_speeds > WHIRL_CAMPBELL_MAX_SPEEDS)
    return whirl_error_set(err, WHIRL_ELIMIT, NULL, 0, 0, "campbell: %zu speeds exceed the limit %d",
                           o->n_speeds, WHIRL_CAMPBELL_MAX_SPEEDS);
  for (size_t i = 0; i < o->n_speeds; i++) {
    if (!isfinite(o->speeds[i]))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell: speed %zu is not finite", i + 1);
    if (i > 0 && !(o->speeds[i] > o->speeds[i - 1]))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                             "campbell: speeds must be strictly ascending (speed %zu: %g <= %g rad/s)",
                             i + 1, o->speeds[i], o->speeds[i - 1]);
  }
  if (o->n_modes == 0)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell: n_modes must be positive");
  if (!(o->mac_min > 0.0 && o->mac_min <= 1.0) || !(o->mac_margin >= 0.0 && o->mac_margin < 1.0) ||
      !(o->mac_break >= 0.0 && o->mac_break <= o->mac_min))
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "campbell: need 0 < mac_min <= 1, 0 <= mac_margin < 1, 0 <= mac_break <= mac_min");
  if (o->refine_depth < 0 || o->refine_depth > 30 || o->polish_iter < 0 || o->polish_iter > 30)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0,
                           "campbell: refine_depth and polish_iter must be in 0..30");
  for (size_t i = 0; i < o->n_orders; i++)
    if (!o->orders || !isfinite(o->orders[i]) || !(o->orders[i] > 0.0))
      return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell: excitation orders must be positive");
  if (o->method != WHIRL_MODAL_AUTO && o->method != WHIRL_MODAL_DENSE && o->method != WHIRL_MODAL_SPARSE)
    return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell: unknown method %d", (int)o->method);
  return WHIRL_OK;
}

whirl_status whirl_campbell_solve(const whirl_system *sys, const whirl_campbell_opts *o,
                                  whirl_campbell **out, whirl_error *err) {
  whirl_error_clear(err);
  if (!out) return whirl_error_set(err, WHIRL_EINVAL, NULL, 0, 0, "campbell: NULL output");
  *out = NULL;
  whirl_status s = check_opts(sys, o, err);
  if (s) return s;

  double t0 = omp_get_wtime(), t_solve = 0.0;
  size_t n_extra = o->n_extra ? o->n_extra : (o->n_modes / 2 > 4 ? o->n_modes / 2 : 4);
  size_t n_solve = o->n_modes + n_extra;
  /* AUTO is left to the modal solver (its dense/sparse rule); an explicit
   * sparse request is capped at what ARPACK can return (nev <= 2n - 2). */
  whirl_modal_method method = o->method;
  if (method == WHIRL_MODAL_SPARSE && n_solve + 1 > sys->n) n_solve = sys->n > 1 ? sys->n - 1 : 1;
  int n_threads = o->n_threads > 0 ? o->n_threads : omp_get_max_threads();
  int blas_threads = 0;
  if (openblas_get_num_threads && openblas_set_num_threads) {
    blas_threads = openblas_get_num_threads();
    openblas_set_num_threads(1);
  }
  static const double one_x = 1.0;
  campbell_params par = {.mac_min = o->mac_min, .mac_margin = o->mac_margin,
                         .mac_break = o->mac_break, .refine_depth = o->refine_depth,
                         .polish_iter = o->polish_iter,
                         .orders = o->n_orders ? o->orders : &one_x,
                         .n_orders = o->n_orders ? o->n_orders : 1,
                         .polish_whirl = o->polish_whirl ? o->polish_whirl
                                                         : (1u << WHIRL_WHIRL_FORWARD) |
                                                               (1u << WHIRL_WHIRL_MIXED)};
  size_t budget = o->max_inserted ? o->max_inserted : 2 * o->n_speeds + 16;

  campbell_sweep sw = {.n_dof = sys->n, .n_want = o->n_modes};
  campbell_run run;
  memset(&run, 0, sizeof run);
  campbell_tracks tr;
  memset(&tr, 0, sizeof tr);
  whirl_campbell *c = calloc(1, sizeof *c);
  size_t batch_n = o->n_speeds;
  campbell_pt **batch = calloc(batch_n, sizeof *batch);
  double *new_speed = NULL;
  unsigned char *new_kind = NULL;
  size_t total = o->n_speeds;
  double *weight = malloc(campbell_nz(sys->n) * sizeof *weight);
  if (!c || !batch || !weight) goto nomem;
  for (size_t i = 0; i < sys->n; i++) weight[i] = sqrt(fmax(whirl_csc_get(&sys->M, i, i), 0.0));
  whirl_system_speed_range(sys, &c->bearing_lo, &c->bearing_hi); /* speed-dependent bearings' data range */
  c->stats.n_user = o->n_speeds;
  c->stats.n_solve = n_solve;
  c->stats.n_dof = sys->n;
  c->stats.n_threads = n_threads;
  /* Reduced basis where the full path would be ARPACK (see
   * whirl_campbell_solver); the modal solver's AUTO rule decides that. */
  run = (campbell_run){.sys = sys, .weight = weight, .n_solve = n_solve, .n_want = o->n_modes,
                      .method = method, .n_threads = n_threads, .o = o, .total = o->n_speeds,
                      .tol = o->rb_tol > 0.0 ? o->rb_tol : WHIRL_CAMPBELL_RB_TOL,
                      .max_full = o->rb_max_full ? o->rb_max_full : WHIRL_CAMPBELL_RB_MAX_FULL,
                      .st = &c->stats};
  run.reduced = o->solver == WHIRL_CAMPBELL_SOLVER_REDUCED ||
                (o->solver == WHIRL_CAMPBELL_SOLVER_AUTO && method != WHIRL_MODAL_DENSE &&
                 sys->n > WHIRL_MODAL_DENSE_MAX && 4 * n_solve <= sys->n);
  c->stats.solver = run.reduced ? WHIRL_CAMPBELL_SOLVER_REDUCED : WHIRL_CAMPBELL_SOLVER_FULL;

  for (size_t i = 0; i < batch_n; i++)
    if (!(batch[i] = pt_new(o->speeds[i], 0, 0, 0))) goto nomem;
  for (;;) {
    /* Solve the batch and merge it into the sweep. */
    double ts = omp_get_wtime();
    run.total = total;
    whirl_status sb = solve_batch(&run, batch, batch_n);
    total = run.total;
    t_solve += omp_get_wtime() - ts;
    if (sb == WHIRL_ENOMEM) goto nomem;
    if (sb) {
      s = whirl_error_set(err, sb, NULL, 0, 0, "campbell: reduced basis failed (%s)", whirl_status_string(sb));
      goto fail;
    }
    if ((s = first_failure(batch, batch_n, err))) goto fail;
    if (sweep_add(&sw, batch, batch_n)) goto nomem;
    free(batch);
    batch = NULL;
    batch_n = 0;

    /* Track and ask for new speeds. */
    if ((s = campbell_sweep_mac(&sw, n_threads))) goto fail_status;
    campbell_tracks_free(&tr);
    if ((s = campbell_track(&sw, &par, &tr))) goto fail_status;
    size_t n_new = 0;
    free(new_speed);
    free(new_kind);
    new_speed = NULL;
    new_kind = NULL;
    if ((s = campbell_suggest(&sw, &tr, &par, &new_speed, &new_kind, &n_new))) goto fail_status;
    size_t room = budget - c->stats.n_inserted;
    if (n_new > room) {
      c->stats.n_budget_hit += n_new - room;
      n_new = room;
    }
    if (n_new == 0) break;
    c->stats.n_rounds++;
    batch_n = n_new;
    batch = calloc(batch_n, sizeof *batch);
    if (!batch) goto nomem;
    for (size_t i = 0; i < n_new; i++) {
      /* Levels from the bracketing points (binary search in the sweep). */
      size_t lo = 0, hi = sw.n;
      while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (sw.pt[mid]->speed < new_speed[i]) lo = mid + 1;
        else hi = mid;
      }
      const campbell_pt *l = sw.pt[lo > 0 ? lo - 1 : 0], *r = sw.pt[lo < sw.n ? lo : sw.n - 1];
      int depth = (l->depth > r->depth ? l->depth : r->depth) + (new_kind[i] == 1);
      int polish = (l->polish > r->polish ? l->polish : r->polish) + (new_kind[i] == 2);
      if (!(batch[i] = pt_new(new_speed[i], depth, polish, new_kind[i]))) goto nomem;
      if (new_kind[i] == 1) c->stats.n_refine++;
      else c->stats.n_polish++;
    }
    c->stats.n_inserted += n_new;
    total += n_new;
  }
  c->stats.n_unresolved = tr.n_ambiguous;
  c->stats.n_circular = 0; /* over the points kept (a rejected reduced solve does not count) */
  for (size_t i = 0; i < sw.n; i++) c->stats.n_circular += sw.pt[i]->n_circ;
  c->stats.basis_dim = run.rb.r;
  c->stats.method = sw.pt[0]->stats.method; /* what the modal solver chose at the first speed */
  if ((s = campbell_result(&sw, &tr, &par, c))) goto fail_status;
  for (size_t i = 0; i < sw.n; i++) {
    c->stats.n_arpack_iter += sw.pt[i]->stats.n_arpack_iter;
    c->stats.n_op += sw.pt[i]->stats.n_op;
    c->stats.n_factor += sw.pt[i]->stats.n_factor;
  }
  c->stats.seconds_solve = t_solve;
  c->stats.seconds_track = omp_get_wtime() - t0 - t_solve;
  *out = c;
  c = NULL;
  s = WHIRL_OK;
  goto done;

fail_status:
  if (s != WHIRL_ENOMEM) {
    whirl_error_set(err, s, NULL, 0, 0, "campbell: tracking failed (%s)", whirl_status_string(s));
    goto fail;
  }
nomem:
  s = whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "campbell: out of memory");
fail:
  whirl_campbell_free(c);
  c = NULL;
done:
  if (blas_threads > 0) openblas_set_num_threads(blas_threads);
  for (size_t i = 0; batch && i < batch_n; i++) campbell_pt_free(batch[i]);
  free(batch);
  free(new_speed);
  free(new_kind);
  free(weight);
  campbell_tracks_free(&tr);
  sweep_free(&sw);
  campbell_rb_free(&run.rb);
  return s;
}
