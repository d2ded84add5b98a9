/* whirl command line: shared pieces of the subcommands (private). */
#ifndef WHIRL_CLI_IMPL_H
#define WHIRL_CLI_IMPL_H

#include <stdio.h>

#include "whirl/error.h"
#include "whirl/model.h"
#include "whirl/system.h"

/* Exit codes: 0 success, 1 the analysis failed (bad model, singular system),
 * 2 bad command line. */
enum { WHIRL_EXIT_OK = 0, WHIRL_EXIT_FAIL = 1, WHIRL_EXIT_USAGE = 2 };

/* One option of a subcommand: "--name" with or without a value. */
typedef struct cli_option {
  const char *name;    /* without the leading "--" */
  int takes_value;     /* 1: "--name VALUE" or "--name=VALUE" */
  const char *help;
} cli_option;

/* Parsed command line: the positional arguments and each option's value
 * (NULL when absent; "" for flags that are present). */
#define CLI_MAX_OPTIONS 24
#define CLI_MAX_POSITIONAL 4
typedef struct cli_args {
  const char *value[CLI_MAX_OPTIONS];
  const char *positional[CLI_MAX_POSITIONAL];
  int n_positional;
} cli_args;

typedef struct cli_command {
  const char *name;
  const char *synopsis;   /* "MODEL [--speed S] ..." */
  const char *summary;    /* one line */
  const char *details;    /* paragraph(s) for `whirl help NAME` */
  const cli_option *options; /* terminated by {NULL} */
  int (*run)(const struct cli_command *cmd, const cli_args *args);
} cli_command;

/* Parse argv (after the subcommand name); prints usage errors to stderr. */
int cli_parse(const cli_command *cmd, int argc, char **argv, cli_args *args);
/* Value of option `name` (NULL when absent). */
const char *cli_get(const cli_command *cmd, const cli_args *args, const char *name);

/* Print an error record as "whirl: file:line:col: message" on stderr. */
void cli_report(const whirl_error *err);
/* Load, validate and assemble MODEL; on failure reports and returns NULLs. */
int cli_load_system(const char *path, whirl_model **model, whirl_system **sys);
/* When the system has nonlinear elements (magnet stacks, oil films, ...),
 * replace it by its linearisation at the static operating point at spin
 * speed `speed` [rad/s] (gravity and static loads,
 * whirl_static_solve_nonlinear_at: an oil film carries load only when the
 * journal spins), saying so on stderr unless `quiet`; the operating point
 * goes to *q0 (n_full, malloc'd) when q0 is non-NULL.  For the linear
 * analyses: modal, Campbell, unbalance. */
int cli_linearize(const char *path, whirl_system **sys, double speed, double **q0, int quiet);
/* A warning on stderr when [lo_speed, hi_speed] [rad/s] leaves the range
 * where every speed-dependent bearing table has data (`what` names the
 * speed or range, e.g. "the speed"); silent without tables. */
void cli_warn_bearing_range(const whirl_system *sys, const char *what, double lo_speed, double hi_speed);
/* The model's nominal spin speed (operating.speed) [rad/s], 0 when not given. */
double cli_operating_speed(const whirl_model *model);
/* Write `text` to `path` atomically (creating parent directories), or to
 * stdout when path is NULL or "-". */
int cli_emit(const char *path, const char *text);
/* --quiet was not given and stderr is a terminal. */
int cli_show_progress(const cli_command *cmd, const cli_args *args);

extern const cli_command cli_cmd_modal, cli_cmd_static, cli_cmd_check;
extern const cli_command cli_cmd_unbalance;
extern const cli_command cli_cmd_balance;
extern const cli_command cli_cmd_campbell;
extern const cli_command cli_cmd_magnets;
extern const cli_command cli_cmd_sweep;
extern const cli_command cli_cmd_transient;
extern const cli_command cli_cmd_report;
extern const cli_command cli_cmd_run;

/* The subcommand called `name` (main.c's table), or NULL. */
const cli_command *cli_find_command(const char *name);
/* Check the analyses of a loaded model (its `analyses:` section) against
 * their commands' option tables: each option known (else a did-you-mean),
 * a value for an option that takes one, true/false for a flag.  Reports
 * the first problem at its file:line:col in `path` on stderr and returns
 * WHIRL_EXIT_FAIL; WHIRL_EXIT_OK otherwise (src/cli/cmd_run.c). */
int cli_check_analyses(const char *path, const whirl_model *model);

#endif
