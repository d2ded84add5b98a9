/* `whirl report`: the design-review page.  Runs the analyses (operating
 * point and linearisation, modes, Campbell diagram, unbalance response,
 * magnet bearings) and hands the results to the HTML writer
 * (include/whirl/report.h), which never solves.  Sections that cannot be
 * computed (no unbalance, no speed range) are skipped with the reason shown
 * on the page. */
#include <stdarg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_impl.h"
#include "whirl/campbell.h"
#include "whirl/io.h"
#include "whirl/magnet.h"
#include "whirl/modal.h"
#include "whirl/report.h"
#include "whirl/response.h"
#include "whirl/units.h"

static const cli_option report_options[] = {
    {"out", 1, "directory for report.html (created if needed; default: the current directory)"},
    {"speeds", 1, "Campbell sweep START:STOP:COUNT (default 0 to 1.5 x the top operating speed, 61 speeds)"},
    {"response-speeds", 1, "unbalance-response sweep START:STOP:COUNT (default: the Campbell range, 301 speeds)"},
    {"operating", 1, "operating speed range MIN:MAX for the API 684 margins (default: the model's operating section)"},
    {"speed", 1, "speed of the modal table and mode shapes (default: operating.speed, else the range's middle, else 0)"},
    {"modes", 1, "modes in the table and Campbell branches (default 8)"},
    {"quiet", 0, "no progress output"},
    {NULL, 0, NULL}};

#define DEFAULT_MODES 8
#define DEFAULT_CAMPBELL_COUNT 61
#define DEFAULT_RESPONSE_COUNT 301
#define SPEED_RANGE_FACTOR 1.5 /* default sweeps end at 1.5 x the top operating speed: above the
                                  largest API 684 margin (26 %) with room to see the next mode */

typedef struct progress_ctx {
  int on, printed;
} progress_ctx;

static void say(const progress_ctx *pc, const char *what) {
  if (pc->on) fprintf(stderr, "whirl report: %s\n", what);
}

static void campbell_progress(void *ctx, size_t done, size_t total) {
  progress_ctx *pc = ctx;
  if (!pc->on) return;
  fprintf(stderr, "\rwhirl report: Campbell %zu/%zu speeds solved", done, total);
  pc->printed = 1;
}

static void response_progress(size_t done, size_t total, void *ctx) {
  progress_ctx *pc = ctx;
  if (!pc->on) return;
  fprintf(stderr, "\rwhirl report: unbalance response %zu/%zu speeds", done, total);
  pc->printed = 1;
}

static void end_line(progress_ctx *pc) {
  if (pc->printed) fputc('\n', stderr);
  pc->printed = 0;
}

/* n evenly spaced speeds over [a, b] (malloc'd). */
static double *linspace(double a, double b, size_t n) {
  double *v = malloc(n * sizeof *v);
  if (!v) return NULL;
  for (size_t k = 0; k < n; k++) v[k] = n == 1 ? a : a + (b - a) * (double)k / (double)(n - 1);
  return v;
}

/* Magnet bearing at the operating point q (full DOFs), as `whirl magnets` reports it. */
static whirl_status magnet_at(const whirl_model *md, const double *q, size_t b, whirl_report_magnet *rep,
                              whirl_error *err) {
  const whirl_magnet_bearing *mb = &md->magnet_bearings[b];
  whirl_magnet_stack_spec spec = {.rotor = {mb->rotor_od, mb->rotor_id, mb->rotor_h},
                                  .stator = {mb->stator_od, mb->stator_id, mb->stator_h},
                                  .n_rings = mb->rings, .spacing = mb->spacing, .Br = mb->Br,
                                  .alternating = mb->alternating, .offset = mb->offset, .rel_tol = mb->tol};
  spec.model = mb->ring_model == WHIRL_RING_SQUARE ? whirl_magnet_ring_square : whirl_magnet_ring_circular;
  double u[3];
  for (int d = 0; d < 3; d++) {
    u[d] = q ? q[6 * mb->node + (size_t)d] : 0.0;
    if (q && mb->to != WHIRL_GROUND) u[d] -= q[6 * (size_t)mb->to + (size_t)d];
  }
  whirl_magnet_eval ev;
  whirl_status s = whirl_magnet_stack_eval(&spec, u, WHIRL_MAGNET_STIFFNESS, &ev, err);
  if (s) return s;
  rep->node = md->nodes[mb->node].id;
  rep->rings = mb->rings;
  rep->offset = mb->offset + u[2];
  rep->ring_model = whirl_magnet_ring_model_name(spec.model);
  memcpy(rep->f, ev.f, sizeof rep->f);
  memcpy(rep->K, ev.K, sizeof rep->K);
  return WHIRL_OK;
}

/* Settings table entries own their value strings. */
#define MAX_SETTINGS 16
typedef struct settings {
  whirl_report_setting s[MAX_SETTINGS];
  char *owned[MAX_SETTINGS];
  size_t n;
} settings;

static void setting(settings *st, const char *key, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void setting(settings *st, const char *key, const char *fmt, ...) {
  if (st->n == MAX_SETTINGS) return;
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  char *v = strdup(buf);
  if (!v) return;
  st->owned[st->n] = v;
  st->s[st->n].key = key;
  st->s[st->n].value = v;
  st->n++;
}

static void sweep_text(char *buf, size_t n, const double *v, size_t count) {
  snprintf(buf, n, "%.6g to %.6g rpm, %zu speeds", v[0] / WHIRL_RPM_TO_RAD_S, v[count - 1] / WHIRL_RPM_TO_RAD_S, count);
}

static int run_report(const cli_command *cmd, const cli_args *args) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl report %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  const char *path = args->positional[0], *v;
  const char *outdir = cli_get(cmd, args, "out");
  if (!outdir || !*outdir) outdir = ".";
  whirl_error err;
  whirl_error_clear(&err);
  int quiet = cli_get(cmd, args, "quiet") != NULL;
  double *cspeeds = NULL, *rspeeds = NULL, modal_speed = NAN;
  size_t n_cspeeds = 0, n_rspeeds = 0, n_modes = DEFAULT_MODES;
  whirl_operating_range op = {0, 0};
  int have_op = 0, rc = WHIRL_EXIT_USAGE;
  const char *op_source = NULL;

  /* ---- options (all checked before any work) ---- */
  int r = cli_speeds_option(cmd, args, "speeds", &cspeeds, &n_cspeeds);
  if (r < 0) goto done_args;
  if (r == 0 && !cli_increasing(cspeeds, n_cspeeds)) {
    fprintf(stderr, "whirl report: --speeds: the speeds must increase ('%s')\n", cli_get(cmd, args, "speeds"));
    goto done_args;
  }
  r = cli_speeds_option(cmd, args, "response-speeds", &rspeeds, &n_rspeeds);
  if (r < 0) goto done_args;
  if (r == 0 && (!cli_increasing(rspeeds, n_rspeeds) || n_rspeeds < 3)) {
    fprintf(stderr, "whirl report: --response-speeds: at least 3 increasing speeds are needed ('%s')\n",
            cli_get(cmd, args, "response-speeds"));
    goto done_args;
  }
  r = cli_operating_option(cmd, args, &op);
  if (r < 0) goto done_args;
  if (r == 0) {
    have_op = 1;
    op_source = "--operating";
  }
  if ((v = cli_get(cmd, args, "speed")) && whirl_parse_speed(v, &modal_speed, &err) != WHIRL_OK) {
    fprintf(stderr, "whirl report: --speed: %s\n", err.message);
    goto done_args;
  }
  if ((v = cli_get(cmd, args, "modes")) && !(n_modes = (size_t)cli_parse_count(v, 10000))) {
    fprintf(stderr, "whirl report: --modes: expected a positive integer, got '%s'\n", v);
    goto done_args;
  }
  rc = WHIRL_EXIT_OK;
done_args:
  if (rc) {
    free(cspeeds);
    free(rspeeds);
    return rc;
  }

  whirl_response_malloc_tune();
  progress_ctx pc = {cli_show_progress(cmd, args), 0};
  whirl_model *model = NULL;
  whirl_system *sys = NULL;
  whirl_modes *modes = NULL;
  whirl_campbell *camp = NULL;
  whirl_campbell_critical *cr = NULL;
  unsigned char *keep = NULL;
  whirl_response *resp = NULL;
  whirl_response_peaks peaks = {0};
  whirl_report_magnet *mags = NULL;
  double *q0 = NULL;
  size_t *probes = NULL, n_probes = 0, ncr = 0;
  char *html_path = NULL;
  settings st = {0};
  char modes_skip[768] = "", camp_skip[768] = "", resp_skip[768] = "", mag_skip[768] = "", note0[256] = "";
  const char *notes[2];
  size_t n_notes = 0;
  static const double orders[1] = {1.0};
  whirl_campbell_view view = {0};

  say(&pc, "loading the model");
  if ((rc = cli_load_system(path, &model, &sys))) goto done;
  /* operating range: the command line, else the model's operating section */
  if (!have_op && model->operating.present && model->operating.speed_max > 0.0 && model->operating.speed_min > 0.0) {
    op.min = model->operating.speed_min;
    op.max = model->operating.speed_max;
    have_op = 1;
    op_source = "model operating section";
  }
  if (isnan(modal_speed)) {
    modal_speed = cli_operating_speed(model);
    if (!(modal_speed > 0.0) && have_op) modal_speed = 0.5 * (op.min + op.max);
    if (!(modal_speed > 0.0)) modal_speed = 0.0;
  }
  double top = have_op ? op.max : modal_speed;
  if (!cspeeds) {
    if (top > 0.0) {
      n_cspeeds = DEFAULT_CAMPBELL_COUNT;
      if (!(cspeeds = linspace(0.0, SPEED_RANGE_FACTOR * top, n_cspeeds))) goto nomem;
    } else {
      snprintf(camp_skip, sizeof camp_skip,
               "no speed range: the model has no operating section and neither --speeds nor --operating was given");
    }
  }
  if (!rspeeds && cspeeds) {
    n_rspeeds = DEFAULT_RESPONSE_COUNT;
    if (!(rspeeds = linspace(cspeeds[0], cspeeds[n_cspeeds - 1], n_rspeeds))) goto nomem;
  }

  /* ---- operating point and linearisation (nonlinear elements) ---- */
  size_t n_nl = sys->n_nl;
  if (n_nl) say(&pc, "static operating point and linearisation");
  if ((rc = cli_linearize(path, &sys, modal_speed, &q0, quiet))) goto done;
  if (n_nl) {
    snprintf(note0, sizeof note0,
             "%zu nonlinear element%s (magnet stacks, oil films, ...) linearised at the static operating point at "
             "%.6g rpm; every linear analysis in this report uses that linearisation",
             n_nl, n_nl == 1 ? "" : "s", modal_speed / WHIRL_RPM_TO_RAD_S);
    notes[n_notes++] = note0;
  }

  /* ---- modes ---- */
  say(&pc, "modal analysis");
  whirl_modal_opts mo = {.speed = modal_speed, .n_modes = n_modes, .method = WHIRL_MODAL_AUTO};
  if (whirl_modal_solve(sys, &mo, &modes, &err) != WHIRL_OK) {
    snprintf(modes_skip, sizeof modes_skip, "the modal solver failed: %s", err.message);
    modes = NULL;
    whirl_error_clear(&err);
  }

  /* ---- Campbell ---- */
  if (cspeeds) {
    whirl_campbell_opts co;
    whirl_campbell_opts_default(&co);
    co.speeds = cspeeds;
    co.n_speeds = n_cspeeds;
    co.n_modes = n_modes;
    co.orders = orders;
    co.n_orders = 1;
    co.polish_whirl = (1u << WHIRL_WHIRL_FORWARD) | (1u << WHIRL_WHIRL_MIXED);
    co.progress = campbell_progress;
    co.progress_ctx = &pc;
    whirl_status s = whirl_campbell_solve(sys, &co, &camp, &err);
    end_line(&pc);
    if (s == WHIRL_OK) {
      whirl_campbell_filter filt;
      whirl_campbell_filter_default(&filt);
      if (!(keep = malloc(camp->n_branches ? camp->n_branches : 1))) goto nomem;
      whirl_campbell_select(camp, &filt, keep);
      if (whirl_campbell_critical_speeds(camp, orders, 1, co.polish_whirl, keep, 0.0, 0.0, &cr, &ncr, &err)) goto fail;
      view = (whirl_campbell_view){.keep = keep, .critical = cr, .n_critical = ncr, .orders = orders, .n_orders = 1};
    } else {
      snprintf(camp_skip, sizeof camp_skip, "the Campbell solver failed: %s", err.message);
      camp = NULL;
      whirl_error_clear(&err);
    }
  }

  /* ---- unbalance response ---- */
  if (model->n_unbalances == 0) {
    snprintf(resp_skip, sizeof resp_skip, "the model has no unbalance (add an 'unbalance:' entry)");
  } else if (!rspeeds) {
    snprintf(resp_skip, sizeof resp_skip, "no speed range: give --speeds, --response-speeds or --operating, or an "
                                          "operating section in the model");
  } else {
    if (cli_unbalance_probes(model, 0, &probes, &n_probes)) goto nomem;
    whirl_response_opts ro = {.speeds = rspeeds, .n_speeds = n_rspeeds, .probes = probes, .n_probes = n_probes,
                              .unbalances = model->unbalances, .n_unbalances = model->n_unbalances,
                              .method = WHIRL_RESPONSE_AUTO, .progress = response_progress, .progress_ctx = &pc};
    whirl_status s = whirl_response_solve(sys, &ro, &resp, &err);
    end_line(&pc);
    if (!s) s = whirl_response_peaks_find(resp, have_op ? &op : NULL, &peaks, &err);
    if (!s) s = whirl_response_refine(sys, &ro, resp, have_op ? &op : NULL, &peaks, &err);
    if (s) {
      snprintf(resp_skip, sizeof resp_skip, "the response solver failed: %s", err.message);
      whirl_response_free(resp);
      resp = NULL;
      whirl_response_peaks_free(&peaks);
      memset(&peaks, 0, sizeof peaks);
      whirl_error_clear(&err);
    }
  }

  /* ---- magnet bearings ---- */
  if (model->n_magnet_bearings) {
    say(&pc, "magnet bearings at the operating point");
    if (!(mags = calloc(model->n_magnet_bearings, sizeof *mags))) goto nomem;
    for (size_t b = 0; b < model->n_magnet_bearings; b++)
      if (magnet_at(model, q0, b, &mags[b], &err) != WHIRL_OK) {
        snprintf(mag_skip, sizeof mag_skip, "magnet bearing %zu could not be evaluated: %s", b + 1, err.message);
        free(mags);
        mags = NULL;
        whirl_error_clear(&err);
        break;
      }
  }

  /* ---- settings ---- */
  char buf[256];
  setting(&st, "model file", "%s", path);
  setting(&st, "modal speed", "%.6g rpm (%.6g rad/s)", modal_speed / WHIRL_RPM_TO_RAD_S, modal_speed);
  setting(&st, "modes / Campbell branches", "%zu (solver: automatic dense/sparse choice)", n_modes);
  if (cspeeds) {
    sweep_text(buf, sizeof buf, cspeeds, n_cspeeds);
    setting(&st, "Campbell speeds", "%s%s", buf, cli_get(cmd, args, "speeds") ? " (--speeds)" : " (default)");
    setting(&st, "excitation orders", "1X; critical speeds of forward and mixed branches");
  }
  if (rspeeds && resp) {
    sweep_text(buf, sizeof buf, rspeeds, n_rspeeds);
    setting(&st, "response speeds", "%s%s, refined at peaks", buf,
            cli_get(cmd, args, "response-speeds") ? " (--response-speeds)" : " (default)");
    setting(&st, "response probes", "the unbalance nodes");
  }
  if (have_op)
    setting(&st, "operating range", "%.6g to %.6g rpm (%s)", op.min / WHIRL_RPM_TO_RAD_S, op.max / WHIRL_RPM_TO_RAD_S,
            op_source);
  else
    setting(&st, "operating range", "none");
  setting(&st, "amplitude convention", "0-pk (zero to peak)");
  /* the command line as parsed (options in table order) */
  char cmdline[512];
  size_t used = (size_t)snprintf(cmdline, sizeof cmdline, "whirl report %s", path);
  for (int i = 0; cmd->options[i].name && used < sizeof cmdline; i++)
    if (args->value[i])
      used += (size_t)snprintf(cmdline + used, sizeof cmdline - used, " --%s%s%s", cmd->options[i].name,
                               cmd->options[i].takes_value ? " " : "", args->value[i]);
  setting(&st, "command", "%s", cmdline);

  /* ---- write ---- */
  say(&pc, "writing the report");
  whirl_report_input in = {.model_path = path, .model = model, .sys = sys, .version = WHIRL_VERSION_STRING,
                           .modes = modes, .modes_skip = modes_skip[0] ? modes_skip : NULL,
                           .campbell = camp, .campbell_view = camp ? &view : NULL,
                           .campbell_skip = camp_skip[0] ? camp_skip : NULL,
                           .operating = have_op ? &op : NULL, .operating_source = op_source,
                           .operating_speed = cli_operating_speed(model),
                           .response = resp, .peaks = resp ? &peaks : NULL,
                           .response_skip = resp_skip[0] ? resp_skip : NULL,
                           .magnets = mags, .n_magnets = mags ? model->n_magnet_bearings : 0,
                           .magnets_skip = mag_skip[0] ? mag_skip : NULL,
                           .settings = st.s, .n_settings = st.n, .notes = notes, .n_notes = n_notes};
  if (whirl_mkdir_p(outdir, &err) != WHIRL_OK) goto fail;
  size_t len = strlen(outdir) + sizeof "/report.html";
  if (!(html_path = malloc(len))) goto nomem;
  snprintf(html_path, len, "%s/report.html", outdir);
  if (whirl_report_write(&in, html_path, &err) != WHIRL_OK) goto fail;
  if (!quiet) fprintf(stderr, "whirl report: wrote %s\n", html_path);
  rc = WHIRL_EXIT_OK;
  goto done;
nomem:
  whirl_error_set(&err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory");
fail:
  end_line(&pc);
  if (!err.file[0]) snprintf(err.file, sizeof err.file, "%s", path);
  cli_report(&err);
  rc = WHIRL_EXIT_FAIL;
done:
  for (size_t i = 0; i < st.n; i++) free(st.owned[i]);
  free(html_path);
  free(mags);
  free(q0);
  free(probes);
  whirl_response_peaks_free(&peaks);
  whirl_response_free(resp);
  free(cr);
  free(keep);
  whirl_campbell_free(camp);
  whirl_modes_free(modes);
  free(cspeeds);
  free(rspeeds);
  whirl_system_free(sys);
  whirl_model_free(model);
  return rc;
}

const cli_command cli_cmd_report = {
    "report",
    "MODEL [--out DIR] [--speeds 0:12000rpm:61] [--response-speeds S] [--operating MIN:MAX] [--speed S] "
    "[--modes N] [--quiet]",
    "design-review report: one self-contained HTML page with modes, Campbell diagram, margins and a verdict",
    "Runs the analyses a design review needs and writes DIR/report.html: the model summary\n"
    "(nodes, elements, masses, bearings, total mass and inertia), a drawing of the rotor, the\n"
    "modal table and mode shapes at the modal speed, the Campbell diagram with veerings and\n"
    "critical speeds, the critical speeds with their API 684 separation margins, the stability\n"
    "map (log decrement of every branch), the unbalance response at the model's unbalances\n"
    "with the amplification factor and margin of every peak, the magnet bearings' forces and\n"
    "stiffnesses when the model has any, the run's settings and the whirl version, and a verdict\n"
    "(PASS, PASS WITH REMARKS, FAIL, or INCOMPLETE when a check could not be made).  The page\n"
    "has no scripts and no external references: figures are embedded SVG.  The operating range\n"
    "comes from --operating or the model's operating section (speed_min, speed_max); without\n"
    "one the margins are not judged.  Without any speed range the Campbell diagram and the\n"
    "response are skipped, and the page says why.  Nonlinear elements are linearised at the\n"
    "static operating point first.  See docs/report.md.",
    report_options,
    run_report};
