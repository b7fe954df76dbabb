/* main.c: `rootless COMMAND ...`: dispatch to one file per subcommand. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"

typedef struct Command {
  const char *name;
  rr_CommandFn fn;
  const char *summary;
} Command;

static const Command commands[] = {
    {"simulate", rr_cmd_simulate, "integrate a problem's gait and write its trajectory (CSV)"},
    {"analyze", rr_cmd_analyze, "the Eq. 6-11 decomposition at a time, and its checks along a run"},
    {"plan", rr_cmd_plan, "find the gait that takes the head to a target pose (Ipopt; single or multiple shooting)"},
    {"bench", rr_cmd_bench, "every problem of a set with every solver: bench.csv and a summary"},
    {"library", rr_cmd_library, "gait libraries in SQLite: build (parallel, resumable, MPI), query, export"},
    {"plot", rr_cmd_plot, "figures of trajectory CSVs (SVG or PNG, drawn by gnuplot)"},
    {"animate", rr_cmd_animate, "a trajectory as a self-contained HTML animation"},
};
#define NCOMMANDS ((int)(sizeof commands / sizeof commands[0]))

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless COMMAND [ARGS...]\n"
          "       rootless COMMAND --help\n"
          "       rootless --version\n\n"
          "Gait planning for rootless redundant (snake) robots on a dynamic nominal mechanism.\n\n"
          "commands:\n");
  for (int i = 0; i < NCOMMANDS; i++) fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
  fprintf(f,
          "\nexit codes:\n"
          "  0    success\n"
          "  1    internal error (out of memory, a bug), or a helper program missing or\n"
          "       failing (gnuplot for plot)\n"
          "  2    bad input: usage, problem file (FILE:LINE:COL: key: reason), unusable output\n"
          "       path or standard output\n"
          "  3    numerical failure: integrator, singularity, non-finite output, solver;\n"
          "       target not reached\n"
          "  130  interrupted (SIGINT, SIGTERM, SIGHUP); no output file is left behind, but for\n"
          "       plan's best finished start, written marked \"partial\": true\n\n"
          "The model is described in docs/MODEL.md, problem keys in docs/problem-files.md\n"
          "(installed in share/doc/rootless; man rootless for every command).\n");
}

/* A closed standard stream (`rootless simulate p.yaml >&-`) would be the
 * first descriptor the next open returns, so that a temporary file or a
 * database became "standard output". Each closed one is opened on
 * /dev/null: read-only for standard output, so that every write to it fails
 * (EBADF) and is reported like any other unusable standard output. */
static void standard_fds(void) {
  for (int fd = 0; fd <= 2; fd++)
    if (fcntl(fd, F_GETFD) == -1) {
      int got = open("/dev/null", fd == 2 ? O_WRONLY : O_RDONLY);
      if (got >= 0 && got != fd) close(got); /* cannot happen: the lowest free is fd */
    }
}

/* Whatever a command printed to standard output (analyze's report, library
 * query and info, --help) must have reached it: a full disk or a closed pipe
 * is an unusable output, exit 2, never a silent 0. */
static int stdout_checked(const char *cmd, int code) {
  /* a command that gave up after a signal (a FIFO's open interrupted, say)
   * was interrupted, whatever its failure looked like */
  if (rr_cli_interrupted && code != RR_EXIT_OK) code = RR_EXIT_INTERRUPTED;
  errno = 0;
  /* a command that failed has said why (simulate and plan check their own
   * writes to standard output) */
  /* closed here, not by exit(), so that a failure of the close is heard too */
  if (fflush(stdout) == 0 && !ferror(stdout) && fclose(stdout) == 0) return code;
  if (code != RR_EXIT_OK) return code;
  int e = errno;
  fprintf(stderr, "rootless%s%s: writing standard output failed%s%s\n", cmd ? " " : "",
          cmd ? cmd : "", e ? ": " : "", e == EBADF ? "it is closed" : e ? strerror(e) : "");
  return RR_EXIT_INPUT;
}

int main(int argc, char **argv) {
  standard_fds();
  rr_cli_signals_install();

  if (argc < 2) {
    usage(stderr);
    return RR_EXIT_INPUT;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    usage(stdout);
    return stdout_checked(NULL, RR_EXIT_OK);
  }
  if (!strcmp(argv[1], "--version")) {
    printf("rootless %s\n", ROOTLESS_VERSION);
    return stdout_checked(NULL, RR_EXIT_OK);
  }
  for (int i = 0; i < NCOMMANDS; i++)
    if (!strcmp(argv[1], commands[i].name))
      return stdout_checked(commands[i].name, commands[i].fn(argc - 1, argv + 1));
  fprintf(stderr, "rootless: unknown command '%s' (try rootless --help)\n", argv[1]);
  return RR_EXIT_INPUT;
}
