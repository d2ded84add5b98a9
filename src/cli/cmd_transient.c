/* `whirl transient`: time integration (SUNDIALS IDA) of the model with its
 * nonlinear elements, unbalance and spin torques: run-downs, run-ups,
 * free decay; time histories, summary, spectrogram and plots. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli/cli_impl.h"
#include "whirl/io.h"
#include "whirl/magnet_table.h"
#include "whirl/nl_elements.h"
#include "whirl/spectrum.h"
#include "whirl/transient.h"
#include "whirl/units.h"

/* Exit status of a run stopped by an element event (contact, film
 * rupture): the results up to the event are written.  Distinct from 0 (ran
 * to the end or to the stop speed) and 1 (failed). */
#define TRANSIENT_EXIT_EVENT 3
#define TRANSIENT_MAT_VALUES 2e6 /* values beyond which --out also writes transient.mat */

static const cli_option transient_options[] = {
    {"t-end", 1, "end time with unit, e.g. 300s or 250ms; required"},
    {"dt-out", 1, "output interval (default: the smaller of 1ms and t-end/1000)"},
    {"speed0", 1, "initial spin speed, e.g. 314rad/s, 3000rpm, 50Hz (default: the model's operating speed, else 0)"},
    {"torque", 1,
     "spin torques, comma-separated terms summed: const:T [N m], viscous:C [N m s/rad], "
     "speed-table:FILE or time-table:FILE (CSV x,T; add :cubic for monotone cubic); resisting "
     "unless prefixed drive: (drive:const:0.01)"},
    {"constant-speed", 0, "hold the spin at speed0 (no spin equation)"},
    {"offset", 1,
     "initial offset NODE:DOF:VALUE[,...] (DOF x y z tx ty tz, VALUE in m or rad: 5e-4, 0.5mm): the rotor as "
     "pushed there (static deflection under a point load, about the operating point at speed0); all:x:VALUE "
     "translates every node"},
    {"probe", 1, "node ids to record, comma-separated (default: the unbalance nodes, else all model nodes)"},
    {"linear", 0, "linearise the nonlinear elements at the operating point and integrate the linear model"},
    {"method", 1, "linear solver: auto (default), dense or klu"},
    {"rtol", 1, "relative tolerance (default 1e-6)"},
    {"max-order", 1, "highest BDF order 1..5 (default 5; 2 can be faster for undamped fine meshes)"},
    {"rayleigh-beta", 1,
     "stiffness-proportional damping C += beta K, beta as a time (1us): damps a fine mesh's highest modes "
     "(ratio beta w / 2) that an undamped run must otherwise resolve"},
    {"out", 1, "directory for transient.csv, summary.json, spectrogram.csv (and transient.mat for large runs)"},
    {"svg", 1, "write the envelope plot to FILE.svg, and FILE_orbit, FILE_speed, FILE_spectrogram, FILE_waterfall"},
    {"png", 1, "the same plots as PNG"},
    {"magnet-table", 1,
     "magnet-stack forces from a precomputed table over the working envelope (r up to the radial gap, "
     "axial offset +-0.25 mm): TOL = its error bound relative to each force component's largest value "
     "(default 1e-6), or off (direct evaluation, ~1000 x slower); outside the envelope the stack is evaluated "
     "directly; not used with --linear"},
    {"quiet", 0, "no progress output"},
    {NULL, 0, NULL}};

/* ---- argument parsing -------------------------------------------------------- */

/* --magnet-table: "off" -> 0, else the tolerance (default when absent). */
static int parse_magnet_table(const char *v, double *tol) {
  *tol = WHIRL_MAGNET_TABLE_DEFAULT_TOL;
  if (!v) return 0;
  if (strcmp(v, "off") == 0) {
    *tol = 0.0;
    return 0;
  }
  char *end = NULL;
  errno = 0;
  double x = strtod(v, &end);
  if (end == v || *end || errno || !(x >= 1e-9 && x <= 0.1)) {
    fprintf(stderr, "whirl transient: --magnet-table: expected off or a tolerance in [1e-9, 0.1], got '%s'\n", v);
    return -1;
  }
  *tol = x;
  return 0;
}

/* Every magnet stack from its table (include/whirl/magnet_table.h); a stack
 * whose table cannot be built (square rings, tolerance out of reach) stays
 * direct, with a warning. */
static void use_magnet_tables(whirl_system *sys, double tol, int quiet, const char *path) {
  whirl_magnet_table_opts mo = whirl_magnet_table_opts_default();
  mo.tol = tol;
  for (size_t k = 0; k < sys->n_nl; k++) {
    whirl_nl_element *e = &sys->nl[k];
    if (e->type != &whirl_nl_magnet_stack) continue;
    whirl_magnet_table_info in;
    whirl_error err;
    whirl_error_clear(&err);
    if (whirl_nl_magnet_stack_set_table(e, &mo, &in, &err) != WHIRL_OK) {
      fprintf(stderr, "whirl transient: %s:%d:%d: warning: magnet bearing evaluated directly (no table: %s)\n", path,
              e->pos.line, e->pos.col, err.message);
      continue;
    }
    if (!quiet)
      fprintf(stderr,
              "whirl transient: %s:%d:%d: magnet bearing from a %d x %d table, r <= %.4g mm, dz %.3g..%.3g mm: "
              "error %.2g (F_r %.2g, F_z %.2g; stiffness %.2g) at the cell midpoints, bound %.1e\n",
              path, e->pos.line, e->pos.col, in.n_r, in.n_z, 1e3 * in.r_max, 1e3 * in.z_min, 1e3 * in.z_max, in.err,
              in.err_fr, in.err_fz, in.err_k, in.tol);
  }
}

static void report_table_fallbacks(const whirl_system *sys, const char *path) {
  for (size_t k = 0; k < sys->n_nl; k++) {
    long n = whirl_nl_magnet_stack_table_fallbacks(&sys->nl[k]);
    if (n > 0)
      fprintf(stderr, "whirl transient: %s:%d:%d: note: %ld force evaluations outside the magnet table's envelope "
                      "were made directly\n",
              path, sys->nl[k].pos.line, sys->nl[k].pos.col, n);
  }
}

/* A length or angle: a number in m / rad, or with mm, um, m, mrad, rad. */
static int parse_length(const char *text, double *v) {
  char *end = NULL;
  errno = 0;
  double x = strtod(text, &end);
  if (end == text || errno || !isfinite(x)) return -1;
  double sc = 1.0;
  if (*end == '\0' || strcmp(end, "m") == 0 || strcmp(end, "rad") == 0) sc = 1.0;
  else if (strcmp(end, "mm") == 0 || strcmp(end, "mrad") == 0) sc = 1e-3;
  else if (strcmp(end, "um") == 0 || strcmp(end, "µm") == 0) sc = 1e-6;
  else return -1;
  *v = x * sc;
  return 0;
}

static int dof_index(const char *s, size_t len) {
  static const char *const names[6] = {"x", "y", "z", "tx", "ty", "tz"};
  for (int d = 0; d < 6; d++)
    if (strlen(names[d]) == len && strncmp(names[d], s, len) == 0) return d;
  return -1;
}

/* "NODE:DOF:VALUE[,...]" or "all:DOF:VALUE" into a full-DOF offset vector:
 * NODE terms are the static deflection under a point load there, about the
 * operating point at speed0 (whirl_transient_static_offset_at), all: is a
 * rigid translation of every node. */
static int parse_offsets(const char *text, const whirl_model *md, const whirl_system *sys, double speed0,
                         double *off) {
  size_t cap = 1;
  for (const char *q = text; *q; q++) cap += *q == ',';
  whirl_offset *terms = malloc(cap * sizeof *terms);
  if (!terms) return WHIRL_EXIT_FAIL;
  size_t n = 0;
  int rc = WHIRL_EXIT_OK;
  const char *p = text;
  for (;;) {
    const char *c1 = strchr(p, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL, *vend = NULL;
    if (!c1 || !c2) goto bad;
    int all = (size_t)(c1 - p) == 3 && strncmp(p, "all", 3) == 0;
    long id = 0;
    if (!all) {
      char *end = NULL;
      errno = 0;
      id = strtol(p, &end, 10);
      if (end == p || errno || end != c1) goto bad;
    }
    int d = dof_index(c1 + 1, (size_t)(c2 - c1 - 1));
    if (d < 0 || (all && d > WHIRL_DOF_Z)) goto bad;
    vend = strchr(c2 + 1, ',');
    size_t vlen = vend ? (size_t)(vend - c2 - 1) : strlen(c2 + 1);
    char buf[64];
    double v;
    if (vlen == 0 || vlen >= sizeof buf) goto bad;
    memcpy(buf, c2 + 1, vlen);
    buf[vlen] = '\0';
    if (parse_length(buf, &v)) goto bad;
    if (all) {
      size_t li[2];
      double cf[2];
      for (size_t k = 0; k < sys->n_nodes; k++) /* slave nodes of rigid links translate with their masters */
        if (whirl_system_dof_terms(sys, 6 * k + (size_t)d, li, cf) > 0) off[6 * k + (size_t)d] += v;
    } else {
      long node = whirl_model_find_node(md, id);
      if (node < 0) {
        fprintf(stderr, "whirl transient: --offset: the model has no node with id %ld\n", id);
        rc = WHIRL_EXIT_FAIL;
        break;
      }
      size_t li[2];
      double cf[2];
      if (whirl_system_dof_terms(sys, 6 * (size_t)node + (size_t)d, li, cf) == 0) {
        fprintf(stderr, "whirl transient: --offset: node %ld has no DOF %.*s (no mass or stiffness there)\n", id,
                (int)(c2 - c1 - 1), c1 + 1);
        rc = WHIRL_EXIT_FAIL;
        break;
      }
      terms[n++] = (whirl_offset){(size_t)node, d, v};
    }
    if (!vend) break;
    p = vend + 1;
  }
  if (!rc && n) {
    whirl_error err;
    whirl_error_clear(&err);
    /* pushed at the initial speed: a rotor on oil films has no stiffness at rest */
    if (whirl_transient_static_offset_at(sys, speed0, terms, n, off, &err) != WHIRL_OK) {
      fprintf(stderr, "whirl transient: --offset: %s%s\n", err.message,
              err.code == WHIRL_ESINGULAR ? " (the rotor is free there: use all:DOF:VALUE for a rigid translation)"
                                          : "");
      rc = WHIRL_EXIT_FAIL;
    }
  }
  free(terms);
  return rc;
bad:
  free(terms);
  fprintf(stderr, "whirl transient: --offset: expected NODE:DOF:VALUE[,...] with DOF x, y, z, tx, ty or tz, or "
                  "all:DOF:VALUE with DOF x, y or z (e.g. 1:x:5e-4), got '%s'\n", text);
  return WHIRL_EXIT_USAGE;
}

/* Torque table file: lines "x, T" (comma or blanks), '#' comments, a
 * non-numeric first line is a header.  malloc'd x, y. */
static int read_table(const char *path, double **x, double **y, size_t *n) {
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "whirl transient: --torque: cannot read '%s': %s\n", path, strerror(errno));
    return WHIRL_EXIT_FAIL;
  }
  size_t cap = 16, k = 0;
  double *a = malloc(cap * sizeof *a), *b = malloc(cap * sizeof *b);
  char line[512];
  int lineno = 0, rc = WHIRL_EXIT_OK;
  while (a && b && fgets(line, sizeof line, f)) {
    lineno++;
    char *h = strchr(line, '#');
    if (h) *h = '\0';
    char *p = line;
    while (*p == ' ' || *p == '\t') p++;
    if (*p == '\0' || *p == '\n' || *p == '\r') continue;
    char *e1, *e2;
    double u = strtod(p, &e1);
    while (e1 && (*e1 == ',' || *e1 == ' ' || *e1 == '\t' || *e1 == ';')) e1++;
    double w = e1 ? strtod(e1, &e2) : 0;
    if (e1 == p || e2 == e1 || !isfinite(u) || !isfinite(w)) {
      if (k == 0 && lineno == 1) continue; /* header */
      fprintf(stderr, "%s:%d: expected two numbers (x, torque)\n", path, lineno);
      rc = WHIRL_EXIT_FAIL;
      break;
    }
    if (k == cap) {
      cap *= 2;
      double *na = realloc(a, cap * sizeof *a), *nb = realloc(b, cap * sizeof *b);
      if (na) a = na;
      if (nb) b = nb;
      if (!na || !nb) break;
    }
    a[k] = u;
    b[k] = w;
    k++;
  }
  fclose(f);
  if (rc || !a || !b) {
    free(a);
    free(b);
    return WHIRL_EXIT_FAIL;
  }
  *x = a;
  *y = b;
  *n = k;
  return WHIRL_EXIT_OK;
}

typedef struct torque_set {
  whirl_torque *t;
  size_t n;
  double **tables; /* owned x/y arrays, 2 per table term */
  size_t n_tables;
} torque_set;

static void torque_set_free(torque_set *ts) {
  for (size_t i = 0; i < ts->n_tables; i++) free(ts->tables[i]);
  free(ts->tables);
  free(ts->t);
  memset(ts, 0, sizeof *ts);
}

static int parse_torques(const char *text, torque_set *ts) {
  size_t cap = 1;
  for (const char *p = text; *p; p++) cap += *p == ',';
  ts->t = calloc(cap, sizeof *ts->t);
  ts->tables = calloc(2 * cap, sizeof *ts->tables);
  if (!ts->t || !ts->tables) return WHIRL_EXIT_FAIL;
  char *copy = strdup(text), *save = NULL;
  if (!copy) return WHIRL_EXIT_FAIL;
  int rc = WHIRL_EXIT_OK;
  for (char *term = strtok_r(copy, ",", &save); term && !rc; term = strtok_r(NULL, ",", &save)) {
    whirl_torque tq = {.role = WHIRL_TORQUE_RESIST};
    if (strncmp(term, "drive:", 6) == 0) {
      tq.role = WHIRL_TORQUE_DRIVE;
      term += 6;
    }
    char *colon = strchr(term, ':'), *end = NULL;
    if (!colon) {
      rc = WHIRL_EXIT_USAGE;
      break;
    }
    *colon = '\0';
    const char *val = colon + 1;
    if (strcmp(term, "const") == 0 || strcmp(term, "viscous") == 0) {
      tq.kind = term[0] == 'c' ? WHIRL_TORQUE_CONSTANT : WHIRL_TORQUE_VISCOUS;
      errno = 0;
      tq.value = strtod(val, &end);
      if (end == val || *end || errno || !isfinite(tq.value)) rc = WHIRL_EXIT_USAGE;
    } else if (strcmp(term, "speed-table") == 0 || strcmp(term, "time-table") == 0) {
      tq.kind = term[0] == 's' ? WHIRL_TORQUE_TABLE_SPEED : WHIRL_TORQUE_TABLE_TIME;
      char *file = (char *)val, *suffix = strrchr(file, ':');
      tq.interp = WHIRL_INTERP_LINEAR;
      if (suffix && strcmp(suffix, ":cubic") == 0) {
        *suffix = '\0';
        tq.interp = WHIRL_INTERP_MONOTONE;
      }
      double *x = NULL, *y = NULL;
      if ((rc = read_table(file, &x, &y, &tq.n))) break;
      ts->tables[ts->n_tables++] = x;
      ts->tables[ts->n_tables++] = y;
      tq.x = x;
      tq.y = y;
      whirl_error err;
      if (whirl_torque_check(&tq, &err) != WHIRL_OK) {
        fprintf(stderr, "whirl transient: --torque: %s: %s\n", file, err.message);
        rc = WHIRL_EXIT_FAIL;
        break;
      }
    } else {
      rc = WHIRL_EXIT_USAGE;
    }
    if (!rc) ts->t[ts->n++] = tq;
  }
  free(copy);
  if (rc == WHIRL_EXIT_USAGE)
    fprintf(stderr, "whirl transient: --torque: expected terms const:T, viscous:C, speed-table:FILE[:cubic] or "
                    "time-table:FILE[:cubic], optionally prefixed drive:, got '%s'\n", text);
  return rc;
}

/* ---- progress ------------------------------------------------------------------- */

typedef struct progress_ctx {
  int on;
  int last_pct;
} progress_ctx;

static void progress(double t, double t0, double t_end, void *ctx) {
  progress_ctx *pc = ctx;
  if (!pc->on) return;
  int pct = (int)floor(100.0 * (t - t0) / (t_end - t0));
  if (pct == pc->last_pct) return;
  pc->last_pct = pct;
  fprintf(stderr, "\rwhirl transient: %3d %% (t = %.6g s)", pct, t);
  if (pct >= 100) fputc('\n', stderr);
}

/* ---- outputs -------------------------------------------------------------------------- */

/* Spectrogram of probe 0's x vibration: segments of 2^k samples, about
 * n/64 long (at least 64), half overlapping; NULL when the run is too short. */
static whirl_status make_spectrogram(const whirl_trajectory *tr, double dt, whirl_spectrogram **sg, whirl_error *err) {
  *sg = NULL;
  size_t n = tr->n_samples;
  if (n < 256 || tr->n_probes == 0) return WHIRL_OK;
  size_t seg = 64;
  while (seg * 2 <= n / 64 && seg < 65536) seg *= 2;
  double *x = malloc(n * sizeof *x);
  if (!x) return whirl_error_set(err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory");
  size_t w = 6 * tr->n_probes;
  for (size_t k = 0; k < n; k++) x[k] = tr->q[k * w + WHIRL_DOF_X] - tr->q_operating[WHIRL_DOF_X];
  whirl_status s = whirl_spectrogram_compute(x, tr->speed, n, tr->t[0], dt, seg, 0.5, WHIRL_WINDOW_HANN, 1, sg, err);
  free(x);
  return s;
}

typedef whirl_status (*tr_plot_fn)(const whirl_trajectory *, const char *, whirl_error *);

static int write_plots(const whirl_trajectory *tr, const whirl_spectrogram *sg, const char *path) {
  static const struct {
    const char *suffix;
    tr_plot_fn fn;
  } plots[] = {{"", whirl_trajectory_plot_envelope},
               {"_orbit", whirl_trajectory_plot_orbit},
               {"_speed", whirl_trajectory_plot_speed}};
  if (cli_make_parent(path)) return WHIRL_EXIT_FAIL;
  whirl_error err;
  /* spectrogram up to 2.5 times the highest spin frequency (1X and its
   * second harmonic; the whole band when the rotor does not spin) */
  double wmax = 0.0;
  for (size_t k = 0; k < tr->n_samples; k++) wmax = fmax(wmax, fabs(tr->speed[k]));
  double fmax = 2.5 * wmax / (2 * WHIRL_PI);
  size_t n_line = sizeof plots / sizeof plots[0];
  for (size_t i = 0; i < n_line + 2; i++) {
    int spectro = i >= n_line, by_speed = i == n_line + 1;
    if (spectro && !sg) break;
    if (by_speed && !(wmax > 0.0)) break; /* no waterfall without a spin */
    char *p = cli_with_suffix(path, !spectro ? plots[i].suffix : by_speed ? "_waterfall" : "_spectrogram");
    whirl_error_clear(&err);
    whirl_status s = !p ? WHIRL_ENOMEM
                     : spectro ? whirl_spectrogram_plot(sg, by_speed, fmax, 1e6, "µm", p, &err)
                               : plots[i].fn(tr, p, &err);
    free(p);
    if (s) return cli_fail(s, &err);
  }
  return WHIRL_EXIT_OK;
}

static int write_outputs(const char *dir, int mat, const whirl_trajectory *tr, const whirl_spectrogram *sg,
                         double t_from) {
  whirl_error err;
  whirl_error_clear(&err);
  if (whirl_mkdir_p(dir, &err) != WHIRL_OK) {
    cli_report(&err);
    return WHIRL_EXIT_FAIL;
  }
  char *json = NULL, *csv = cli_join_path(dir, "transient.csv"), *js = cli_join_path(dir, "summary.json");
  char *sgp = cli_join_path(dir, "spectrogram.csv"), *matp = cli_join_path(dir, "transient.mat");
  whirl_status s = !csv || !js || !sgp || !matp ? WHIRL_ENOMEM : WHIRL_OK;
  if (!s) s = whirl_trajectory_write_csv(tr, csv, &err);
  if (!s && mat) s = whirl_trajectory_write_mat(tr, matp, &err);
  if (!s && sg) s = whirl_spectrogram_write_csv(sg, sgp, &err);
  if (!s) s = whirl_trajectory_summary_json(tr, t_from, &json, &err);
  if (!s) s = whirl_write_file_atomic(js, json, strlen(json), &err);
  free(json);
  free(csv);
  free(js);
  free(sgp);
  free(matp);
  return s ? cli_fail(s, &err) : WHIRL_EXIT_OK;
}

static void print_summary(const char *path, const whirl_trajectory *tr, double t_from, double wall) {
  const whirl_transient_stats *st = &tr->stats;
  size_t last = tr->n_samples - 1;
  printf("whirl transient: %s%s, t = %.6g .. %.6g s, %zu samples, speed %.6g -> %.6g rad/s\n", path,
         tr->linearized ? " (linearised)" : "", tr->t[0], tr->t[last], tr->n_samples, tr->speed[0], tr->speed[last]);
  printf("IDA: %zu equations (%zu massless DOFs), %s linear solver, rtol %.1e: %ld steps, %ld residual evals, "
         "%ld Jacobian evals, %ld linear setups, %ld Newton iterations (%ld failures), %ld error test failures, "
         "%ld root evals; %.3g s\n",
         st->n_eq, st->n_massless, st->ls == WHIRL_TRANSIENT_LS_KLU ? "KLU" : "dense", st->rtol, st->n_steps,
         st->n_res_evals, st->n_jac_evals, st->n_lin_setups, st->n_nonlin_iters, st->n_nonlin_fails, st->n_err_fails,
         st->n_root_evals, wall);
  for (size_t p = 0; p < tr->n_probes; p++) {
    double tp, sp, rp;
    whirl_error err;
    if (whirl_trajectory_peak(tr, p, t_from, &tp, &sp, &rp, &err)) continue;
    char name[48];
    if (tr->probe_label[p] == WHIRL_NODE_GENERATED) snprintf(name, sizeof name, "z = %.4g m", tr->probe_z[p]);
    else snprintf(name, sizeof name, "node %ld", tr->probe_label[p]);
    printf("%s: largest radial vibration after %.4g s: %.4g mm at t = %.6g s, speed %.6g rad/s\n", name, t_from,
           1e3 * rp, tp, sp);
  }
  if (tr->event.kind != WHIRL_EVENT_NONE) printf("event: %s\n", tr->event.message);
}

static int run_transient(const cli_command *cmd, const cli_args *args) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl transient %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  const char *path = args->positional[0], *v;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_transient_opts o = whirl_transient_opts_default();
  int r = cli_time_option(cmd, args, "t-end", &o.t_end);
  if (r > 0) fprintf(stderr, "whirl transient: --t-end is required (e.g. --t-end 300s)\n");
  if (r) return WHIRL_EXIT_USAGE;
  o.dt_out = fmin(1e-3, o.t_end / 1000);
  if (cli_time_option(cmd, args, "dt-out", &o.dt_out) < 0) return WHIRL_EXIT_USAGE;
  if ((v = cli_get(cmd, args, "speed0")) && whirl_parse_speed(v, &o.speed0, &err) != WHIRL_OK) {
    fprintf(stderr, "whirl transient: --speed0: %s\n", err.message);
    return WHIRL_EXIT_USAGE;
  }
  const int have_speed0 = v != NULL;
  const double cli_speed0 = o.speed0;
  if (cli_get(cmd, args, "constant-speed")) o.spin = WHIRL_SPIN_PRESCRIBED;
  o.linearize = cli_get(cmd, args, "linear") != NULL;
  static const char *const ls_names[] = {"auto", "dense", "klu", NULL};
  static const whirl_transient_ls solvers[] = {WHIRL_TRANSIENT_LS_AUTO, WHIRL_TRANSIENT_LS_DENSE, WHIRL_TRANSIENT_LS_KLU};
  int ls = -1;
  if (cli_keyword(cmd, args, "method", ls_names, &ls)) return WHIRL_EXIT_USAGE;
  if (ls >= 0) o.ls = solvers[ls];
  if ((v = cli_get(cmd, args, "rtol"))) {
    char *end = NULL;
    o.rtol = strtod(v, &end);
    if (end == v || *end || !(o.rtol > 0.0 && o.rtol < 0.1)) {
      fprintf(stderr, "whirl transient: --rtol: expected a number in (0, 0.1), got '%s'\n", v);
      return WHIRL_EXIT_USAGE;
    }
  }
  if ((v = cli_get(cmd, args, "max-order"))) {
    char *end = NULL;
    long k = strtol(v, &end, 10);
    if (end == v || *end || k < 1 || k > 5) {
      fprintf(stderr, "whirl transient: --max-order: expected 1..5, got '%s'\n", v);
      return WHIRL_EXIT_USAGE;
    }
    o.max_order = (int)k;
  }
  if ((v = cli_get(cmd, args, "rayleigh-beta"))) {
    int r2 = cli_parse_time(v, &o.rayleigh_beta);
    if (r2 || !(o.rayleigh_beta >= 0.0)) {
      fprintf(stderr, "whirl transient: --rayleigh-beta: expected a time with unit (1us, 0.5ms), got '%s'\n", v);
      return WHIRL_EXIT_USAGE;
    }
  }
  double table_tol;
  if (parse_magnet_table(cli_get(cmd, args, "magnet-table"), &table_tol)) return WHIRL_EXIT_USAGE;
  const char *out = cli_get(cmd, args, "out");
  torque_set ts = {0};
  int rc = WHIRL_EXIT_OK;
  if ((v = cli_get(cmd, args, "torque")) && (rc = parse_torques(v, &ts))) {
    torque_set_free(&ts);
    return rc;
  }
  o.torques = ts.t;
  o.n_torques = ts.n;

  whirl_model *model = NULL;
  whirl_system *sys = NULL;
  whirl_trajectory *tr = NULL;
  whirl_spectrogram *sg = NULL;
  whirl_transient_model_loads *mloads = NULL;
  size_t *probes = NULL, n_probes = 0;
  double *off = NULL;
  if ((rc = cli_load_system(path, &model, &sys))) goto done;
  if (table_tol > 0.0 && !o.linearize) use_magnet_tables(sys, table_tol, cli_get(cmd, args, "quiet") != NULL, path);
  off = calloc(sys->n_full, sizeof *off);
  if (!off) {
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  /* the model's unbalances, harmonic loads, base motion and operating speed;
   * the command line overrides the speed (before the offsets, which push the
   * rotor about its operating point at speed0) */
  if (whirl_transient_opts_from_model(model, sys, &o, &mloads, &err) != WHIRL_OK) {
    if (!err.file[0] && err.line > 0) snprintf(err.file, sizeof err.file, "%s", path);
    cli_report(&err);
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  if (have_speed0) o.speed0 = cli_speed0;
  if ((v = cli_get(cmd, args, "offset")) && (rc = parse_offsets(v, model, sys, o.speed0, off))) goto done;
  rc = (v = cli_get(cmd, args, "probe")) ? cli_parse_probes(cmd, v, model, "the model", &probes, &n_probes)
                                         : cli_unbalance_probes(model, 1, &probes, &n_probes);
  if (rc) goto done;
  o.q_offset = off;
  o.probes = probes;
  o.n_probes = n_probes;
  progress_ctx pc = {cli_show_progress(cmd, args), -1};
  o.progress = progress;
  o.progress_ctx = &pc;
  if (o.linearize && sys->n_nl == 0 && !cli_get(cmd, args, "quiet"))
    fprintf(stderr, "whirl transient: note: --linear: the model has no nonlinear elements, it is linear already\n");

  whirl_status s = whirl_transient_solve(sys, &o, &tr, &err);
  if (pc.on && pc.last_pct >= 0 && pc.last_pct < 100) fputc('\n', stderr);
  if (s) {
    if (!err.file[0] && err.line > 0) snprintf(err.file, sizeof err.file, "%s", path);
    cli_report(&err);
    if (tr)
      fprintf(stderr, "whirl transient: stopped at t = %.6g s after %ld steps; nothing written\n",
              tr->t[tr->n_samples - 1], tr->stats.n_steps);
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  double t_from = tr->t[0] + 0.1 * (tr->t[tr->n_samples - 1] - tr->t[0]); /* past the initial transient */
  if ((out || cli_get(cmd, args, "svg") || cli_get(cmd, args, "png")) &&
      make_spectrogram(tr, o.dt_out, &sg, &err) != WHIRL_OK) {
    cli_report(&err);
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  /* MAT file as well when the CSV would be large */
  int want_mat = (double)tr->n_samples * (3.0 + 6.0 * (double)tr->n_probes) > TRANSIENT_MAT_VALUES;
  if (out && (rc = write_outputs(out, want_mat, tr, sg, t_from))) goto done;
  if ((v = cli_get(cmd, args, "svg")) && (rc = write_plots(tr, sg, v))) goto done;
  if ((v = cli_get(cmd, args, "png")) && (rc = write_plots(tr, sg, v))) goto done;
  print_summary(path, tr, t_from, tr->stats.seconds);
  report_table_fallbacks(sys, path);
  if (tr->event.kind == WHIRL_EVENT_ELEMENT) {
    char pos[64] = "";
    if (tr->event.pos.line > 0) snprintf(pos, sizeof pos, "%s:%d:%d: ", path, tr->event.pos.line, tr->event.pos.col);
    fprintf(stderr, "whirl transient: %swarning: stopped by %s of %s at t = %.6g s (%.6g rad/s); results up to "
                    "then are written\n",
            pos, tr->event.what, tr->event.type, tr->event.t, tr->event.speed);
    rc = TRANSIENT_EXIT_EVENT;
  }
done:
  whirl_transient_model_loads_free(mloads);
  whirl_spectrogram_free(sg);
  whirl_trajectory_free(tr);
  free(probes);
  free(off);
  torque_set_free(&ts);
  whirl_system_free(sys);
  whirl_model_free(model);
  return rc;
}

const cli_command cli_cmd_transient = {
    "transient",
    "MODEL --t-end 300s [--dt-out 1ms] [--speed0 314rad/s] [--torque const:0.001,viscous:6e-5] "
    "[--constant-speed] [--offset NODE:x:5e-4] [--probe NODE,...] [--linear] [--method auto|dense|klu] "
    "[--rtol 1e-6] [--max-order N] [--rayleigh-beta 1us] [--magnet-table 1e-6|off] [--out DIR] [--svg FILE] "
    "[--png FILE] [--quiet]",
    "time integration (IDA) with nonlinear elements, unbalance and spin torques: run-downs, run-ups",
    "Integrates M q'' + (C + Ω G) q' + K q = f_static + f_nl + f_unbalance + the model's\n"
    "harmonic loads and base motion, with the spin angle and speed as states (Jp Ω' =\n"
    "drive - resisting torques, plus the unbalance reaction), from the static operating\n"
    "point at speed0 plus --offset, until --t-end.  An offset\n"
    "NODE:x:V starts the rotor as if pushed at NODE until it moved by V (the static\n"
    "deflection under a point load of the system linearised at the operating point\n"
    "at speed0, so a flexible shaft starts smooth and oil films push back with their\n"
    "stiffness at that speed); all:x:V\n"
    "translates every node by V.  A free\n"
    "spin-down stops when the speed reaches 0.  --linear integrates the model with its\n"
    "nonlinear elements linearised at the operating point and speed0 (same file, for\n"
    "the linear vs nonlinear comparison).  Magnet stacks take their force from a\n"
    "table over the working envelope (--magnet-table: error bound, or off).  --out\n"
    "DIR writes transient.csv (time, spin angle, speed, the 6 DOFs of each probe\n"
    "node, SI units, columns named n<id>_x [m]), summary.json (event, solver statistics, per probe the largest radial vibration\n"
    "after the first 10 % of the run, with its time and speed: the resonance passage of\n"
    "a run-down) and spectrogram.csv (x vibration of the first probe, Hann window, 0-pk\n"
    "amplitudes, with the mean speed per segment), and for runs of more than 2e6 values\n"
    "transient.mat (MATLAB level 5: t, phi, speed, q, probe_label, ...).  Exit\n"
    "status: 0 ran to --t-end or the rotor stopped, 1 failed (bad model, integrator\n"
    "failure; nothing written), 2 bad command line, 3 stopped by an element event\n"
    "(contact, film rupture; reported with the element's file:line:col, results up to\n"
    "the event written).",
    transient_options,
    run_transient};
