/* cmd_animate.c: `rootless animate TRAJECTORY.csv --out FILE.html`: the
 * motion as one self-contained HTML page (animate_html.c). */
#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless animate TRAJECTORY.csv --out FILE.html [options]\n\n"
          "Write one self-contained HTML page (inline script and data, no network) that\n"
          "plays the robot's motion on a canvas: play/pause (or the space bar), a time\n"
          "slider, playback speed, the head's path as a trail, and the target when given.\n"
          "Query parameters: FILE.html?t=T shows time T paused; ?speed=S; ?play=0|1;\n"
          "?w=W&h=H fixes the canvas size (CSS pixels).\n\n"
          "options:\n"
          "  --out FILE.html      where to write it (atomically: whole or not at all)\n"
          "  --problem FILE.yaml  link lengths from this problem's robot.length ...\n"
          "  --set KEY=VALUE      ... with the same overrides as the run (repeatable)\n"
          "  --length L[,L2..]    ... or given directly (m): one for all links, or one each\n"
          "  --target X,Y,PHI     the target head pose (m, m, rad; PHI may be `free`)\n"
          "  --tolerance P[,H]    its position (m) and heading (rad) tolerance\n"
          "  --plan RESULT.json   the target and tolerance of a plan result\n"
          "  --title TEXT         shown in the page (default: the CSV's name)\n"
          "  --help               this text\n\n"
          "exit codes: 0 ok, 2 bad input (a CSV with missing columns, rows of the wrong\n"
          "length or non-finite values; bad options; an unusable output path)\n");
}

typedef struct Args {
  const char *input, *out, *title;
  rr_FigureOpts fo;
} Args;

static int on_opt(int c, const char *arg, void *user) {
  Args *a = user;
  if (rr_figure_opt(&a->fo, c, arg)) return -1;
  switch (c) {
    case 'o': a->out = arg; return -1;
    case 't': a->title = arg; return -1;
    case 'h': usage(stdout); return RR_EXIT_OK;
    default: return RR_EXIT_INPUT; /* not reached: getopt knows only ours */
  }
}

static int on_arg(const char *arg, void *user) {
  Args *a = user;
  if (a->input) {
    rr_cli_error("animate", "one trajectory per page ('%s' and '%s')", a->input, arg);
    return RR_EXIT_INPUT;
  }
  a->input = arg;
  return -1;
}

static int parse(int argc, char **argv, Args *a) {
  struct option opts[16];
  int n = 0;
  opts[n++] = (struct option){"out", required_argument, NULL, 'o'};
  opts[n++] = (struct option){"title", required_argument, NULL, 't'};
  opts[n++] = (struct option){"help", no_argument, NULL, 'h'};
  n = rr_figure_add_options(opts, n);
  opts[n] = (struct option){NULL, 0, NULL, 0};
  int code = rr_cli_getopt("animate", argc, argv, opts, on_opt, on_arg, a);
  if (code >= 0) return code;
  if (!a->input) {
    rr_cli_error("animate", "no trajectory given (usage: rootless animate TRAJECTORY.csv --out FILE.html)");
    return RR_EXIT_INPUT;
  }
  if (!a->out) {
    rr_cli_error("animate", "no --out FILE.html given");
    return RR_EXIT_INPUT;
  }
  return -1;
}

int rr_cmd_animate(int argc, char **argv) {
  Args a = {0};
  rr_Trajectory tr = {0};
  double *length = NULL;
  char err[1024];
  a.fo.sets = calloc((size_t)argc + 1, sizeof *a.fo.sets);
  int code = a.fo.sets ? parse(argc, argv, &a) : RR_EXIT_INTERNAL;
  if (code >= 0) goto done;
  const rr_CliFile files[] = {{"", a.input, 0}, {"--problem", a.fo.problem, 0},
                              {"--plan", a.fo.plan, 0}, {"--out", a.out, 1}};
  if ((code = rr_cli_distinct_files("animate", files, 4)) != 0) goto done;
  code = rr_trajectory_read(a.input, &tr, err, sizeof err);
  if (code) {
    rr_cli_error("animate", "%s", err);
    goto done;
  }
  rr_FigureTarget target;
  if ((code = rr_figure_lengths("animate", &a.fo, &tr, 1, &length)) != 0) goto done;
  if ((code = rr_figure_target("animate", &a.fo, &target)) != 0) goto done;
  /* the default title: the file name without directory and .csv */
  char stem[256];
  if (!a.title) {
    const char *b = strrchr(a.input, '/');
    snprintf(stem, sizeof stem, "%s", b ? b + 1 : a.input);
    size_t n = strlen(stem);
    if (n > 4 && !strcmp(stem + n - 4, ".csv")) stem[n - 4] = '\0';
    a.title = stem;
  }
  rr_AtomicFile af;
  if (rr_atomic_open(&af, a.out, err, sizeof err) != 0) {
    rr_cli_error("animate", "--out: %s", err);
    code = RR_EXIT_INPUT;
    goto done;
  }
  errno = 0;
  if (rr_animate_write(af.f, &tr, length, &target, a.title) != 0) {
    /* a full disk, a file size limit: say which (README: exit 2) */
    int e = errno ? errno : EIO;
    rr_cli_error("animate", "--out: writing '%s' failed: %s", a.out, strerror(e));
    rr_atomic_abort(&af);
    code = RR_EXIT_INPUT;
  } else if (rr_atomic_commit(&af, err, sizeof err) != 0) {
    rr_cli_error("animate", "--out: %s", err);
    code = RR_EXIT_INPUT;
  }
done:
  rr_trajectory_free(&tr);
  free(length);
  free(a.fo.sets);
  return code;
}
