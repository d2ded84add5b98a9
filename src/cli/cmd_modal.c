/* `whirl modal`: damped modes at one spin speed. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_impl.h"
#include "whirl/modal.h"
#include "whirl/output.h"
#include "whirl/units.h"

static const cli_option modal_options[] = {
    {"speed", 1, "spin speed with unit: 3000rpm, 314rad/s, 50Hz (default: the model's operating speed, else 0rpm)"},
    {"modes", 1, "number of lowest modes to report, any type (default 10)"},
    {"method", 1, "eigensolver: auto (default), dense (LAPACK) or sparse (ARPACK shift-invert)"},
    {"json", 0, "print the results as JSON on stdout instead of a table"},
    {"shapes", 1, "write the mode shapes (complex, per node and DOF) as JSON to FILE"},
    {"out", 1, "write modal.json and shapes.json into directory DIR"},
    {"quiet", 0, "no progress output"},
    {NULL, 0, NULL}};

/* Values that round to zero at the printed precision print as 0, not -0. */

static void print_table(const char *path, const whirl_modes *modes) {
  printf("whirl modal: %s at %.6g rad/s (%.6g rpm), %zu live DOF, %s eigensolver\n", path, modes->speed,
         modes->speed / WHIRL_RPM_TO_RAD_S, modes->stats.n_dof,
         modes->stats.method == WHIRL_MODAL_SPARSE ? "sparse (ARPACK)" : "dense (LAPACK)");
  printf("%5s %14s %14s %10s %10s %9s %10s\n", "mode", "freq [Hz]", "freq [rpm]", "zeta [-]", "logdec [-]",
         "whirl", "type");
  for (size_t k = 0; k < modes->n_modes; k++) {
    const whirl_mode *m = &modes->mode[k];
    char logdec[32];
    if (isfinite(m->logdec)) snprintf(logdec, sizeof logdec, "%10.4f", cli_tidy(m->logdec, 1e-4));
    else snprintf(logdec, sizeof logdec, "%10s", "overdamped");
    printf("%5zu %14.6g %14.6g %10.5f %s %9s %10s\n", k + 1, m->freq_hz, m->freq_hz * 60.0, cli_tidy(m->zeta, 1e-5), logdec,
           whirl_whirl_name(m->whirl), whirl_mode_type_name(m->type));
  }
}

static int run_modal(const cli_command *cmd, const cli_args *args) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl modal %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  const char *path = args->positional[0];
  whirl_error err;
  whirl_error_clear(&err);
  whirl_modal_opts opts = {.speed = 0.0, .n_modes = 10, .method = WHIRL_MODAL_AUTO, .shift = 0.0};
  const char *v;
  if ((v = cli_get(cmd, args, "speed")) && whirl_parse_speed(v, &opts.speed, &err) != WHIRL_OK) {
    fprintf(stderr, "whirl modal: --speed: %s\n", err.message);
    return WHIRL_EXIT_USAGE;
  }
  if ((v = cli_get(cmd, args, "modes")) && !(opts.n_modes = (size_t)cli_parse_count(v, 1000000))) {
    fprintf(stderr, "whirl modal: --modes: expected a positive integer, got '%s'\n", v);
    return WHIRL_EXIT_USAGE;
  }
  if (cli_modal_method_option(cmd, args, &opts.method)) return WHIRL_EXIT_USAGE;

  whirl_model *model;
  whirl_system *sys;
  int rc = cli_load_system(path, &model, &sys);
  if (rc) return rc;
  /* default speed: the model's operating speed (the speed its oil films are linearised at) */
  if (!cli_get(cmd, args, "speed")) opts.speed = cli_operating_speed(model);
  if ((rc = cli_linearize(path, &sys, opts.speed, NULL, cli_get(cmd, args, "quiet") != NULL))) {
    whirl_system_free(sys);
    whirl_model_free(model);
    return rc;
  }
  cli_warn_bearing_range(sys, "the speed", opts.speed, opts.speed);
  whirl_modes *modes = NULL;
  char *json = NULL, *shapes = NULL;
  if (whirl_modal_solve(sys, &opts, &modes, &err) != WHIRL_OK) {
    cli_report(&err);
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  const char *out_dir = cli_get(cmd, args, "out"), *shapes_path = cli_get(cmd, args, "shapes");
  int want_json = cli_get(cmd, args, "json") != NULL;
  if ((want_json || out_dir) && whirl_modes_to_json(modes, &json, &err) != WHIRL_OK) goto fail;
  if ((shapes_path || out_dir) && whirl_mode_shapes_to_json(sys, modes, &shapes, &err) != WHIRL_OK) goto fail;
  if (out_dir) {
    size_t n = strlen(out_dir) + 32;
    char *p = malloc(n);
    if (!p) goto fail;
    snprintf(p, n, "%s/modal.json", out_dir);
    rc = cli_emit(p, json);
    snprintf(p, n, "%s/shapes.json", out_dir);
    if (!rc) rc = cli_emit(p, shapes);
    free(p);
    if (rc) goto done;
  }
  if (shapes_path && (rc = cli_emit(shapes_path, shapes))) goto done;
  if (want_json) rc = cli_emit(NULL, json);
  else print_table(path, modes);
  goto done;
fail:
  if (err.code) cli_report(&err);
  rc = WHIRL_EXIT_FAIL;
done:
  free(json);
  free(shapes);
  whirl_modes_free(modes);
  whirl_system_free(sys);
  whirl_model_free(model);
  return rc;
}

const cli_command cli_cmd_modal = {
    "modal", "MODEL [--speed S] [--modes N] [--method auto|dense|sparse] [--json] [--shapes FILE] [--out DIR]",
    "damped natural frequencies, damping, whirl direction and mode shapes at one speed",
    "Solves (λ²M + λ(C + ΩG) + K) u = 0 at spin speed Ω and reports the lowest modes\n"
    "ascending by damped natural frequency: frequency in Hz and rpm, damping ratio,\n"
    "log decrement (positive = stable), whirl direction (forward/backward/mixed from\n"
    "the node orbits) and type (lateral/axial/torsional/rigid). Rigid-body modes of\n"
    "unsupported directions are reported with type 'rigid' and frequency 0.\n"
    "With --json, stdout is {\"speed_rad_s\": S, \"modes\": [{\"freq_hz\", \"zeta\",\n"
    "\"logdec\", \"whirl\", \"type\", ...}]}; logdec is null for overdamped modes.",
    modal_options, run_modal};
