/* whirl command line: option parsing, error reporting, model loading. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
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

int cli_fail(whirl_status s, whirl_error *err) {
  if (!err->code) whirl_error_set(err, s, NULL, 0, 0, "out of memory");
  cli_report(err);
  return WHIRL_EXIT_FAIL;
}

int cli_make_parent(const char *path) {
  const char *slash = strrchr(path, '/');
  if (!slash || slash == path) return WHIRL_EXIT_OK;
  whirl_error err;
  whirl_error_clear(&err);
  char *dir = strndup(path, (size_t)(slash - path));
  whirl_status s = dir ? whirl_mkdir_p(dir, &err) : WHIRL_ENOMEM;
  free(dir);
  return s ? cli_fail(s, &err) : WHIRL_EXIT_OK;
}

char *cli_with_suffix(const char *path, const char *suffix) {
  const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
  if (!dot || (slash && dot < slash)) dot = path + strlen(path);
  size_t n = strlen(path) + strlen(suffix) + 1;
  char *s = malloc(n);
  if (s) snprintf(s, n, "%.*s%s%s", (int)(dot - path), path, suffix, dot);
  return s;
}

char *cli_join_path(const char *dir, const char *name) {
  size_t n = strlen(dir) + strlen(name) + 2;
  char *s = malloc(n);
  if (s) snprintf(s, n, "%s/%s", dir, name);
  return s;
}

int cli_emit(const char *path, const char *text) {
  if (!path || strcmp(path, "-") == 0) {
    fputs(text, stdout);
    fputc('\n', stdout);
    return fflush(stdout) == 0 ? WHIRL_EXIT_OK : WHIRL_EXIT_FAIL;
  }
  if (cli_make_parent(path)) return WHIRL_EXIT_FAIL;
  whirl_error err;
  whirl_error_clear(&err);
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

/* ---- option values ---------------------------------------------------------- */

long cli_parse_count(const char *text, long max) {
  char *end = NULL;
  errno = 0;
  long v = strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno || v <= 0 || v > max) return 0;
  return v;
}

int cli_parse_time(const char *text, double *sec) {
  char *end = NULL;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || errno || !isfinite(v)) return -1;
  while (*end == ' ') end++;
  double scale;
  if (strcasecmp(end, "s") == 0) scale = 1.0;
  else if (strcasecmp(end, "ms") == 0) scale = 1e-3;
  else if (strcasecmp(end, "us") == 0) scale = 1e-6;
  else if (strcasecmp(end, "min") == 0) scale = 60.0;
  else return *end ? -1 : -2; /* -2: no unit */
  *sec = v * scale;
  return 0;
}

int cli_time_option(const cli_command *cmd, const cli_args *args, const char *name, double *sec) {
  const char *v = cli_get(cmd, args, name);
  if (!v) return 1;
  int r = cli_parse_time(v, sec);
  if (r == -2) {
    fprintf(stderr, "whirl %s: --%s '%s': no unit (write e.g. %ss or %sms)\n", cmd->name, name, v, v, v);
    return -1;
  }
  if (r || !(*sec > 0.0)) {
    fprintf(stderr, "whirl %s: --%s: expected a positive time with unit (300s, 10ms), got '%s'\n", cmd->name, name,
            v);
    return -1;
  }
  return 0;
}

int cli_speeds_option(const cli_command *cmd, const cli_args *args, const char *name, double **speeds, size_t *n) {
  const char *v = cli_get(cmd, args, name);
  if (!v) return 1;
  whirl_error err;
  whirl_error_clear(&err);
  if (whirl_parse_speed_range(v, speeds, n, &err) != WHIRL_OK) {
    fprintf(stderr, "whirl %s: --%s: %s\n", cmd->name, name, err.message);
    return -1;
  }
  return 0;
}

int cli_increasing(const double *v, size_t n) {
  for (size_t k = 1; k < n; k++)
    if (!(v[k] > v[k - 1])) return 0;
  return 1;
}

int cli_operating_option(const cli_command *cmd, const cli_args *args, whirl_operating_range *op) {
  const char *v = cli_get(cmd, args, "operating");
  if (!v) return 1;
  whirl_error err;
  whirl_error_clear(&err);
  if (whirl_parse_speed_interval(v, &op->min, &op->max, &err) != WHIRL_OK || !(op->min > 0.0)) {
    fprintf(stderr, "whirl %s: --operating: %s\n", cmd->name, err.code ? err.message : "MIN must be > 0");
    return -1;
  }
  return 0;
}

int cli_keyword(const cli_command *cmd, const cli_args *args, const char *name, const char *const *words,
                int *choice) {
  const char *v = cli_get(cmd, args, name);
  if (!v) return WHIRL_EXIT_OK;
  int n = 0;
  for (; words[n]; n++)
    if (strcmp(v, words[n]) == 0) {
      *choice = n;
      return WHIRL_EXIT_OK;
    }
  char list[256] = "";
  size_t used = 0;
  for (int i = 0; i < n && used < sizeof list; i++)
    used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i == 0 ? "" : i == n - 1 ? " or " : ", ",
                             words[i]);
  fprintf(stderr, "whirl %s: --%s: expected %s, got '%s'\n", cmd->name, name, list, v);
  return WHIRL_EXIT_USAGE;
}

int cli_modal_method_option(const cli_command *cmd, const cli_args *args, whirl_modal_method *m) {
  static const char *const names[] = {"auto", "dense", "sparse", NULL};
  static const whirl_modal_method methods[] = {WHIRL_MODAL_AUTO, WHIRL_MODAL_DENSE, WHIRL_MODAL_SPARSE};
  int k = -1;
  if (cli_keyword(cmd, args, "method", names, &k)) return WHIRL_EXIT_USAGE;
  if (k >= 0) *m = methods[k];
  return WHIRL_EXIT_OK;
}

int cli_parse_probes(const cli_command *cmd, const char *text, const whirl_model *md, const char *where,
                     size_t **out, size_t *n) {
  size_t cap = 1;
  for (const char *p = text; *p; p++) cap += *p == ',';
  size_t *v = malloc(cap * sizeof *v), k = 0;
  if (!v) return WHIRL_EXIT_FAIL;
  const char *p = text;
  for (;;) {
    char *end = NULL;
    errno = 0;
    long id = strtol(p, &end, 10);
    if (end == p || (*end != ',' && *end != '\0') || errno) {
      fprintf(stderr, "whirl %s: --probe: expected node ids separated by commas, got '%s'\n", cmd->name, text);
      free(v);
      return WHIRL_EXIT_USAGE;
    }
    long idx = whirl_model_find_node(md, id);
    if (idx < 0) {
      fprintf(stderr, "whirl %s: --probe: %s has no node with id %ld\n", cmd->name, where, id);
      free(v);
      return WHIRL_EXIT_FAIL;
    }
    v[k++] = (size_t)idx;
    if (*end == '\0') break;
    p = end + 1;
  }
  *out = v;
  *n = k;
  return WHIRL_EXIT_OK;
}

int cli_unbalance_probes(const whirl_model *md, int all_if_none, size_t **out, size_t *n) {
  size_t cap = md->n_unbalances ? md->n_unbalances : all_if_none ? md->n_nodes : 0, k = 0;
  size_t *v = malloc((cap ? cap : 1) * sizeof *v);
  if (!v) return WHIRL_EXIT_FAIL;
  for (size_t u = 0; u < md->n_unbalances; u++) {
    size_t j = 0;
    while (j < k && v[j] != md->unbalances[u].node) j++;
    if (j == k) v[k++] = md->unbalances[u].node;
  }
  if (md->n_unbalances == 0 && all_if_none)
    for (size_t i = 0; i < md->n_nodes; i++) v[k++] = i;
  *out = v;
  *n = k;
  return WHIRL_EXIT_OK;
}
