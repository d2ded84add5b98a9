/* `whirl campbell`: Campbell diagram over a speed sweep — tracked branches,
 * critical speeds, veerings and crossings, stability map. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli/cli_impl.h"
#include "whirl/campbell.h"
#include "whirl/units.h"

static const cli_option campbell_options[] = {
    {"speeds", 1, "speed sweep: START:STOP:COUNT (0:12000rpm:121) or a list (1000rpm,2000rpm); required"},
    {"modes", 1, "number of branches: the N lowest modes (by |eigenvalue|) at each speed (default 10)"},
    {"orders", 1, "excitation orders for critical speeds and the dashed lines, comma-separated (default 1)"},
    {"backward", 0, "also report critical speeds of backward-whirling branches"},
    {"filter-type", 1, "keep branches of these types: lateral,axial,torsional,rigid (default all but rigid)"},
    {"fmin", 1, "keep branches with a frequency above this somewhere, with unit: 10Hz, 600rpm"},
    {"fmax", 1, "keep branches with a frequency below this somewhere (also the plot's top), e.g. 500Hz"},
    {"logdec-max", 1, "keep branches whose log decrement falls to this or below somewhere (poorly damped)"},
    {"color", 1, "branch colours in plots: whirl (forward/backward/mixed, default), logdec or zeta"},
    {"method", 1, "eigensolver per speed: auto (default), dense or sparse"},
    {"solver", 1, "sweep solver: auto (default: reduced for large models), full (every speed by the eigensolver) or reduced (certified reduced basis)"},
    {"json", 0, "print the results as JSON on stdout instead of a table"},
    {"csv", 1, "write one row per speed, three columns per branch, to FILE"},
    {"svg", 1, "write the Campbell diagram and stability map to FILE (SVG)"},
    {"png", 1, "the same plot as PNG"},
    {"quiet", 0, "no progress output"},
    {NULL, 0, NULL}};

#define MAX_ORDERS 16

/* "1,2,0.5" -> orders; 0 on success. */
static int parse_orders(const char *text, double *orders, size_t *n) {
  *n = 0;
  const char *p = text;
  for (;;) {
    char *end = NULL;
    errno = 0;
    double v = strtod(p, &end);
    if (end == p || errno || !isfinite(v) || !(v > 0.0) || (*end != ',' && *end != '\0') || *n == MAX_ORDERS)
      return -1;
    orders[(*n)++] = v;
    if (*end == '\0') return 0;
    p = end + 1;
  }
}

/* "lateral,axial" -> type mask bits; 0 on error. */
static unsigned parse_types(const char *text) {
  static const whirl_mode_type all[4] = {WHIRL_MODE_LATERAL, WHIRL_MODE_AXIAL, WHIRL_MODE_TORSIONAL,
                                         WHIRL_MODE_RIGID};
  unsigned mask = 0;
  const char *p = text;
  for (;;) {
    size_t len = strcspn(p, ",");
    int found = 0;
    for (int t = 0; t < 4; t++) {
      const char *name = whirl_mode_type_name(all[t]);
      if (len == strlen(name) && strncasecmp(p, name, len) == 0) {
        mask |= 1u << all[t];
        found = 1;
      }
    }
    if (!found) return 0;
    if (p[len] == '\0') return mask;
    p += len + 1;
  }
}

/* A frequency with unit: "500Hz" (cycles per second), "30000rpm" (cycles
 * per minute), "3141rad/s"; returned in Hz. */
static int parse_freq(const char *text, double *hz, whirl_error *err) {
  double w;
  if (whirl_parse_speed(text, &w, err) != WHIRL_OK) return -1;
  *hz = w / (2.0 * WHIRL_PI);
  return 0;
}

typedef struct progress_ctx {
  int on;      /* stderr is a terminal and --quiet was not given */
  int printed; /* a progress line is on the screen */
} progress_ctx;

/* "\r..." updates of one line; refinement rounds raise the total. */
static void progress(void *ctx, size_t done, size_t total) {
  progress_ctx *pc = ctx;
  if (!pc->on) return;
  fprintf(stderr, "\rwhirl campbell: %zu/%zu speeds solved (%3.0f%%)", done, total,
          100.0 * (double)done / (double)(total ? total : 1));
  pc->printed = 1;
}

static void print_table(const char *path, const whirl_campbell *c, const unsigned char *keep,
                        const whirl_campbell_critical *cr, size_t ncr) {
  const whirl_campbell_stats *st = &c->stats;
  printf("whirl campbell: %s, %zu speeds %.6g..%.6g rpm (%zu requested, %zu inserted), %zu live DOF, %s\n",
         path, c->n_speeds, c->speed[0] / WHIRL_RPM_TO_RAD_S, c->speed[c->n_speeds - 1] / WHIRL_RPM_TO_RAD_S,
         st->n_user, st->n_inserted, st->n_dof, st->method == WHIRL_MODAL_SPARSE ? "sparse (ARPACK)" : "dense (LAPACK)");
  if (st->solver == WHIRL_CAMPBELL_SOLVER_REDUCED)
    printf("reduced basis: %zu vectors from %zu full solves, %zu reduced solves (%zu rejected), "
           "largest error estimate %.2g of |lambda|\n",
           st->basis_dim, st->n_full_solves, st->n_reduced_solves, st->n_rejected, st->cert_max);
  long *idx = malloc((c->n_branches ? c->n_branches : 1) * sizeof *idx);
  if (!idx) return;
  long m = 0;
  for (size_t b = 0; b < c->n_branches; b++) idx[b] = keep[b] ? m++ : -1;
  printf("%5s %10s %14s %14s %10s %10s\n", "mode", "type", "f first [Hz]", "f last [Hz]", "min logdec", "whirl");
  for (size_t b = 0; b < c->n_branches; b++) {
    if (idx[b] < 0) continue;
    double f0 = NAN, f1 = NAN, dmin = HUGE_VAL;
    whirl_whirl_dir w = WHIRL_WHIRL_NONE;
    for (size_t k = 0; k < c->n_speeds; k++) {
      const whirl_campbell_point *p = whirl_campbell_at(c, b, k);
      if (isnan(p->freq_hz)) continue;
      if (isnan(f0)) f0 = p->freq_hz;
      f1 = p->freq_hz;
      w = p->whirl;
      if (p->logdec < dmin) dmin = p->logdec;
    }
    /* four decimals as in whirl modal's table: an undamped model's round-off
     * (|δ| ~ 1e-14) prints as 0.0000, never as -6e-15 */
    printf("%5ld %10s %14.6g %14.6g %10.4f %10s\n", idx[b], whirl_mode_type_name(whirl_campbell_branch_type(c, b)),
           f0, f1, cli_tidy(dmin, 1e-4), whirl_whirl_name(w));
  }
  if (ncr == 0) printf("no critical speeds in the range\n");
  else printf("critical speeds (intersections with the excitation lines):\n");
  for (size_t i = 0; i < ncr; i++)
    printf("  %12.6g rpm  %10.6g rad/s  %gX  mode %ld  %s %s%s\n", cr[i].speed / WHIRL_RPM_TO_RAD_S, cr[i].speed,
           cr[i].order, idx[cr[i].mode], whirl_whirl_name(cr[i].whirl), whirl_mode_type_name(cr[i].type),
           cr[i].outside_bearing_data ? "  (outside the bearing data: end values held)" : "");
  for (size_t i = 0; i < c->n_veerings; i++) {
    const whirl_campbell_veering *v = &c->veering[i];
    if (idx[v->mode[0]] < 0 || idx[v->mode[1]] < 0) continue;
    printf("veering: modes %ld and %ld at %.6g rpm, minimum gap %.4g Hz at %.6g Hz\n", idx[v->mode[0]],
           idx[v->mode[1]], v->speed / WHIRL_RPM_TO_RAD_S, v->gap_hz, v->freq_hz);
  }
  for (size_t i = 0; i < c->n_crossings; i++) {
    const whirl_campbell_crossing *x = &c->crossing[i];
    if (idx[x->mode[0]] < 0 || idx[x->mode[1]] < 0) continue;
    printf("crossing: modes %ld and %ld at %.6g rpm, %.6g Hz\n", idx[x->mode[0]], idx[x->mode[1]],
           x->speed / WHIRL_RPM_TO_RAD_S, x->freq_hz);
  }
  if (st->n_unresolved)
    printf("warning: %zu intervals stayed ambiguous at the refinement limit; refine --speeds there\n",
           st->n_unresolved);
  free(idx);
}

/* .svg / .png path check for the plot options. */
static int has_ext(const char *path, const char *ext) {
  size_t n = strlen(path), e = strlen(ext);
  return n > e && strcasecmp(path + n - e, ext) == 0;
}

static int run_campbell(const cli_command *cmd, const cli_args *args) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl campbell %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  const char *path = args->positional[0], *v;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_campbell_opts o;
  whirl_campbell_opts_default(&o);
  whirl_campbell_filter filt;
  whirl_campbell_filter_default(&filt);
  whirl_campbell_plot_opts po = {.color = WHIRL_CAMPBELL_COLOR_WHIRL};
  double orders[MAX_ORDERS] = {1.0}, *speeds = NULL;
  size_t n_orders = 1, n_speeds = 0;
  int rc = WHIRL_EXIT_USAGE;
  const char *svg = cli_get(cmd, args, "svg"), *png = cli_get(cmd, args, "png");

  int r = cli_speeds_option(cmd, args, "speeds", &speeds, &n_speeds);
  if (r > 0) fprintf(stderr, "whirl campbell: --speeds is required (e.g. --speeds 0:12000rpm:121)\n");
  if (r) return WHIRL_EXIT_USAGE;
  if (!cli_increasing(speeds, n_speeds)) {
    fprintf(stderr, "whirl campbell: --speeds: the speeds must increase ('%s')\n", cli_get(cmd, args, "speeds"));
    goto done_args;
  }
  if ((v = cli_get(cmd, args, "modes")) && !(o.n_modes = (size_t)cli_parse_count(v, 10000))) {
    fprintf(stderr, "whirl campbell: --modes: expected a positive integer, got '%s'\n", v);
    goto done_args;
  }
  if ((v = cli_get(cmd, args, "orders")) && parse_orders(v, orders, &n_orders)) {
    fprintf(stderr, "whirl campbell: --orders: expected up to %d positive numbers separated by commas, got '%s'\n",
            MAX_ORDERS, v);
    goto done_args;
  }
  if ((v = cli_get(cmd, args, "filter-type")) && !(filt.type_mask = parse_types(v))) {
    fprintf(stderr, "whirl campbell: --filter-type: expected lateral, axial, torsional or rigid (comma-separated), "
                    "got '%s'\n", v);
    goto done_args;
  }
  if ((v = cli_get(cmd, args, "fmin")) && parse_freq(v, &filt.fmin_hz, &err)) {
    fprintf(stderr, "whirl campbell: --fmin: %s\n", err.message);
    goto done_args;
  }
  if ((v = cli_get(cmd, args, "fmax")) && (parse_freq(v, &filt.fmax_hz, &err) || !(filt.fmax_hz > filt.fmin_hz))) {
    fprintf(stderr, "whirl campbell: --fmax: %s\n", err.code ? err.message : "must be above --fmin (and 0)");
    goto done_args;
  }
  if ((v = cli_get(cmd, args, "logdec-max"))) {
    char *end = NULL;
    errno = 0;
    filt.logdec_max = strtod(v, &end);
    if (end == v || *end != '\0' || errno || !isfinite(filt.logdec_max)) {
      fprintf(stderr, "whirl campbell: --logdec-max: expected a number, got '%s'\n", v);
      goto done_args;
    }
  }
  static const char *const color_names[] = {"whirl", "logdec", "zeta", NULL};
  static const whirl_campbell_color colors[] = {WHIRL_CAMPBELL_COLOR_WHIRL, WHIRL_CAMPBELL_COLOR_LOGDEC,
                                                WHIRL_CAMPBELL_COLOR_ZETA};
  static const char *const solver_names[] = {"auto", "full", "reduced", NULL};
  static const whirl_campbell_solver solvers[] = {WHIRL_CAMPBELL_SOLVER_AUTO, WHIRL_CAMPBELL_SOLVER_FULL,
                                                  WHIRL_CAMPBELL_SOLVER_REDUCED};
  int color = -1, solver = -1;
  if (cli_keyword(cmd, args, "color", color_names, &color) || cli_modal_method_option(cmd, args, &o.method) ||
      cli_keyword(cmd, args, "solver", solver_names, &solver))
    goto done_args;
  if (color >= 0) po.color = colors[color];
  if (solver >= 0) o.solver = solvers[solver];
  if ((svg && !has_ext(svg, ".svg")) || (png && !has_ext(png, ".png"))) {
    fprintf(stderr, "whirl campbell: --svg needs a FILE.svg and --png a FILE.png\n");
    goto done_args;
  }
  rc = WHIRL_EXIT_OK;
done_args:
  if (rc) {
    free(speeds);
    return rc;
  }

  unsigned whirl_mask = (1u << WHIRL_WHIRL_FORWARD) | (1u << WHIRL_WHIRL_MIXED);
  if (cli_get(cmd, args, "backward")) whirl_mask |= 1u << WHIRL_WHIRL_BACKWARD;
  whirl_model *model = NULL;
  whirl_system *sys = NULL;
  whirl_campbell *c = NULL;
  whirl_campbell_critical *cr = NULL;
  unsigned char *keep = NULL;
  size_t ncr = 0;
  char *json = NULL, *csv = NULL;
  if ((rc = cli_load_system(path, &model, &sys))) goto done;
  /* magnet stacks and other nonlinear elements: linearised at the static
   * operating point, as for `whirl modal` */
  if ((rc = cli_linearize(path, &sys, cli_operating_speed(model), NULL, cli_get(cmd, args, "quiet") != NULL))) goto done;
  progress_ctx pc = {cli_show_progress(cmd, args), 0};
  o.speeds = speeds;
  o.n_speeds = n_speeds;
  o.orders = orders;
  o.n_orders = n_orders;
  o.polish_whirl = whirl_mask;
  o.progress = progress;
  o.progress_ctx = &pc;
  whirl_status solved = whirl_campbell_solve(sys, &o, &c, &err);
  if (pc.printed) fputc('\n', stderr);
  if (solved != WHIRL_OK) goto fail;
  if (!(keep = malloc(c->n_branches ? c->n_branches : 1))) {
    whirl_error_set(&err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory");
    goto fail;
  }
  whirl_campbell_select(c, &filt, keep);
  if (whirl_campbell_critical_speeds(c, orders, n_orders, whirl_mask, keep, 0.0, 0.0, &cr, &ncr, &err)) goto fail;
  whirl_campbell_view view = {.keep = keep, .critical = cr, .n_critical = ncr, .orders = orders, .n_orders = n_orders};
  po.title = model->title;
  if (isfinite(filt.fmax_hz)) po.fmax_hz = filt.fmax_hz;
  int want_json = cli_get(cmd, args, "json") != NULL;
  const char *csv_path = cli_get(cmd, args, "csv");
  if (want_json && whirl_campbell_to_json(c, &view, &json, &err) != WHIRL_OK) goto fail;
  if (csv_path && whirl_campbell_to_csv(c, &view, &csv, &err) != WHIRL_OK) goto fail;
  if (csv_path && (rc = cli_emit(csv_path, csv))) goto done;
  if (svg && whirl_campbell_plot(c, &view, &po, svg, &err) != WHIRL_OK) goto fail;
  if (png && whirl_campbell_plot(c, &view, &po, png, &err) != WHIRL_OK) goto fail;
  if (want_json) rc = cli_emit(NULL, json);
  else print_table(path, c, keep, cr, ncr);
  goto done;
fail:
  cli_report(&err);
  rc = WHIRL_EXIT_FAIL;
done:
  free(json);
  free(csv);
  free(cr);
  free(keep);
  free(speeds);
  whirl_campbell_free(c);
  whirl_system_free(sys);
  whirl_model_free(model);
  return rc;
}

const cli_command cli_cmd_campbell = {
    "campbell",
    "MODEL --speeds 0:12000rpm:121 [--modes N] [--orders 1,2,0.5] [--backward] [--filter-type lateral,...] "
    "[--fmin F] [--fmax F] [--logdec-max D] [--color whirl|logdec|zeta] [--json] [--csv FILE] [--svg FILE] "
    "[--png FILE]",
    "Campbell diagram: tracked modes against speed, critical speeds, veerings, stability",
    "Solves the modes at every speed (in parallel), tracks each mode from speed to speed by\n"
    "the modal assurance criterion of its shape (not by sorting frequencies), and bisects the\n"
    "speed interval where the match is ambiguous, so branches keep their identity where they\n"
    "cross and where they veer (approach and repel while their shapes exchange).  Reports per\n"
    "branch and speed the damped natural frequency, log decrement, damping ratio, whirl\n"
    "direction and type; critical speeds where the excitation lines n x speed meet the\n"
    "forward and mixed branches (and backward ones with --backward), within the computed\n"
    "range; each veering (modes, speed, minimum gap) and crossing.  Speeds at which the\n"
    "program re-solved are marked \"inserted\".  With --json, stdout is {\"speeds_rad_s\",\n"
    "\"inserted\", \"modes\": [{\"freq_hz\", \"logdec\", \"zeta\", \"whirl\", \"type\"}, ...],\n"
    "\"critical_speeds\": [{\"speed_rad_s\", \"speed_rpm\", \"mode\", \"order\", \"whirl\", \"type\"}],\n"
    "\"veerings\": [{\"modes\", \"speed_rad_s\", \"gap_hz\"}], \"crossings\": [...], \"stats\"};\n"
    "absent values (a branch outside the solved modes at that speed, an overdamped log\n"
    "decrement) are null.  See docs/campbell.md.",
    campbell_options,
    run_campbell};
