/* whirl command line: option parsing, error reporting, model loading. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli_impl.h"
#include "whirl/io.h"
#include "whirl/static.h"
#include "whirl/units.h"

static int option_index(const cli_command *cmd, const char *name, size_t len) {
  for (int i = 0; cmd->options[i].name; i++)
    if (strlen(cmd->options[i].name) == len && strncmp(cmd->options[i].name, name, len) == 0) return i;
  return -1;
}

int cli_parse(const cli_command *cmd, int argc, char **argv, cli_args *args) {
  memset(args, 0, sizeof *args);
  int only_positional = 0;
  for (int i = 0; i < argc; i++) {
    const char *a = argv[i];
    if (!only_positional && strcmp(a, "--") == 0) {
      only_positional = 1;
      continue;
    }
    if (!only_positional && a[0] == '-' && a[1] == '-') {
      const char *name = a + 2, *eq = strchr(name, '=');
      size_t len = eq ? (size_t)(eq - name) : strlen(name);
      int k = option_index(cmd, name, len);
      if (k < 0) {
        fprintf(stderr, "whirl %s: unknown option '--%.*s' (see 'whirl help %s')\n", cmd->name, (int)len,
                name, cmd->name);
        return WHIRL_EXIT_USAGE;
      }
      if (cmd->options[k].takes_value) {
        if (eq) args->value[k] = eq + 1;
        else if (i + 1 < argc) args->value[k] = argv[++i];
        else {
          fprintf(stderr, "whirl %s: option '--%s' needs a value\n", cmd->name, cmd->options[k].name);
          return WHIRL_EXIT_USAGE;
        }
      } else {
        if (eq) {
          fprintf(stderr, "whirl %s: option '--%s' takes no value\n", cmd->name, cmd->options[k].name);
          return WHIRL_EXIT_USAGE;
        }
        args->value[k] = "";
      }
      continue;
    }
    if (!only_positional && a[0] == '-' && a[1] != '\0') {
      fprintf(stderr, "whirl %s: unknown option '%s' (options are spelled --name)\n", cmd->name, a);
      return WHIRL_EXIT_USAGE;
    }
    if (args->n_positional == CLI_MAX_POSITIONAL) {
      fprintf(stderr, "whirl %s: too many arguments\n", cmd->name);
      return WHIRL_EXIT_USAGE;
    }
    args->positional[args->n_positional++] = a;
  }
  return WHIRL_EXIT_OK;
}

const char *cli_get(const cli_command *cmd, const cli_args *args, const char *name) {
  int k = option_index(cmd, name, strlen(name));
  return k < 0 ? NULL : args->value[k];
}

void cli_report(const whirl_error *err) {
  char buf[WHIRL_ERROR_FILE_MAX + WHIRL_ERROR_MSG_MAX + 64];
  whirl_error_format(err, buf, sizeof buf);
  fprintf(stderr, "%s\n", buf);
}

int cli_load_system(const char *path, whirl_model **model, whirl_system **sys) {
  whirl_error err;
  whirl_error_clear(&err);
  *model = NULL;
  *sys = NULL;
  if (whirl_model_load(path, model, &err) != WHIRL_OK) {
    cli_report(&err);
    return WHIRL_EXIT_FAIL;
  }
  if (whirl_system_assemble(*model, sys, &err) != WHIRL_OK) {
    if (!err.file[0]) snprintf(err.file, sizeof err.file, "%s", path);
    cli_report(&err);
    whirl_model_free(*model);
    *model = NULL;
    return WHIRL_EXIT_FAIL;
  }
  return WHIRL_EXIT_OK;
}

double cli_operating_speed(const whirl_model *model) {
  return model && model->operating.present ? model->operating.speed : 0.0;
}

void cli_warn_bearing_range(const whirl_system *sys, const char *what, double lo_speed, double hi_speed) {
  double lo, hi;
  size_t n = whirl_system_speed_range(sys, &lo, &hi);
  if (n == 0 || (lo_speed >= lo && hi_speed <= hi)) return;
  fprintf(stderr,
          "whirl: warning: %s reaches outside %.6g..%.6g rad/s (%.6g..%.6g rpm), where the bearing tables have "
          "data: their end values are held there\n",
          what, lo, hi, lo / WHIRL_RPM_TO_RAD_S, hi / WHIRL_RPM_TO_RAD_S);
}

int cli_linearize(const char *path, whirl_system **sys, double speed, double **q0, int quiet) {
  if (q0) *q0 = NULL;
  whirl_system_set_speed(*sys, speed); /* speed-dependent bearings: K, C at this speed */
  if ((*sys)->n_nl == 0) return WHIRL_EXIT_OK;
  whirl_error err;
  whirl_error_clear(&err);
  whirl_static_result *op = NULL;
  whirl_system *lin = NULL;
  int iterations = 0;
  if (whirl_static_solve_nonlinear_at(*sys, NULL, speed, &op, &iterations, &err) != WHIRL_OK ||
      whirl_system_linearize(*sys, op->q, speed, &lin, &err) != WHIRL_OK) {
    if (!err.file[0]) snprintf(err.file, sizeof err.file, "%s", path);
    cli_report(&err);
    whirl_static_result_free(op);
    return WHIRL_EXIT_FAIL;
  }
  if (!quiet)
    fprintf(stderr, "whirl: %zu nonlinear element%s linearised at the static operating point%s%.6g%s (%d Newton "
                    "iteration%s)\n",
            (*sys)->n_nl, (*sys)->n_nl == 1 ? "" : "s", speed != 0.0 ? " at " : "", speed != 0.0 ? speed : 0.0,
            speed != 0.0 ? " rad/s" : "", iterations, iterations == 1 ? "" : "s");
  whirl_system_free(*sys);
  *sys = lin;
  if (q0) {
    *q0 = op->q;
    op->q = NULL;
  }
  whirl_static_result_free(op);
  return WHIRL_EXIT_OK;
}

int cli_emit(const char *path, const char *text) {
  if (!path || strcmp(path, "-") == 0) {
    fputs(text, stdout);
    fputc('\n', stdout);
    return fflush(stdout) == 0 ? WHIRL_EXIT_OK : WHIRL_EXIT_FAIL;
  }
  whirl_error err;
  whirl_error_clear(&err);
  const char *slash = strrchr(path, '/');
  if (slash && slash != path) {
    char *dir = strndup(path, (size_t)(slash - path));
    whirl_status s = dir ? whirl_mkdir_p(dir, &err) : WHIRL_ENOMEM;
    free(dir);
    if (s) {
      cli_report(&err);
      return WHIRL_EXIT_FAIL;
    }
  }
  size_t len = strlen(text);
  char *withnl = malloc(len + 2);
  if (!withnl) return WHIRL_EXIT_FAIL;
  memcpy(withnl, text, len);
  withnl[len] = '\n';
  whirl_status s = whirl_write_file_atomic(path, withnl, len + 1, &err);
  free(withnl);
  if (s) {
    cli_report(&err);
    return WHIRL_EXIT_FAIL;
  }
  return WHIRL_EXIT_OK;
}

int cli_show_progress(const cli_command *cmd, const cli_args *args) {
  return !cli_get(cmd, args, "quiet") && isatty(STDERR_FILENO);
}
