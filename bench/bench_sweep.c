/* Benchmark of the sweep driver: points per second of a chaos map (two
 * trajectories a point) serial, with OpenMP (2 threads) and with MPI (2 ranks
 * through `mpirun -n 2 whirl sweep`, when mpirun and the whirl binary are
 * found), in the same run, printed as ratios to the serial rate.
 *
 *   bench_sweep [--model FILE] [--n N] [--t-end SECONDS] [--whirl BINARY]
 *
 * Defaults: tests/models/sweep_oscillator.yaml (run from the repository
 * root), a 12 x 12 grid, T = 200 s (25 excitation periods), the whirl binary
 * next to the bench directory (../whirl relative to this program).  The MPI
 * rate includes mpirun's start-up and the file output; the in-process rates
 * do not write files. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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
  int n = 12;
  double t_end = 200.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (strcmp(argv[i], "--model") == 0) model_path = argv[i + 1];
    else if (strcmp(argv[i], "--n") == 0) n = atoi(argv[i + 1]);
    else if (strcmp(argv[i], "--t-end") == 0) t_end = atof(argv[i + 1]);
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
  off[0] = off[1] = 1e-3; /* node 0, x and y */
  whirl_sweep_opts o = whirl_sweep_opts_default();
  o.kind = WHIRL_SWEEP_CHAOS;
  snprintf(o.p1.path, sizeof o.p1.path, "base_motion.y");
  o.p1.from = 0.0;
  o.p1.to = 8e-4;
  o.p1.n = (size_t)n;
  snprintf(o.p2.path, sizeof o.p2.path, "frequency");
  o.p2.from = 0.5;
  o.p2.to = 1.5;
  o.p2.n = (size_t)n;
  o.t_end = t_end;
  o.discard = 2.0 / 3.0;
  o.q_offset = off;
  double pts = (double)n * n;
  printf("bench_sweep: chaos map %d x %d, T = %g s, two trajectories a point, model %s\n", n, n, t_end, model_path);
  long steps = 0;
  o.threads = 1;
  double ts = run_once(md, &o, &steps);
  printf("  serial:           %8.3f s  %8.1f points/s  (%ld IDA steps, %.2f ms wall a point)\n", ts, pts / ts, steps,
         1e3 * ts / pts);
  o.threads = 2;
  double tp = run_once(md, &o, &steps);
  printf("  OpenMP 2 threads: %8.3f s  %8.1f points/s  ratio %.2f\n", tp, pts / tp, ts / tp);
  if (access(whirl, X_OK) == 0 && system("command -v mpirun >/dev/null 2>&1") == 0) {
    char dir[] = "/tmp/bench_sweep_XXXXXX";
    if (mkdtemp(dir)) {
      char cmd[8192];
      snprintf(cmd, sizeof cmd,
               "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -n 2 --oversubscribe '%s' sweep "
               "'%s' --kind chaos --param base_motion.y=0:8e-4:%d --param2 frequency=0.5:1.5:%d --t-end %gs "
               "--offset %ld:x:1e-3,%ld:y:1e-3 --threads 1 --quiet --out %s >/dev/null 2>&1; rm -rf %s",
               whirl, model_path, n, n, t_end, md->nodes[0].id, md->nodes[0].id, dir, dir);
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
  printf("  121 x 121 estimate at the OpenMP rate: %.1f s (target < 60 s on 2 cores)\n", 121.0 * 121.0 * tp / pts);
  free(off);
  whirl_system_free(sys);
  whirl_model_free(md);
  return 0;
}
