/* `whirl check`: validate a model file and summarise it. */
#include "cli/cli_impl.h"

static const cli_option check_options[] = {{"quiet", 0, "print nothing when the model is valid"},
                                           {NULL, 0, NULL}};

static int run_check(const cli_command *cmd, const cli_args *args) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl check %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  whirl_model *model;
  whirl_system *sys;
  int rc = cli_load_system(args->positional[0], &model, &sys);
  if (rc) return rc;
  if ((rc = cli_check_analyses(args->positional[0], model)) != 0) {
    whirl_system_free(sys);
    whirl_model_free(model);
    return rc;
  }
  if (!cli_get(cmd, args, "quiet")) {
    printf("%s: ok: %zu nodes, %zu rods (%zu elements), %zu masses, %zu bearings, %zu unbalances; "
           "%zu live DOF; rotor mass %.6g kg, polar inertia %.6g kg m^2",
           args->positional[0], model->n_nodes, model->n_rods, sys->n_elements, model->n_masses,
           model->n_bearings, model->n_unbalances, sys->n, sys->total_mass, sys->total_Jp);
    if (model->n_analyses) printf("; %zu analys%s", model->n_analyses, model->n_analyses == 1 ? "is" : "es");
    printf("\n");
  }
  whirl_system_free(sys);
  whirl_model_free(model);
  return WHIRL_EXIT_OK;
}

const cli_command cli_cmd_check = {"check", "MODEL [--quiet]", "validate a model file and summarise it",
                                   "Parses, validates and assembles MODEL and checks the options of its\n"
                                   "analyses: section against their commands; errors are printed as\n"
                                   "file:line:col: message with a non-zero exit status.",
                                   check_options, run_check};
