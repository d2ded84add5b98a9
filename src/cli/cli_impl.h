/* whirl command line: shared pieces of the subcommands (private). */
#ifndef WHIRL_CLI_IMPL_H
#define WHIRL_CLI_IMPL_H

#include <math.h>
#include <stdio.h>

#include "whirl/error.h"
#include "whirl/modal.h"
#include "whirl/model.h"
#include "whirl/response.h"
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
/* Create the directory part of `path` (nothing for a bare file name);
 * reports and returns WHIRL_EXIT_FAIL when it cannot. */
int cli_make_parent(const char *path);
/* Report a failed output step: err as it is, or "out of memory" when status
 * `s` came without a message (a failed malloc).  Returns WHIRL_EXIT_FAIL. */
int cli_fail(whirl_status s, whirl_error *err);

/* v, or 0 when |v| is below half the printed resolution: tables print
 * round-off (an undamped model's log decrement ~1e-14) as 0, not -0 */
static inline double cli_tidy(double v, double resolution) { return fabs(v) < 0.5 * resolution ? 0.0 : v; }
/* "dir/name.svg" + "_polar" -> "dir/name_polar.svg"; "dir" + "a.csv" ->
 * "dir/a.csv" (both malloc'd, NULL when out of memory). */
char *cli_with_suffix(const char *path, const char *suffix);
char *cli_join_path(const char *dir, const char *name);
/* --quiet was not given and stderr is a terminal. */
int cli_show_progress(const cli_command *cmd, const cli_args *args);

/* ---- option values shared by several subcommands; a bad value is reported
 * as "whirl CMD: --NAME: ..." on stderr ---- */
/* Positive integer 1..max; 0 when `text` is not one. */
long cli_parse_count(const char *text, long max);
/* "300s", "250ms", "20us", "2min" (blanks before the unit allowed) ->
 * seconds; -1 malformed, -2 a number without unit (refused like a bare speed). */
int cli_parse_time(const char *text, double *sec);
/* Option `name` as a positive time: 1 when absent, 0 when parsed, -1 when
 * bad (reported). */
int cli_time_option(const cli_command *cmd, const cli_args *args, const char *name, double *sec);
/* Option `name` as a speed sweep (whirl_parse_speed_range) into *speeds
 * (malloc'd) and *n: 1 when absent, 0 when parsed, -1 when bad (reported). */
int cli_speeds_option(const cli_command *cmd, const cli_args *args, const char *name, double **speeds, size_t *n);
/* Every speed above the one before. */
int cli_increasing(const double *v, size_t n);
/* --operating MIN:MAX (MIN > 0) into *op: 1 when absent, 0 when parsed,
 * -1 when bad (reported). */
int cli_operating_option(const cli_command *cmd, const cli_args *args, whirl_operating_range *op);
/* Option `name` as one of `words` (NULL-terminated): its index in *choice,
 * left as it is when the option is absent.  Otherwise "expected a, b or c,
 * got 'V'" and WHIRL_EXIT_USAGE. */
int cli_keyword(const cli_command *cmd, const cli_args *args, const char *name, const char *const *words,
                int *choice);
/* --method auto|dense|sparse of the eigensolver (modal, Campbell) into *m,
 * unchanged when absent; WHIRL_EXIT_USAGE when bad (reported). */
int cli_modal_method_option(const cli_command *cmd, const cli_args *args, whirl_modal_method *m);
/* --probe: comma-separated node ids to FE node indexes (*out malloc'd).  A
 * malformed list is WHIRL_EXIT_USAGE; an id the model lacks is reported as
 * "WHERE has no node with id N" (`where`: the model file, or "the model")
 * and WHIRL_EXIT_FAIL. */
int cli_parse_probes(const cli_command *cmd, const char *text, const whirl_model *md, const char *where,
                     size_t **out, size_t *n);
/* The unbalance nodes, each once, in model order (*out malloc'd); a model
 * without unbalances gives every node when `all_if_none`, else none. */
int cli_unbalance_probes(const whirl_model *md, int all_if_none, size_t **out, size_t *n);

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
