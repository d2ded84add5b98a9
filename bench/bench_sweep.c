/* Benchmark of the sweep driver: points per second of a chaos map (two
 * trajectories a point) serial, with OpenMP (2 threads) and with MPI (2 ranks
 * through `mpirun -n 2 whirl sweep`, when mpirun and the whirl binary are
 * found), in the same run, printed as ratios to the serial rate.
 *
 *   bench_sweep [--seed000] [--model FILE] [--n N] [--t-end SECONDS] [--rtol R] [--atol A]
 *               [--samples S] [--whirl BINARY] [--glibc-default-malloc]
 *
 * Defaults: tests/models/sweep_oscillator.yaml (run from the repository
 * root), a 12 x 12 grid, T = 200 s (25 excitation periods), the whirl binary
 * next to the bench directory (../whirl relative to this program).  The MPI
 * rate includes mpirun's start-up and the file output; the in-process rates
 * do not write files.
 *
 * --seed000: the seed-000 map instead (models/seed000_mhd_rotor_squeeze.yaml,
 * the (w, Q) plane of the chapter's Fig. 4b: frequency 0.25..1.2 x
 * harmonic_loads[0].fy 0.0015..0.0022, T = 200, 2/3 discarded, kappa 1/3,
 * start x = y = 1e-8, 64 samples a period: validation/seed000/run.sh).
 * Besides wall rates it prints the serial run's process CPU time a point, so
 * the 121 x 121 estimate on two idle cores (CPU / 2) holds on a loaded
 * machine too.  The in-process runs keep trajectories in the heap as `whirl
 * sweep` does (mallopt, src/cli/cmd_sweep.c); --glibc-default-malloc measures
 * without. */
#include <math.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "whirl/sweep.h"

static double run_once(const whirl_model *md, const whirl_sweep_opts *o, long *steps) {
  whirl_sweep *sw = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  double t0 = omp_get_wtime();
  if (whirl_sweep_new(o, &sw, &err) || whirl_sweep_run(md, o, sw, &err)) {
    fprintf(stderr, "bench_sweep: %s\n", err.message);
    exit(1);
  }
  double t = omp_get_wtime() - t0;
  *steps = sw->stats.n_steps;
  whirl_sweep_free(sw);
  return t;
}

int main(int argc, char **argv) {
  const char *model_path = "tests/models/sweep_oscillator.yaml", *whirl = NULL;
  int n = 12, seed000 = 0, samples = 0, heap = 1;
  double t_end = 200.0, rtol = 0, atol = 0;
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--glibc-default-malloc") == 0) heap = 0;
    else if (strcmp(argv[i], "--seed000") == 0) {
      seed000 = 1;
      model_path = "models/seed000_mhd_rotor_squeeze.yaml";
    }
  for (int i = 1; i + 1 < argc; i++) {
    if (strcmp(argv[i], "--model") == 0) model_path = argv[i + 1];
    else if (strcmp(argv[i], "--n") == 0) n = atoi(argv[i + 1]);
    else if (strcmp(argv[i], "--t-end") == 0) t_end = atof(argv[i + 1]);
    else if (strcmp(argv[i], "--rtol") == 0) rtol = atof(argv[i + 1]);
    else if (strcmp(argv[i], "--atol") == 0) atol = atof(argv[i + 1]);
    else if (strcmp(argv[i], "--samples") == 0) samples = atoi(argv[i + 1]);
    else if (strcmp(argv[i], "--whirl") == 0) whirl = argv[i + 1];
  }
  if (n < 2) n = 2;
  char guess[4096];
  if (!whirl) {
    snprintf(guess, sizeof guess, "%s", argv[0]);
    char *slash = strrchr(guess, '/');
    if (slash) {
      *slash = '\0';
      strncat(guess, "/../whirl", sizeof guess - strlen(guess) - 1);
    } else snprintf(guess, sizeof guess, "../whirl");
    whirl = guess;
  }
  whirl_model *md = NULL;
  whirl_error err;
  if (whirl_model_load(model_path, &md, &err)) {
    fprintf(stderr, "bench_sweep: %s (run from the repository root or pass --model)\n", err.message);
    return 1;
  }
  whirl_system *sys = NULL;
  if (whirl_system_assemble(md, &sys, &err)) {
    fprintf(stderr, "bench_sweep: %s\n", err.message);
    return 1;
  }
  double *off = calloc(sys->n_full, sizeof *off);
  const double off_v = seed000 ? 1e-8 : 1e-3;
  off[0] = off[1] = off_v; /* node 0, x and y */
  whirl_sweep_opts o = whirl_sweep_opts_default();
  o.kind = WHIRL_SWEEP_CHAOS;
  /* p1 PATH=FROM:TO, p2 likewise (the same grid for the mpirun command line) */
  const char *p1 = seed000 ? "frequency" : "base_motion.y", *p2 = seed000 ? "harmonic_loads[0].fy" : "frequency";
  const double r1[2] = {seed000 ? 0.25 : 0.0, seed000 ? 1.2 : 8e-4};
  const double r2[2] = {seed000 ? 0.0015 : 0.5, seed000 ? 0.0022 : 1.5};
  snprintf(o.p1.path, sizeof o.p1.path, "%s", p1);
  o.p1.from = r1[0];
  o.p1.to = r1[1];
  o.p1.n = (size_t)n;
  snprintf(o.p2.path, sizeof o.p2.path, "%s", p2);
  o.p2.from = r2[0];
  o.p2.to = r2[1];
  o.p2.n = (size_t)n;
  o.t_end = t_end;
  o.discard = 2.0 / 3.0;
  o.q_offset = off;
  if (seed000) {
    o.kappa = 1.0 / 3.0;
    o.samples_per_period = 64;
  }
  if (samples > 0) o.samples_per_period = samples;
  if (rtol > 0) o.rtol = rtol;
  if (atol > 0) o.atol_q = atol;
  double pts = (double)n * n;
  printf("bench_sweep: chaos map %d x %d, T = %g s, two trajectories a point, model %s (rtol %g, atol %g, %d "
         "samples a period)\n",
         n, n, t_end, model_path, o.rtol > 0 ? o.rtol : 1e-6, o.atol_q > 0 ? o.atol_q : 1e-12,
         o.samples_per_period > 0 ? o.samples_per_period : 32);
  long steps = 0;
  o.threads = 1;
  if (heap) {
#ifdef __GLIBC__
    mallopt(M_MMAP_THRESHOLD, 32 << 20); /* as `whirl sweep` does (src/cli/cmd_sweep.c) */
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
  }
  clock_t c0 = clock();
  double ts = run_once(md, &o, &steps);
  double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
  printf("  serial:           %8.3f s  %8.1f points/s  (%ld IDA steps, %.2f ms wall, %.2f ms CPU a point)\n", ts,
         pts / ts, steps, 1e3 * ts / pts, 1e3 * cpu / pts);
  o.threads = 2;
  double tp = run_once(md, &o, &steps);
  printf("  OpenMP 2 threads: %8.3f s  %8.1f points/s  ratio %.2f\n", tp, pts / tp, ts / tp);
  if (access(whirl, X_OK) == 0 && system("command -v mpirun >/dev/null 2>&1") == 0) {
    char dir[] = "/tmp/bench_sweep_XXXXXX";
    if (mkdtemp(dir)) {
      char cmd[8192];
      snprintf(cmd, sizeof cmd,
               "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -n 2 --oversubscribe '%s' sweep "
               "'%s' --kind chaos --param %s=%.17g:%.17g:%d --param2 '%s=%.17g:%.17g:%d' --t-end %gs "
               "--discard %.17g --kappa %.17g --samples %d --rtol %.17g --atol %.17g "
               "--offset %ld:x:%g,%ld:y:%g --threads 1 --quiet --out %s >/dev/null 2>&1; rm -rf %s",
               whirl, model_path, p1, r1[0], r1[1], n, p2, r2[0], r2[1], n, t_end, o.discard,
               o.kappa > 0 ? o.kappa : 0.1, o.samples_per_period > 0 ? o.samples_per_period : 32,
               o.rtol > 0 ? o.rtol : 1e-6, o.atol_q > 0 ? o.atol_q : 1e-12, md->nodes[0].id, off_v,
               md->nodes[0].id, off_v, dir, dir);
      double t0 = omp_get_wtime();
      int rc = system(cmd);
      double tm = omp_get_wtime() - t0;
      if (rc == 0)
        printf("  MPI 2 ranks:      %8.3f s  %8.1f points/s  ratio %.2f (incl. mpirun start-up and files)\n", tm,
               pts / tm, ts / tm);
      else printf("  MPI 2 ranks:      failed (exit %d)\n", rc);
    }
  } else {
    printf("  MPI 2 ranks:      skipped (no mpirun or no %s)\n", whirl);
  }
  printf("  121 x 121 estimate at the OpenMP rate: %.1f s; from the serial CPU time on 2 idle cores: %.1f s "
         "(target < 60 s on 2 cores)\n",
         121.0 * 121.0 * tp / pts, 121.0 * 121.0 * cpu / pts / 2.0);
  free(off);
  whirl_system_free(sys);
  whirl_model_free(md);
  return 0;
}
