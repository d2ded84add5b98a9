/* whirl: the command-line front end.  Each subcommand is one row of the
 * table below and lives in its own cmd_*.c file. */
#include <stdio.h>
#include <string.h>

#include "cli/cli_impl.h"

static const cli_command *const commands[] = {&cli_cmd_check, &cli_cmd_modal, &cli_cmd_static, &cli_cmd_unbalance,
                                               &cli_cmd_campbell, &cli_cmd_magnets, &cli_cmd_balance,
                                               &cli_cmd_transient, &cli_cmd_report,
                                               &cli_cmd_sweep, &cli_cmd_run};
#define N_COMMANDS (sizeof commands / sizeof commands[0])

const cli_command *cli_find_command(const char *name) {
  for (size_t i = 0; i < N_COMMANDS; i++)
    if (strcmp(commands[i]->name, name) == 0) return commands[i];
  return NULL;
}

static void print_usage(FILE *f) {
  fprintf(f, "usage: whirl COMMAND [ARGS]   (whirl help COMMAND for details)\n\ncommands:\n");
  for (size_t i = 0; i < N_COMMANDS; i++) fprintf(f, "  %-10s %s\n", commands[i]->name, commands[i]->summary);
  fprintf(f, "  %-10s %s\n", "help", "describe a command");
  fprintf(f, "\noptions: --version, --help\n");
}

static void print_help(const cli_command *c) {
  printf("usage: whirl %s %s\n\n%s.\n\n%s\n\noptions:\n", c->name, c->synopsis, c->summary, c->details);
  for (const cli_option *o = c->options; o->name; o++)
    printf("  --%s%s\n      %s\n", o->name, o->takes_value ? " VALUE" : "", o->help);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    print_usage(stderr);
    return WHIRL_EXIT_USAGE;
  }
  const char *name = argv[1];
  if (strcmp(name, "--version") == 0 || strcmp(name, "version") == 0) {
    printf("whirl %s\n", WHIRL_VERSION_STRING);
    return WHIRL_EXIT_OK;
  }
  if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
    print_usage(stdout);
    return WHIRL_EXIT_OK;
  }
  if (strcmp(name, "help") == 0) {
    if (argc < 3) {
      print_usage(stdout);
      return WHIRL_EXIT_OK;
    }
    const cli_command *c = cli_find_command(argv[2]);
    if (!c) {
      fprintf(stderr, "whirl help: no command '%s'\n", argv[2]);
      return WHIRL_EXIT_USAGE;
    }
    print_help(c);
    return WHIRL_EXIT_OK;
  }
  const cli_command *c = cli_find_command(name);
  if (!c) {
    fprintf(stderr, "whirl: no command '%s'\n", name);
    print_usage(stderr);
    return WHIRL_EXIT_USAGE;
  }
  for (int i = 2; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0) {
      print_help(c);
      return WHIRL_EXIT_OK;
    }
  cli_args args;
  int rc = cli_parse(c, argc - 2, argv + 2, &args);
  return rc ? rc : c->run(c, &args);
}
