/* `whirl run`: the analyses of a model file's `analyses:` section.
 *
 * Each analysis is turned into the argument vector of its command (MODEL,
 * then --key VALUE per option in file order, --key for a flag written true,
 * nothing for a flag written false, a list already joined with ',' by the
 * reader) and handed to the command's own cli_parse and run: one code path
 * with the command line, so `whirl run` does exactly what the lines printed
 * by `whirl run --dry-run` do.  Option names and their arity are checked
 * against each command's option table before anything runs (also by
 * `whirl check`), so a misspelt option is reported at its file:line:col with
 * a suggestion, and no analysis has run when the plan is wrong.  Values are
 * the commands' to judge; a command that refuses one is followed by a line
 * pointing at its analysis in the file.  Relative paths in options (out,
 * csv, torque tables, ...) are relative to the current directory, as on the
 * command line. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_impl.h"

static const cli_option run_options[] = {
    {"only", 1, "run only these analyses, NAME[,NAME...] (still in file order)"},
    {"list", 0, "list the analyses (name and command) and run nothing"},
    {"dry-run", 0, "print the equivalent command lines and run nothing"},
    {"keep-going", 0, "run the remaining analyses after one fails (the exit status is still the first failure's)"},
    {"quiet", 0, "no per-analysis lines on stderr; --quiet is also passed to every command that has it"},
    {NULL, 0, NULL}};

static int find_option(const cli_command *c, const char *name) {
  for (int i = 0; c->options[i].name; i++)
    if (strcmp(c->options[i].name, name) == 0) return i;
  return -1;
}

static int analysis_error(const char *path, whirl_srcpos at, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static int analysis_error(const char *path, whirl_srcpos at, const char *fmt, ...) {
  char msg[WHIRL_ERROR_MSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  whirl_error err;
  whirl_error_clear(&err);
  whirl_error_set(&err, WHIRL_EINVAL, path, at.line, at.col, "%s", msg);
  cli_report(&err);
  return WHIRL_EXIT_FAIL;
}

int cli_check_analyses(const char *path, const whirl_model *model) {
  for (size_t i = 0; i < model->n_analyses; i++) {
    const whirl_analysis *a = &model->analyses[i];
    const cli_command *c = cli_find_command(a->command);
    if (!c) /* whirl_analysis_commands[] names a command this program lacks */
      return analysis_error(path, a->command_pos, "analysis '%s': command '%s' is not built into this whirl", a->name,
                            a->command);
    for (size_t k = 0; k < a->n_options; k++) {
      const whirl_analysis_option *o = &a->options[k];
      int j = find_option(c, o->key);
      if (j < 0) {
        const char *names[CLI_MAX_OPTIONS];
        size_t n = 0;
        for (; c->options[n].name && n < CLI_MAX_OPTIONS; n++) names[n] = c->options[n].name;
        const char *near = whirl_closest_name(o->key, names, n);
        char hint[96] = "";
        if (near) snprintf(hint, sizeof hint, " (did you mean '%s'?)", near);
        return analysis_error(path, o->key_pos, "analysis '%s': %s has no option '%s'%s; see 'whirl help %s'", a->name,
                              c->name, o->key, hint, c->name);
      }
      if (c->options[j].takes_value && o->flag)
        return analysis_error(path, o->value_pos, "analysis '%s': option '%s' of %s takes a value, got %s", a->name,
                              o->key, c->name, o->value);
      if (!c->options[j].takes_value && !o->flag)
        return analysis_error(path, o->value_pos,
                              "analysis '%s': option '%s' of %s is a flag: write '%s: true' (or false), not '%s'",
                              a->name, o->key, c->name, o->key, o->value);
    }
  }
  return WHIRL_EXIT_OK;
}

/* The argument vector of analysis `a` after the command name: MODEL, then
 * the options.  Strings point into the model or into *store (freed by the
 * caller with free_argv). */
typedef struct built_argv {
  int argc;
  char **argv;
  char **owned; /* "--key" strings */
  int n_owned;
} built_argv;

static void free_argv(built_argv *b) {
  for (int i = 0; i < b->n_owned; i++) free(b->owned[i]);
  free(b->owned);
  free(b->argv);
  memset(b, 0, sizeof *b);
}

static int build_argv(const cli_command *c, const char *path, const whirl_analysis *a, int quiet, built_argv *b) {
  memset(b, 0, sizeof *b);
  size_t cap = 2 * a->n_options + 3;
  b->argv = calloc(cap, sizeof *b->argv);
  b->owned = calloc(a->n_options + 2, sizeof *b->owned);
  if (!b->argv || !b->owned) goto nomem;
  b->argv[b->argc++] = (char *)path;
  int has_quiet = 0;
  for (size_t k = 0; k < a->n_options; k++) {
    const whirl_analysis_option *o = &a->options[k];
    if (strcmp(o->key, "quiet") == 0) has_quiet = 1;
    if (o->flag && strcmp(o->value, "true") != 0) continue; /* false: the flag is left out */
    size_t len = strlen(o->key) + 3;
    char *opt = malloc(len);
    if (!opt) goto nomem;
    snprintf(opt, len, "--%s", o->key);
    b->owned[b->n_owned++] = opt;
    b->argv[b->argc++] = opt;
    if (!o->flag) b->argv[b->argc++] = o->value;
  }
  if (quiet && !has_quiet && find_option(c, "quiet") >= 0) b->argv[b->argc++] = "--quiet";
  return WHIRL_EXIT_OK;
nomem:
  free_argv(b);
  fprintf(stderr, "whirl run: out of memory\n");
  return WHIRL_EXIT_FAIL;
}

/* One word for a POSIX shell: bare when it has only safe characters, else
 * in single quotes ('\'' for a quote). */
static void print_word(FILE *f, const char *s) {
  int safe = *s != '\0';
  for (const char *p = s; *p && safe; p++)
    safe = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
           strchr("-_./:,=+@%", *p) != NULL;
  if (safe) {
    fputs(s, f);
    return;
  }
  fputc('\'', f);
  for (const char *p = s; *p; p++)
    if (*p == '\'')
      fputs("'\\''", f);
    else
      fputc(*p, f);
  fputc('\'', f);
}

static void print_command_line(FILE *f, const cli_command *c, const built_argv *b) {
  fprintf(f, "whirl %s", c->name);
  for (int i = 0; i < b->argc; i++) {
    fputc(' ', f);
    print_word(f, b->argv[i]);
  }
  fputc('\n', f);
}

/* selected[i] = 1 for the analyses --only names (all when absent); 0 or
 * WHIRL_EXIT_USAGE with the message printed. */
static int select_analyses(const whirl_model *m, const char *only, const char *path, unsigned char *selected) {
  memset(selected, only ? 0 : 1, m->n_analyses);
  if (!only) return WHIRL_EXIT_OK;
  const char *p = only;
  for (;;) {
    size_t len = strcspn(p, ",");
    size_t i = 0;
    while (i < m->n_analyses && !(strlen(m->analyses[i].name) == len && strncmp(m->analyses[i].name, p, len) == 0))
      i++;
    if (i == m->n_analyses) {
      char word[WHIRL_NAME_MAX];
      snprintf(word, sizeof word, "%.*s", (int)(len < sizeof word ? len : sizeof word - 1), p);
      const char **names = malloc((m->n_analyses ? m->n_analyses : 1) * sizeof *names);
      const char *near = NULL;
      if (names) {
        for (size_t k = 0; k < m->n_analyses; k++) names[k] = m->analyses[k].name;
        near = whirl_closest_name(word, names, m->n_analyses);
      }
      if (len == 0)
        fprintf(stderr, "whirl run: --only: empty analysis name in '%s'\n", only);
      else if (near)
        fprintf(stderr, "whirl run: --only: %s has no analysis '%s' (did you mean '%s'?)\n", path, word, near);
      else
        fprintf(stderr, "whirl run: --only: %s has no analysis '%s' (whirl run --list %s lists them)\n", path, word,
                path);
      free(names);
      return WHIRL_EXIT_USAGE;
    }
    selected[i] = 1;
    if (p[len] == '\0') break;
    p += len + 1;
  }
  return WHIRL_EXIT_OK;
}

static int run_run(const cli_command *cmd, const cli_args *args) {
  if (args->n_positional != 1) {
    fprintf(stderr, "usage: whirl run %s\n", cmd->synopsis);
    return WHIRL_EXIT_USAGE;
  }
  const char *path = args->positional[0];
  int list = cli_get(cmd, args, "list") != NULL, dry = cli_get(cmd, args, "dry-run") != NULL;
  int keep_going = cli_get(cmd, args, "keep-going") != NULL, quiet = cli_get(cmd, args, "quiet") != NULL;
  whirl_model *m = NULL;
  whirl_error err;
  whirl_error_clear(&err);
  if (whirl_model_load(path, &m, &err) != WHIRL_OK) {
    cli_report(&err);
    return WHIRL_EXIT_FAIL;
  }
  int rc = cli_check_analyses(path, m);
  if (rc) {
    whirl_model_free(m);
    return rc;
  }
  if (m->n_analyses == 0 && !list) {
    fprintf(stderr, "whirl run: %s has no analyses (add an 'analyses:' section; see docs/model-format.md)\n", path);
    whirl_model_free(m);
    return WHIRL_EXIT_FAIL;
  }
  unsigned char *selected = malloc(m->n_analyses ? m->n_analyses : 1);
  if (!selected) {
    whirl_model_free(m);
    return WHIRL_EXIT_FAIL;
  }
  if ((rc = select_analyses(m, cli_get(cmd, args, "only"), path, selected)) != 0) goto done;
  size_t n_sel = 0;
  for (size_t i = 0; i < m->n_analyses; i++) n_sel += selected[i];
  size_t done_count = 0;
  for (size_t i = 0; i < m->n_analyses; i++) {
    if (!selected[i]) continue;
    const whirl_analysis *a = &m->analyses[i];
    const cli_command *c = cli_find_command(a->command); /* present: checked above */
    if (list) {
      printf("%-24s %s\n", a->name, a->command);
      continue;
    }
    built_argv b;
    if ((rc = build_argv(c, path, a, quiet, &b)) != 0) goto done;
    if (dry) {
      print_command_line(stdout, c, &b);
      free_argv(&b);
      continue;
    }
    done_count++;
    if (!quiet) {
      fprintf(stderr, "whirl run: [%zu/%zu] %s: ", done_count, n_sel, a->name);
      print_command_line(stderr, c, &b);
    }
    fflush(stdout);
    cli_args cargs;
    int r = cli_parse(c, b.argc, b.argv, &cargs);
    if (r == 0) r = c->run(c, &cargs);
    fflush(stdout);
    free_argv(&b);
    if (r != 0) {
      analysis_error(path, a->pos, "analysis '%s' (%s) failed with exit status %d%s", a->name, a->command, r,
                     r == WHIRL_EXIT_USAGE ? ": an option value above was refused" : "");
      if (rc == 0) rc = r;
      if (!keep_going) break;
    }
  }
done:
  free(selected);
  whirl_model_free(m);
  return rc;
}

const cli_command cli_cmd_run = {
    "run", "MODEL [--only NAME[,NAME...]] [--list] [--dry-run] [--keep-going] [--quiet]",
    "run the analyses listed in the model file's analyses: section",
    "Runs the entries of MODEL's 'analyses:' section in file order, each exactly as the\n"
    "command line 'whirl COMMAND MODEL --option value ...' would (--dry-run prints those\n"
    "lines). An entry is\n"
    "  - name: spindown            # optional, unique, [A-Za-z0-9_-]+ (default COMMAND-K)\n"
    "    command: transient        # modal, static, campbell, unbalance, transient, sweep,\n"
    "                              # magnets, report or balance\n"
    "    options:                  # the command's long options without '--'\n"
    "      t-end: 300s\n"
    "      speed0: 314rad/s\n"
    "      probe: [1, 4]           # a list is one value joined with ',' (--probe 1,4)\n"
    "      json: true              # a flag: true gives it, false leaves it out\n"
    "      out: out/spindown       # relative paths: to the current directory\n"
    "Before anything runs, every option name (and whether it takes a value) is checked\n"
    "against its command, errors at file:line:col of the model (whirl check does the same).\n"
    "Outputs go where each command puts them; stdout is the commands' stdout in order, and\n"
    "a line per analysis goes to stderr unless --quiet.\n"
    "Exit status: 0 when every analysis succeeded, else the first failing analysis's status\n"
    "(the run stops there unless --keep-going); 1 for an error in the model file, 2 for a bad\n"
    "whirl run command line (an unknown --only name).",
    run_options, run_run};
