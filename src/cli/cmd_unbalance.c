/* `whirl unbalance`: steady-state unbalance response over a speed sweep,
 * peaks with API 684 checks, deflected shape and internal loads. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_impl.h"
#include "whirl/io.h"
#include "whirl/response.h"
#include "whirl/units.h"

static const cli_option unbalance_options[] = {
    {"speeds", 1, "speed sweep: START:STOP:COUNT (0:12000rpm:501) or a list (1000rpm,2000rpm); required"},
    {"probe", 1, "node id(s) whose response is reported, comma-separated (default: the unbalance nodes)"},
    {"operating", 1, "operating speed range MIN:MAX (3000rpm:3600rpm) for the API 684 separation margins "
                     "(default: the model's operating speed_min:speed_max)"},
    {"shape-at", 1, "speed of the deflected shape, bending moment and shear force (e.g. 3000rpm)"},
    {"amplitude", 1, "amplitude convention of all outputs: 0-pk (default) or pk-pk"},
    {"method", 1, "linear solver: auto (default), dense (LAPACK) or sparse (UMFPACK)"},
    {"json", 0, "print the results as JSON on stdout instead of a table"},
    {"csv", 1, "write amplitude and phase per speed and probe as CSV to FILE"},
    {"svg", 1, "write the Bode plot to FILE.svg, and FILE_polar.svg, FILE_orbit.svg (FILE_shape.svg)"},
    {"png", 1, "the same plots as PNG"},
    {"quiet", 0, "no progress output"},
    {NULL, 0, NULL}};

typedef struct progress_ctx {
  int on;
} progress_ctx;

static void progress(size_t done, size_t total, void *ctx) {
  if (!((progress_ctx *)ctx)->on) return;
  fprintf(stderr, "\rwhirl unbalance: %zu/%zu speeds", done, total);
  if (done == total) fputc('\n', stderr);
}

typedef whirl_status (*plot_fn)(const whirl_response_report *, const char *, whirl_error *);

/* All plots of one format: the Bode plot at `path`, the others next to it. */
static int write_plots(const whirl_response_report *rep, const char *path) {
  if (cli_make_parent(path)) return WHIRL_EXIT_FAIL;
  static const struct {
    const char *suffix;
    plot_fn fn;
    int needs_shape;
  } plots[] = {{"", whirl_response_plot_bode, 0},
               {"_polar", whirl_response_plot_polar, 0},
               {"_orbit", whirl_response_plot_orbit, 0},
               {"_shape", whirl_response_plot_shape, 1}};
  for (size_t i = 0; i < sizeof plots / sizeof plots[0]; i++) {
    if (plots[i].needs_shape && (!rep->shape_q || !rep->loads || rep->loads->n_stations == 0)) continue;
    char *p = cli_with_suffix(path, plots[i].suffix);
    whirl_error err;
    whirl_error_clear(&err);
    whirl_status s = p ? plots[i].fn(rep, p, &err) : WHIRL_ENOMEM;
    free(p);
    if (s) return cli_fail(s, &err);
  }
  return WHIRL_EXIT_OK;
}

static void print_table(const char *path, const whirl_response_report *rep) {
  const whirl_response *r = rep->resp;
  const whirl_response_stats *st = &r->stats;
  const char *kind = whirl_amplitude_name(rep->amplitude);
  double sc = rep->amplitude == WHIRL_AMP_PKPK ? 2.0 : 1.0;
  printf("whirl unbalance: %s, %zu speeds %.6g..%.6g rpm (%zu inserted at peaks), %zu of %zu DOF solved (%s), %.3g s\n",
         path, r->n_speeds, r->speeds[0] / WHIRL_RPM_TO_RAD_S, r->speeds[r->n_speeds - 1] / WHIRL_RPM_TO_RAD_S,
         st->n_inserted, st->n_solved, st->n_dof, st->method == WHIRL_RESPONSE_SPARSE ? "sparse LU" : "dense LU",
         st->seconds);
  printf("amplitudes %s; phase = lag behind the force of an unbalance at phase 0, per probe direction\n", kind);
  if (rep->operating)
    printf("operating range %.6g..%.6g rpm\n", rep->operating->min / WHIRL_RPM_TO_RAD_S,
           rep->operating->max / WHIRL_RPM_TO_RAD_S);
  const whirl_response_peaks *pk = rep->peaks;
  if (!pk || pk->n == 0) {
    printf("no resonance peaks in the sweep\n");
  } else {
    printf("peaks of the orbit major semi-axis (half-power AF, API 684 separation margin):\n");
    printf("%8s %12s %16s %8s %7s %11s %11s %8s\n", "probe", "speed [rpm]", "amp [um]", "AF [-]", "side",
           "SM req [%]", "SM act [%]", "verdict");
    for (size_t i = 0; i < pk->n; i++) {
      const whirl_peak *p = &pk->peak[i];
      char amp[32], af[16], req[16], act[16];
      snprintf(amp, sizeof amp, "%.4g %s", 1e6 * sc * p->amp, kind);
      if (isnan(p->af)) snprintf(af, sizeof af, "n/a");
      else snprintf(af, sizeof af, "%.3g", p->af);
      if (isnan(p->sm_required)) snprintf(req, sizeof req, "-");
      else snprintf(req, sizeof req, "%.1f", p->sm_required);
      if (isnan(p->sm_actual)) snprintf(act, sizeof act, "-");
      else snprintf(act, sizeof act, "%.1f", p->sm_actual);
      printf("%8ld %12.6g %16s %8s %7s %11s %11s %8s\n", rep->sys->node_label[r->probe[pk->probe[i]]],
             p->speed / WHIRL_RPM_TO_RAD_S, amp, af, p->verdict == WHIRL_VERDICT_NONE ? "-" : whirl_margin_side_name(p->side),
             req, act, whirl_verdict_name(p->verdict));
    }
  }
  if (rep->shape_q && rep->loads && rep->loads->n_stations == 0)
    printf("at %.6g rpm: the model has no shaft elements, so no bending moment or shear force\n",
           rep->shape_speed / WHIRL_RPM_TO_RAD_S);
  else if (rep->shape_q && rep->loads) {
    double mmax = 0.0, vmax = 0.0, zm = 0.0;
    for (size_t k = 0; k < rep->loads->n_stations; k++) {
      if (rep->loads->station[k].moment > mmax) {
        mmax = rep->loads->station[k].moment;
        zm = rep->loads->station[k].z;
      }
      vmax = fmax(vmax, rep->loads->station[k].shear);
    }
    printf("at %.6g rpm: largest bending moment %.4g N m %s at z = %.4g m, largest shear force %.4g N %s\n",
           rep->shape_speed / WHIRL_RPM_TO_RAD_S, sc * mmax, kind, zm, sc * vmax, kind);
  }
}

static int run_unbalance(const cli_command *cmd, const cli_args *args) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl unbalance %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  const char *path = args->positional[0], *v;
  whirl_error err;
  whirl_error_clear(&err);
  double *speeds = NULL, shape_speed = NAN;
  size_t n_speeds = 0;
  whirl_operating_range op = {0, 0};
  int have_op = 0;
  whirl_response_report rep = {.amplitude = WHIRL_AMP_0PK};
  whirl_response_method method = WHIRL_RESPONSE_AUTO;
  int rc = cli_speeds_option(cmd, args, "speeds", &speeds, &n_speeds);
  if (rc > 0) fprintf(stderr, "whirl unbalance: --speeds is required (e.g. --speeds 0:12000rpm:501)\n");
  if (rc) return WHIRL_EXIT_USAGE;
  rc = WHIRL_EXIT_USAGE;
  int r = cli_operating_option(cmd, args, &op);
  if (r < 0) goto done_args;
  have_op = r == 0;
  if ((v = cli_get(cmd, args, "shape-at")) && whirl_parse_speed(v, &shape_speed, &err) != WHIRL_OK) {
    fprintf(stderr, "whirl unbalance: --shape-at: %s\n", err.message);
    goto done_args;
  }
  static const char *const amp_names[] = {"0-pk", "pk-pk", NULL};
  static const char *const method_names[] = {"auto", "dense", "sparse", NULL};
  static const whirl_amplitude_kind amps[] = {WHIRL_AMP_0PK, WHIRL_AMP_PKPK};
  static const whirl_response_method methods[] = {WHIRL_RESPONSE_AUTO, WHIRL_RESPONSE_DENSE, WHIRL_RESPONSE_SPARSE};
  int amp = 0, meth = 0;
  if (cli_keyword(cmd, args, "amplitude", amp_names, &amp) || cli_keyword(cmd, args, "method", method_names, &meth))
    goto done_args;
  rep.amplitude = amps[amp];
  method = methods[meth];
  /* the peak analysis needs ascending speeds */
  if (!cli_increasing(speeds, n_speeds)) {
    fprintf(stderr, "whirl unbalance: --speeds: the speeds must increase\n");
    goto done_args;
  }
  rc = WHIRL_EXIT_OK;
done_args:
  if (rc) {
    free(speeds);
    return rc;
  }

  whirl_response_malloc_tune(); /* this process runs one command: reuse factor memory across speeds */
  whirl_model *model = NULL;
  whirl_system *sys = NULL;
  whirl_response *resp = NULL;
  whirl_response_peaks peaks = {0};
  whirl_internal_loads *loads = NULL;
  double complex *shape = NULL, *f = NULL;
  size_t *probes = NULL, n_probes = 0;
  char *json = NULL, *csv = NULL;
  if ((rc = cli_load_system(path, &model, &sys))) goto done;
  if ((rc = cli_linearize(path, &sys, cli_operating_speed(model), NULL, cli_get(cmd, args, "quiet") != NULL))) goto done;
  /* the model's operating range is the default of --operating */
  if (!have_op && model->operating.present && model->operating.speed_min > 0.0 &&
      model->operating.speed_max > model->operating.speed_min) {
    op.min = model->operating.speed_min;
    op.max = model->operating.speed_max;
    have_op = 1;
  }
  cli_warn_bearing_range(sys, "--speeds", speeds[0], speeds[n_speeds - 1]);
  if (model->n_unbalances == 0) {
    fprintf(stderr, "whirl unbalance: %s has no unbalance (add an 'unbalance:' entry)\n", path);
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  rc = (v = cli_get(cmd, args, "probe")) ? cli_parse_probes(cmd, v, model, path, &probes, &n_probes)
                                         : cli_unbalance_probes(model, 0, &probes, &n_probes);
  if (rc) goto done;
  progress_ctx pc = {cli_show_progress(cmd, args) && n_speeds >= 50};
  whirl_response_opts o = {.speeds = speeds, .n_speeds = n_speeds, .probes = probes, .n_probes = n_probes,
                           .unbalances = model->unbalances, .n_unbalances = model->n_unbalances, .method = method,
                           .progress = progress, .progress_ctx = &pc};
  if (whirl_response_solve(sys, &o, &resp, &err) != WHIRL_OK) goto fail;
  if (whirl_response_peaks_find(resp, have_op ? &op : NULL, &peaks, &err) != WHIRL_OK) goto fail;
  if (whirl_response_refine(sys, &o, resp, have_op ? &op : NULL, &peaks, &err) != WHIRL_OK) goto fail;
  for (size_t i = 0; i < peaks.n; i++)
    if (peaks.peak[i].band_samples < WHIRL_PEAK_MIN_BAND_SAMPLES)
      fprintf(stderr,
              "whirl unbalance: warning: the peak at %.6g rpm could not be resolved (%zu speeds between its "
              "half-power points%s): its amplification factor is unreliable (an undamped mode has none)\n",
              peaks.peak[i].speed / WHIRL_RPM_TO_RAD_S, peaks.peak[i].band_samples,
              isnan(peaks.peak[i].af) ? ", one of them outside the sweep" : "");
  if (!isnan(shape_speed)) {
    f = malloc((sys->n ? sys->n : 1) * sizeof *f);
    shape = malloc((sys->n_full ? sys->n_full : 1) * sizeof *shape);
    if (!f || !shape) {
      whirl_error_set(&err, WHIRL_ENOMEM, NULL, 0, 0, "out of memory");
      goto fail;
    }
    if (whirl_unbalance_load(sys, model->unbalances, model->n_unbalances, shape_speed, f, &err) ||
        whirl_response_harmonic(sys, shape_speed, f, method, shape, NULL, &err) ||
        whirl_internal_loads_compute(model, sys, shape_speed, shape, &loads, &err))
      goto fail;
    rep.shape_q = shape;
    rep.shape_speed = shape_speed;
    rep.loads = loads;
  }
  rep.model = model;
  rep.title = model->title;
  rep.sys = sys;
  rep.resp = resp;
  rep.peaks = &peaks;
  rep.operating = have_op ? &op : NULL;

  /* orbit plot speed: the shape speed, else the highest peak, else the top speed */
  rep.orbit_speed = speeds[n_speeds - 1];
  if (!isnan(shape_speed)) rep.orbit_speed = shape_speed;
  else if (peaks.n) {
    size_t best = 0;
    for (size_t i = 1; i < peaks.n; i++)
      if (peaks.peak[i].amp > peaks.peak[best].amp) best = i;
    rep.orbit_speed = peaks.peak[best].speed;
  }
  int want_json = cli_get(cmd, args, "json") != NULL;
  const char *csv_path = cli_get(cmd, args, "csv"), *svg = cli_get(cmd, args, "svg"), *png = cli_get(cmd, args, "png");
  if (want_json && whirl_response_to_json(&rep, &json, &err) != WHIRL_OK) goto fail;
  if (csv_path && whirl_response_to_csv(&rep, &csv, &err) != WHIRL_OK) goto fail;
  if (csv_path && (rc = cli_emit(csv_path, csv))) goto done;
  if (svg && (rc = write_plots(&rep, svg))) goto done;
  if (png && (rc = write_plots(&rep, png))) goto done;
  if (want_json) rc = cli_emit(NULL, json);
  else print_table(path, &rep);
  goto done;
fail:
  if (!err.file[0] && err.line == 0) snprintf(err.file, sizeof err.file, "%s", path);
  cli_report(&err);
  rc = WHIRL_EXIT_FAIL;
done:
  free(json);
  free(csv);
  free(f);
  free(shape);
  free(probes);
  free(speeds);
  whirl_internal_loads_free(loads);
  whirl_response_peaks_free(&peaks);
  whirl_response_free(resp);
  whirl_system_free(sys);
  whirl_model_free(model);
  return rc;
}

const cli_command cli_cmd_unbalance = {
    "unbalance",
    "MODEL --speeds 0:12000rpm:501 [--probe NODE[,NODE...]] [--operating MIN:MAX] [--shape-at S] "
    "[--amplitude 0-pk|pk-pk] [--json] [--csv FILE] [--svg FILE] [--png FILE]",
    "steady-state unbalance response, API 684 margins, deflected shape and internal loads",
    "Solves (-Ω²M + iΩ(C + ΩG) + K) Q = F(Ω) at every speed for the model's unbalances\n"
    "(force me Ω² rotating with the spin) and reports, per probe node, amplitude and\n"
    "phase lag in x and y and the orbit's semi-axes.  Amplitudes are 0-pk unless\n"
    "--amplitude pk-pk; every output says which.  Phase: lag [deg, 0..360) behind the\n"
    "force an unbalance at phase 0 exerts in the probe direction.  Peaks of the orbit\n"
    "major semi-axis get a half-power amplification factor AF = Nc/(N2 - N1) and, with\n"
    "--operating, the API 684 required separation margin and a pass/fail verdict.\n"
    "--shape-at adds the orbits along the shaft and the bending moment and shear force\n"
    "from the element end forces at that speed.  With --json, stdout is {\"speeds_rad_s\",\n"
    "\"amplitude\", \"probes\": [{\"node\", \"amp_x\", \"phase_x\", \"amp_y\", \"phase_y\", \"major\",\n"
    "\"minor\", ...}], \"peaks\": [{\"probe\", \"speed_rad_s\", \"amp\", \"af\", \"sm_required_pct\",\n"
    "\"sm_actual_pct\", \"verdict\"}], ...} in SI (m, rad/s), angles in degrees.\n"
    "Exit status 1 when the model or a probe node is bad or the solve fails.",
    unbalance_options,
    run_unbalance};
