/* `whirl static`: deflection under gravity and static loads. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_impl.h"
#include "whirl/output.h"
#include "whirl/static.h"

static const cli_option static_options[] = {
    {"json", 0, "print the deflections as JSON on stdout instead of a table"},
    {"out", 1, "write static.json into directory DIR"},
    {"quiet", 0, "no progress output"},
    {NULL, 0, NULL}};

static void print_table(const char *path, const whirl_system *sys, const whirl_static_result *r) {
  printf("whirl static: %s, %zu live DOF, relative residual %.2e\n", path, sys->n, r->residual);
  printf("%6s %12s %14s %14s %14s %14s %14s %14s\n", "node", "z [m]", "ux [m]", "uy [m]", "uz [m]",
         "rx [rad]", "ry [rad]", "rz [rad]");
  for (size_t i = 0; i < sys->n_nodes; i++) {
    if (sys->node_label[i] == WHIRL_NODE_GENERATED) continue;
    const double *q = r->q + i * WHIRL_DOF_PER_NODE;
    printf("%6ld %12.6g %14.6e %14.6e %14.6e %14.6e %14.6e %14.6e\n", sys->node_label[i], sys->node_z[i], q[0],
           q[1], q[2], q[3], q[4], q[5]);
  }
}

static int run_static(const cli_command *cmd, const cli_args *args) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl static %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  const char *path = args->positional[0];
  whirl_model *model;
  whirl_system *sys;
  int rc = cli_load_system(path, &model, &sys);
  if (rc) return rc;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_static_result *res = NULL;
  char *json = NULL;
  const char *out_dir = cli_get(cmd, args, "out");
  int want_json = cli_get(cmd, args, "json") != NULL;
  /* at the model's operating speed: an oil film carries the rotor only when spinning */
  if (whirl_static_solve_nonlinear_at(sys, NULL, cli_operating_speed(model), &res, NULL, &err) != WHIRL_OK ||
      ((want_json || out_dir) && whirl_static_to_json(sys, res, &json, &err) != WHIRL_OK)) {
    if (!err.file[0]) snprintf(err.file, sizeof err.file, "%s", path);
    cli_report(&err);
    rc = WHIRL_EXIT_FAIL;
    goto done;
  }
  if (out_dir) {
    size_t n = strlen(out_dir) + 16;
    char *p = malloc(n);
    if (!p) {
      rc = WHIRL_EXIT_FAIL;
      goto done;
    }
    snprintf(p, n, "%s/static.json", out_dir);
    rc = cli_emit(p, json);
    free(p);
    if (rc) goto done;
  }
  if (want_json) rc = cli_emit(NULL, json);
  else print_table(path, sys, res);
done:
  free(json);
  whirl_static_result_free(res);
  whirl_system_free(sys);
  whirl_model_free(model);
  return rc;
}

const cli_command cli_cmd_static = {
    "static", "MODEL [--json] [--out DIR]", "static deflection under gravity and static loads",
    "Solves K q = f for the model's gravity (consistent with the mass matrix) and\n"
    "static loads; with nonlinear elements (magnet stacks, journal bearings,\n"
    "magnetic controls) the equilibrium K q = f + f_nl(q) by Newton's method, at\n"
    "the model's operating speed (operating.speed, else at rest: an oil film\n"
    "carries load only when the journal spins). Directions that are unsupported\n"
    "but unloaded (a rotor free axially under lateral gravity) stay at zero; a\n"
    "loaded unsupported direction is an error that names it.",
    static_options, run_static};
