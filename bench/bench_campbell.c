/* Benchmark: Campbell diagram of the 1000-element stepped shaft of
 * bench_models.h (6006 DOF, 10 disks, 4 anisotropic cross-coupled bearings),
 * 100 speeds 0..10000 rpm, 20 modes.
 *
 *   bench_campbell [N_ELEMENTS [N_SPEEDS [N_EXTRA [all|reduced|full]]]]
 *                  (defaults 1000, 100, 0 = default margin, all; `reduced` runs only the
 *                  reduced solver on all threads, `full` only the reference, for
 *                  whole-process timing)
 *
 * Timed, in one process: the whole whirl_campbell_solve (solves, refinement,
 * tracking) with the reduced-basis solver (the default for this size) on
 * all OpenMP threads and on 1 thread (the two must give the same JSON), and
 * the full solver (ARPACK at every speed, the reference) on all threads.
 * Printed: times, the fast / reference ratio, operation counts (full and
 * reduced solves, ARPACK operator applications, factorisations), the
 * certificate maximum, and the agreement of the two at the user speeds
 * (largest relative frequency difference and log-decrement difference of
 * the modes, paired in ascending frequency below the top 5 of the window,
 * and the event counts).  Target: < 10 s on 2 cores. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_models.h"
#include "whirl/campbell.h"
#include "whirl/units.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static size_t n_extra = 0;

static int cmp_dbl(const void *x, const void *y) {
  double a = *(const double *)x, b = *(const double *)y;
  return (a > b) - (a < b);
}

/* Frequencies (ascending) and log decrements of all branches at the speed
 * closest to w; returns the count. */
static size_t at_speed(const whirl_campbell *c, double w, double *f, double *ld) {
  size_t s = 0;
  for (size_t k = 1; k < c->n_speeds; k++)
    if (fabs(c->speed[k] - w) < fabs(c->speed[s] - w)) s = k;
  size_t m = 0;
  double pair[2 * 256];
  for (size_t b = 0; b < c->n_branches && m < 256; b++) {
    const whirl_campbell_point *p = whirl_campbell_at(c, b, s);
    if (isnan(p->freq_hz)) continue;
    pair[2 * m] = p->freq_hz;
    pair[2 * m + 1] = p->logdec;
    m++;
  }
  qsort(pair, m, 2 * sizeof *pair, cmp_dbl);
  for (size_t k = 0; k < m; k++) {
    f[k] = pair[2 * k];
    ld[k] = pair[2 * k + 1];
  }
  return m;
}

static whirl_campbell *run(const whirl_system *sys, const double *speeds, size_t n, int threads,
                           whirl_campbell_solver solver, double *secs) {
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  o.speeds = speeds;
  o.n_speeds = n;
  o.n_modes = 20;
  o.n_threads = threads;
  o.n_extra = n_extra;
  o.solver = solver;
  whirl_campbell *c = NULL;
  whirl_error err;
  double t0 = now();
  whirl_status s = whirl_campbell_solve(sys, &o, &c, &err);
  *secs = now() - t0;
  if (s) {
    fprintf(stderr, "campbell: %s\n", err.message);
    return NULL;
  }
  const whirl_campbell_stats *st = &c->stats;
  printf("  %-7s %d thread%s: %7.3f s (solves %.3f s, tracking %.3f s); %zu speeds (%zu inserted: %zu bisections, "
         "%zu polishing) in %zu rounds\n"
         "      %zu full solves, %zu reduced solves accepted, %zu rejected, basis %zu, certificate max %.2e; "
         "%ld ARPACK restarts, %ld OP, %ld LU\n",
         st->solver == WHIRL_CAMPBELL_SOLVER_REDUCED ? "reduced" : "full", threads, threads == 1 ? " " : "s",
         *secs, st->seconds_solve, st->seconds_track, c->n_speeds, st->n_inserted, st->n_refine, st->n_polish,
         st->n_rounds + 1, st->n_full_solves, st->n_reduced_solves, st->n_rejected, st->basis_dim, st->cert_max,
         st->n_arpack_iter, st->n_op, st->n_factor);
  return c;
}

int main(int argc, char **argv) {
  size_t n_el = argc > 1 ? (size_t)atol(argv[1]) : 1000, n = argc > 2 ? (size_t)atol(argv[2]) : 100;
  if (argc > 3) n_extra = (size_t)atol(argv[3]);
  if (n_el < 10 || n < 2) {
    fprintf(stderr, "usage: bench_campbell [N_ELEMENTS >= 10 [N_SPEEDS >= 2]]\n");
    return 2;
  }
  whirl_system *sys = bench_stepped_shaft(n_el);
  if (!sys) return 1;
  double *speeds = malloc(n * sizeof *speeds);
  if (!speeds) return 1;
  for (size_t i = 0; i < n; i++) speeds[i] = 10000.0 * WHIRL_RPM_TO_RAD_S * (double)i / (double)(n - 1);
  const char *mode = argc > 4 ? argv[4] : "all";
  if (strcmp(mode, "all") && strcmp(mode, "reduced") && strcmp(mode, "full")) {
    fprintf(stderr, "bench_campbell: mode must be all, reduced or full\n");
    return 2;
  }
  int nt = omp_get_max_threads(), reference = strcmp(mode, "reduced") != 0;
  if (!strcmp(mode, "full")) {
    double t;
    whirl_campbell *c = run(sys, speeds, n, nt, WHIRL_CAMPBELL_SOLVER_FULL, &t);
    int ok = c != NULL;
    whirl_campbell_free(c);
    whirl_system_free(sys);
    free(speeds);
    return ok ? 0 : 1;
  }
  printf("bench_campbell: %zu-element stepped shaft, %zu DOF, %zu speeds 0..10000 rpm, 20 modes, %d threads\n",
         n_el, sys->n, n, nt);
  double t_par, t_ser, t_ref = 0.0;
  whirl_campbell *cp = run(sys, speeds, n, nt, WHIRL_CAMPBELL_SOLVER_REDUCED, &t_par);
  whirl_campbell *cs = reference ? run(sys, speeds, n, 1, WHIRL_CAMPBELL_SOLVER_REDUCED, &t_ser) : NULL;
  whirl_campbell *cf = reference ? run(sys, speeds, n, nt, WHIRL_CAMPBELL_SOLVER_FULL, &t_ref) : NULL;
  if (!cp || (reference && (!cs || !cf))) return 1;
  char *jp = NULL, *js = NULL;
  whirl_campbell_view v = {0};
  int same = !cs || (whirl_campbell_to_json(cp, &v, &jp, NULL) == WHIRL_OK &&
                     whirl_campbell_to_json(cs, &v, &js, NULL) == WHIRL_OK && strcmp(jp, js) == 0);
  whirl_campbell_critical *cr = NULL, *crf = NULL;
  size_t ncr = 0, ncrf = 0;
  unsigned fwd = (1u << WHIRL_WHIRL_FORWARD) | (1u << WHIRL_WHIRL_MIXED);
  whirl_campbell_critical_speeds(cp, NULL, 0, fwd, NULL, 0, 0, &cr, &ncr, NULL);
  printf("  reduced: %zu branches, %zu crossings, %zu veerings, %zu 1X critical speeds, %zu unresolved intervals\n",
         cp->n_branches, cp->n_crossings, cp->n_veerings, ncr, cp->stats.n_unresolved);
  if (cs)
    printf("  reduced serial / parallel = %.2f; parallel and serial JSON %s\n", t_ser / t_par,
           same ? "identical" : "DIFFER");
  if (cf) {
    whirl_campbell_critical_speeds(cf, NULL, 0, fwd, NULL, 0, 0, &crf, &ncrf, NULL);
    printf("  full:    %zu branches, %zu crossings, %zu veerings, %zu 1X critical speeds, %zu unresolved intervals\n",
           cf->n_branches, cf->n_crossings, cf->n_veerings, ncrf, cf->stats.n_unresolved);
    double df = 0.0, dl = 0.0, dc = 0.0;
    size_t nm = 0;
    for (size_t i = 0; i < n; i++) {
      double f1[256], l1[256], f2[256], l2[256];
      size_t m1 = at_speed(cp, speeds[i], f1, l1), m2 = at_speed(cf, speeds[i], f2, l2);
      size_t m = (m1 < m2 ? m1 : m2);
      m = m > 5 ? m - 5 : 0;
      for (size_t k = 0; k < m; k++) {
        if (f2[k] > 0.0) df = fmax(df, fabs(f1[k] - f2[k]) / f2[k]);
        if (isfinite(l1[k]) && isfinite(l2[k])) dl = fmax(dl, fabs(l1[k] - l2[k]));
        nm++;
      }
    }
    for (size_t k = 0; k < ncr && k < ncrf; k++) dc = fmax(dc, fabs(cr[k].speed - crf[k].speed) / crf[k].speed);
    printf("  reduced vs full at the user speeds (%zu modes compared): max |df|/f = %.2e, max |d logdec| = %.2e; "
           "1X critical speeds %zu vs %zu, max rel. difference %.2e\n",
           nm, df, dl, ncr, ncrf, dc);
    printf("  full / reduced (both %d threads) = %.2f\n", nt, t_ref / t_par);
  }
  printf("  target < 10 s on 2 cores: %s (%.3f s)\n", t_par < 10.0 ? "met" : "NOT met", t_par);
  free(cr);
  free(crf);
  free(jp);
  free(js);
  whirl_campbell_free(cp);
  whirl_campbell_free(cs);
  whirl_campbell_free(cf);
  free(speeds);
  whirl_system_free(sys);
  return same ? 0 : 1;
}
