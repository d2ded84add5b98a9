/* Benchmark: a 300 s spin-down of a small rotor (issue 5).
 *
 * Model: the seed-001 rotor as a rigid body (../shared/reference/
 * seed-001-magnetic-rotor.md): one node at the centre of mass with
 * m = 4.8 kg, Jt = 6.657e-3, Jp = 6.509e-3 kg m², a stiff axial pivot
 * (kzz = 1e7 N/m), and the two magnet bearings as radial springs of 7707
 * (upper, z = +58 mm) and 8159 N/m (lower, z = -58 mm) acting through the
 * rigid-body kinematics x_s = x + z θy, y_s = y - z θx (so translation and
 * tilt couple through the stiffness difference).  The springs are one
 * test-only nonlinear element that softens like the square-ring magnets,
 * k (1 - α ρ²) with 3 % less stiffness at ρ = 1 mm, and raises "contact" at
 * the 1.25 mm radial gap.  Start: pushed 5e-4 m in x at the centre of mass
 * (whirl_transient_static_offset), 314 rad/s, resisting torque 0.001 N m
 * constant + 6e-5 N m s/rad viscous; 300 s.  The same run with
 * opts.linearize (the springs linearised at rest) is the baseline.
 *
 * With --seed001 PATH (models/seed001_magnetic_rotor.yaml) the magnetic
 * rotor model file is integrated for --seconds (default 2) simulated
 * seconds, linear and nonlinear, pushed 5e-4 m in x at its hub (node 3),
 * with Rayleigh damping β = 1e-5 s for its shaft mesh's high modes; then
 * nonlinear again with the magnet stacks from their force tables
 * (include/whirl/magnet_table.h, default bound 1e-6), printing the ratio
 * direct / table of the run times and the difference of the peaks.
 *
 * Prints IDA statistics and run times; the target is < 30 s per 300 s. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/magnet_table.h"
#include "whirl/model.h"
#include "whirl/nl_elements.h"
#include "whirl/nonlinear.h"
#include "whirl/system.h"
#include "whirl/transient.h"

typedef struct springs_params {
  double k[2];  /* radial stiffness of each spring [N/m] */
  double z[2];  /* its axial position relative to the node [m] */
  double alpha; /* softening [1/m^2]: k (1 - alpha rho^2) */
  double gap;   /* radial clearance [m] */
} springs_params;

static size_t no_states(const void *p) {
  (void)p;
  return 0;
}

/* Spring s: displacement u = B q with B rows (1, 0, 0, 0, z, 0), (0, 1, 0, -z, 0, 0). */
static void spring_disp(const springs_params *p, int s, const double *q, double u[2]) {
  u[0] = q[0] + p->z[s] * q[4];
  u[1] = q[1] - p->z[s] * q[3];
}

static whirl_status springs_force(const void *params, const whirl_nl_point *x, double *f, double *dfdq,
                                  double *dfdqd, whirl_error *err) {
  (void)err;
  const springs_params *p = params;
  memset(f, 0, 6 * sizeof *f);
  if (dfdq) memset(dfdq, 0, 36 * sizeof *dfdq);
  if (dfdqd) memset(dfdqd, 0, 36 * sizeof *dfdqd);
  for (int s = 0; s < 2; s++) {
    double u[2];
    spring_disp(p, s, x->q, u);
    double r2 = u[0] * u[0] + u[1] * u[1], ks = p->k[s] * (1.0 - p->alpha * r2);
    double fs[2] = {-ks * u[0], -ks * u[1]};
    /* generalised force B' fs */
    double B[2][6] = {{1, 0, 0, 0, p->z[s], 0}, {0, 1, 0, -p->z[s], 0, 0}};
    for (int i = 0; i < 6; i++) f[i] += B[0][i] * fs[0] + B[1][i] * fs[1];
    if (dfdq) {
      /* dfs/du = -k [(1 - alpha r2) I - 2 alpha u u'], then B' (dfs/du) B */
      double D[2][2];
      for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++)
          D[a][b] = -(a == b ? ks : 0.0) + 2.0 * p->k[s] * p->alpha * u[a] * u[b];
      for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
          double v = 0.0;
          for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++) v += B[a][i] * D[a][b] * B[b][j];
          dfdq[j * 6 + i] += v;
        }
    }
  }
  return WHIRL_OK;
}

static double springs_margin(const void *params, const whirl_nl_point *x, const char **what) {
  const springs_params *p = params;
  *what = "contact (radial gap closed)";
  double m = INFINITY;
  for (int s = 0; s < 2; s++) {
    double u[2];
    spring_disp(p, s, x->q, u);
    m = fmin(m, p->gap - hypot(u[0], u[1]));
  }
  return m;
}

static const whirl_nl_type springs_type = {"bench_magnet_springs", no_states, springs_force, NULL, springs_margin,
                                           free};

static whirl_system *bench_rotor(void) {
  whirl_model *md = whirl_model_new("bench");
  whirl_node n = {.id = 1, .z = 0.0};
  whirl_mass m = {.node = 0, .m = 4.8, .Jt = 6.657e-3, .Jp = 6.509e-3};
  whirl_bearing pivot = {.node = 0, .to = WHIRL_GROUND, .kzz = 1e7};
  whirl_model_add_node(md, &n, NULL);
  whirl_model_add_mass(md, &m, NULL);
  whirl_model_add_bearing(md, &pivot, NULL);
  whirl_system *sys = NULL;
  whirl_error err;
  if (whirl_model_validate(md, &err) || whirl_system_assemble(md, &sys, &err)) {
    fprintf(stderr, "bench model: %s\n", err.message);
    exit(1);
  }
  whirl_model_free(md);
  springs_params *p = malloc(sizeof *p);
  *p = (springs_params){.k = {7707.0, 8159.0}, .z = {0.058, -0.058}, .alpha = 0.03 / (1e-3 * 1e-3), .gap = 1.25e-3};
  sys->nl = calloc(1, sizeof *sys->nl);
  sys->nl[0] = (whirl_nl_element){.type = &springs_type, .params = p, .n_nodes = 1, .node = {0, 0},
                                  .dof_mask = (1u << 0) | (1u << 1) | (1u << 3) | (1u << 4)};
  sys->n_nl = 1;
  return sys;
}

static void print_run(const char *name, const whirl_trajectory *tr) {
  const whirl_transient_stats *s = &tr->stats;
  printf("%-10s %s %zu eq: %ld steps, %ld residual evals, %ld Jacobian evals, %ld linear setups, %ld Newton "
         "iterations (%ld failures), %ld error test failures, %ld root evals, order %d, last step %.3g s\n",
         name, s->ls == WHIRL_TRANSIENT_LS_KLU ? "KLU" : "dense", s->n_eq, s->n_steps, s->n_res_evals, s->n_jac_evals,
         s->n_lin_setups, s->n_nonlin_iters, s->n_nonlin_fails, s->n_err_fails, s->n_root_evals, s->last_order,
         s->last_step);
  printf("%-10s t = %.6g s, speed %.6g -> %.6g rad/s, run time %.3f s%s%s\n", "", tr->t[tr->n_samples - 1],
         tr->speed[0], tr->speed[tr->n_samples - 1], s->seconds, tr->event.kind ? ", event: " : "",
         tr->event.kind ? tr->event.message : "");
}

static int run_pair(whirl_system *sys, whirl_transient_opts *o, const char *what, double *nl_seconds,
                    double peak[3]) {
  whirl_trajectory *tr[2] = {NULL, NULL};
  whirl_error err;
  for (int lin = 1; lin >= 0; lin--) {
    o->linearize = lin;
    whirl_error_clear(&err);
    if (whirl_transient_solve(sys, o, &tr[lin], &err) != WHIRL_OK) {
      fprintf(stderr, "bench_transient: %s\n", err.message);
      return 1;
    }
    print_run(lin ? "linear" : "nonlinear", tr[lin]);
  }
  double tp[2], sp[2], rp[2];
  for (int lin = 0; lin < 2; lin++) {
    size_t p = 0;
    whirl_trajectory_peak(tr[lin], p, 0.1 * o->t_end, &tp[lin], &sp[lin], &rp[lin], &err);
  }
  printf("%s: largest radial vibration after %.3g s: linear %.4g mm at %.5g s (%.5g rad/s), nonlinear %.4g mm at "
         "%.5g s (%.5g rad/s)\n",
         what, 0.1 * o->t_end, 1e3 * rp[1], tp[1], sp[1], 1e3 * rp[0], tp[0], sp[0]);
  printf("%s: run time nonlinear / linear = %.3f / %.3f s = %.2f (target < 30 s per 300 s simulated)\n", what,
         tr[0]->stats.seconds, tr[1]->stats.seconds, tr[0]->stats.seconds / tr[1]->stats.seconds);
  if (nl_seconds) *nl_seconds = tr[0]->stats.seconds;
  if (peak) {
    peak[0] = tp[0];
    peak[1] = sp[0];
    peak[2] = rp[0];
  }
  whirl_trajectory_free(tr[0]);
  whirl_trajectory_free(tr[1]);
  return 0;
}

int main(int argc, char **argv) {
  const char *seed = NULL;
  double seconds = 2.0;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--seed001") == 0 && i + 1 < argc) seed = argv[++i];
    else if (strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) seconds = atof(argv[++i]);
    else {
      fprintf(stderr, "usage: bench_transient [--seed001 MODEL.yaml [--seconds S]]\n");
      return 2;
    }
  }
  whirl_torque tq[2] = {{.kind = WHIRL_TORQUE_CONSTANT, .value = 1e-3}, {.kind = WHIRL_TORQUE_VISCOUS, .value = 6e-5}};
  whirl_transient_opts o = whirl_transient_opts_default();
  o.speed0 = 314.0;
  o.torques = tq;
  o.n_torques = 2;
  o.dt_out = 1e-3;
  if (!seed) {
    whirl_system *sys = bench_rotor();
    double *off = calloc(sys->n_full, sizeof *off);
    whirl_offset push = {.node = 0, .dof = WHIRL_DOF_X, .value = 5e-4}; /* pushed at the centre of mass */
    whirl_error err;
    if (whirl_transient_static_offset(sys, &push, 1, off, &err)) {
      fprintf(stderr, "bench_transient: %s\n", err.message);
      return 1;
    }
    size_t probe = 0;
    o.t_end = 300.0;
    o.q_offset = off;
    o.probes = &probe;
    o.n_probes = 1;
    printf("bench_transient: 300 s spin-down of a rigid rotor (%zu live DOFs, m %.4g kg, Jp %.5g kg m^2)\n", sys->n,
           sys->total_mass, sys->total_Jp);
    int rc = run_pair(sys, &o, "spin-down", NULL, NULL);
    free(off);
    whirl_system_free(sys);
    return rc;
  }
  whirl_model *md = NULL;
  whirl_system *sys = NULL;
  whirl_error err;
  if (whirl_model_load(seed, &md, &err) || whirl_system_assemble(md, &sys, &err)) {
    fprintf(stderr, "bench_transient: %s\n", err.message);
    return 1;
  }
  long hub = whirl_model_find_node(md, 3);
  if (hub < 0) {
    fprintf(stderr, "bench_transient: %s has no node 3 (the hub)\n", seed);
    return 1;
  }
  whirl_offset push = {.node = (size_t)hub, .dof = WHIRL_DOF_X, .value = 5e-4};
  double *off = calloc(sys->n_full, sizeof *off);
  if (whirl_transient_static_offset(sys, &push, 1, off, &err)) {
    fprintf(stderr, "bench_transient: %s\n", err.message);
    return 1;
  }
  size_t probe = (size_t)hub;
  o.t_end = seconds;
  o.q_offset = off;
  o.probes = &probe;
  o.n_probes = 1;
  o.rayleigh_beta = 1e-5;
  printf("bench_transient: seed-001 model, %.3g s of the spin-down (%zu live DOFs, Rayleigh beta 1e-5 s)\n", seconds,
         sys->n);
  double t_direct = 0.0, pk_direct[3];
  int rc = run_pair(sys, &o, "seed001", &t_direct, pk_direct);
  if (rc == 0) { /* the same nonlinear run with the magnet stacks from their tables */
    whirl_magnet_table_opts mo = whirl_magnet_table_opts_default();
    for (size_t k = 0; k < sys->n_nl && rc == 0; k++) {
      if (sys->nl[k].type != &whirl_nl_magnet_stack) continue;
      whirl_magnet_table_info in;
      if (whirl_nl_magnet_stack_set_table(&sys->nl[k], &mo, &in, &err)) {
        fprintf(stderr, "bench_transient: %s\n", err.message);
        rc = 1;
        break;
      }
      printf("table      magnet stack %zu: %d x %d intervals, error %.3g at the midpoints (bound %.0e), %ld direct "
             "evaluations to build\n",
             k, in.n_r, in.n_z, in.err, in.tol, in.n_direct);
    }
    whirl_trajectory *tt = NULL;
    o.linearize = 0;
    if (rc == 0 && whirl_transient_solve(sys, &o, &tt, &err) != WHIRL_OK) {
      fprintf(stderr, "bench_transient: %s\n", err.message);
      rc = 1;
    }
    if (rc == 0) {
      print_run("table", tt);
      double tp, sp, rp;
      whirl_trajectory_peak(tt, 0, 0.1 * o.t_end, &tp, &sp, &rp, &err);
      printf("seed001: peak with table %.6g mm at %.6g s, direct %.6g mm at %.6g s (relative difference %.2g)\n",
             1e3 * rp, tp, 1e3 * pk_direct[2], pk_direct[0], fabs(rp - pk_direct[2]) / pk_direct[2]);
      printf("seed001: run time nonlinear direct / table = %.3f / %.3f s = %.1f\n", t_direct, tt->stats.seconds,
             t_direct / tt->stats.seconds);
    }
    whirl_trajectory_free(tt);
  }
  free(off);
  whirl_system_free(sys);
  whirl_model_free(md);
  return rc;
}
