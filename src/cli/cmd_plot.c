/* cmd_plot.c: `rootless plot TRAJECTORY.csv... --kind K --out FILE.svg|.png`:
 * figures of trajectories, drawn by gnuplot (gnuplot.c) from a script with
 * the data inline. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/plot.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless plot INPUT [MORE...] --out FILE.svg|.png|.pdf [options]\n\n"
          "Draw trajectory CSVs (of rootless simulate or plan), plan results or a bench.csv\n"
          "with gnuplot. Several inputs share the axes (nominal, pose, path, schedule) or\n"
          "get a panel each (joints, torques, joints-map).\n\n"
          "kinds (--kind), of trajectory CSVs:\n"
          "  nominal     theta_1, d_2, theta_3 of the RPR nominal mechanism against time\n"
          "              (--derivative 1: their velocities, 2: accelerations); the default\n"
          "  pose        head x, y, phi and the centre of mass against time; the default\n"
          "              for a PPR robot's CSV\n"
          "  joints      joint angles q1.. against time (--derivative 1: rates)\n"
          "  joints-map  the same as a joint-by-time heat map\n"
          "  torques     joint torques tau1.. against time\n"
          "  path        the head's path, the whole body at regular times, the start, the\n"
          "              end and the target with its tolerance\n"
          "of plan results (RESULT.json):\n"
          "  schedule    A, omega, beta, gamma over the horizon, the nodes marked\n"
          "  convergence objective and constraint violation per iteration, every start\n"
          "of a benchmark run (DIR/bench.csv):\n"
          "  profile     the Dolan-More performance profile, a curve per solver\n"
          "of a motion library (--library FILE.db, no other input):\n"
          "  motion-map  a heat map of --value forward|lateral|turn|speed|cot (default\n"
          "              forward) over two gait axes (--x, --y: amplitude, frequency,\n"
          "              phase_lag, offset; default the first two gridded), the others\n"
          "              at their first grid value or --fix AXIS=VALUE (the nearest)\n\n"
          "options:\n"
          "  --out FILE           .svg, .png or .pdf (written atomically: whole or not at all)\n"
          "  --kind K             one of the above\n"
          "  --derivative D       0 (default), 1 or 2 (nominal); 0 or 1 (joints, joints-map)\n"
          "  --label TEXT         legend label of the next input (repeatable, in order;\n"
          "                       default: the file name)\n"
          "  --title TEXT         figure title\n"
          "  --problem FILE.yaml  path: link lengths from this problem's robot.length ...\n"
          "  --set KEY=VALUE      ... with the same overrides as the run (repeatable)\n"
          "  --length L[,L2..]    ... or given directly (m): one for all links, or one each\n"
          "                       (a CSV of this rootless holds its robot: neither needed)\n"
          "  --snapshots K        path: bodies drawn at K regular times (default 6; 0: none)\n"
          "  --target X,Y,PHI     path: the target head pose (m, m, rad; PHI may be `free`)\n"
          "  --tolerance P[,H]    path: its position (m) and heading (rad) tolerance\n"
          "  --plan RESULT.json   path: the target and tolerance of a plan result\n"
          "  --time T0:T1         the kinds against time: only this time window (s)\n"
          "  --size WxH           image size in pixels\n"
          "  --script FILE.gp     also write the gnuplot script (to restyle the figure)\n"
          "  --help               this text\n\n"
          "gnuplot is run as `gnuplot` from PATH, or as $ROOTLESS_GNUPLOT.\n"
          "exit codes: 0 ok, 1 gnuplot missing or failed (or exited 0 without a whole\n"
          "figure: nothing is written then), 2 bad input (a CSV with missing columns,\n"
          "rows of the wrong length or non-finite values; a --time window without\n"
          "samples; bad options) or an output that cannot be written (a full disk),\n"
          "130 interrupted (gnuplot is stopped, nothing is written)\n");
}


/* what each kind reads and takes */
enum { IN_TRAJECTORY, IN_RESULT, IN_BENCH, IN_LIBRARY };
typedef struct Kind {
  const char *name, *what; /* --kind, and the SVG's <title> */
  int input, max_derivative, time_window;
  int (*script)(FILE *f, const Plot *p, char *err, int errlen);
} Kind;
static int path_script(FILE *f, const Plot *p, char *err, int errlen) {
  (void)err, (void)errlen;
  return rr_plot_path(f, p);
}
static const Kind kinds[NKINDS] = {
    [KIND_NOMINAL] = {"nominal", "Nominal joint displacements", IN_TRAJECTORY, 2, 1, rr_plot_nominal},
    [KIND_JOINTS] = {"joints", "Joint angles", IN_TRAJECTORY, 1, 1, rr_plot_joints},
    [KIND_TORQUES] = {"torques", "Joint torques", IN_TRAJECTORY, 0, 1, rr_plot_joints},
    [KIND_PATH] = {"path", "Head path and body", IN_TRAJECTORY, 0, 0, path_script},
    [KIND_POSE] = {"pose", "Head pose and centre of mass", IN_TRAJECTORY, 0, 1, rr_plot_pose},
    [KIND_JOINTS_MAP] = {"joints-map", "Joint angles map", IN_TRAJECTORY, 1, 1, rr_plot_joints_map},
    [KIND_SCHEDULE] = {"schedule", "Gait schedule", IN_RESULT, 0, 0, rr_plot_schedule},
    [KIND_CONVERGENCE] = {"convergence", "Solver convergence", IN_RESULT, 0, 0, rr_plot_convergence},
    [KIND_PROFILE] = {"profile", "Performance profile", IN_BENCH, 0, 0, rr_plot_profile},
    [KIND_MOTION_MAP] = {"motion-map", "Motion library map", IN_LIBRARY, 0, 0, rr_plot_motion_map},
};
#define KIND_LIST \
  "nominal, joints, torques, path, pose, joints-map, schedule, convergence, profile or motion-map"

/* the file name without directory and .csv, as a default label */
static const char *stem(const char *path, char *buf, size_t len) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  snprintf(buf, len, "%s", b);
  size_t n = strlen(buf);
  if (n > 4 && !strcmp(buf + n - 4, ".csv")) buf[n - 4] = '\0';
  if (n > 5 && !strcmp(buf + n - 5, ".json")) buf[n - 5] = '\0';
  return buf;
}


static int parse_int(const char *s, int lo, int hi, int *out) {
  double v;
  if (rr_cli_parse_double(s, &v) != 0 || v != floor(v) || v < lo || v > hi) return -1;
  *out = (int)v;
  return 0;
}

typedef struct Parsing {
  Plot *p;
  rr_FigureOpts *fo;
  int nlabels;
} Parsing;

static int on_arg(const char *arg, void *user) {
  Parsing *k = user;
  k->p->inputs[k->p->ninputs++] = arg; /* inputs has room for argc entries */
  return -1;
}

static int on_opt(int c, const char *arg, void *user) {
  Parsing *k = user;
  Plot *p = k->p;
  if (rr_figure_opt(k->fo, c, arg)) return -1;
  switch (c) {
    case 'o': p->out = arg; return -1;
    case 't': p->title = arg; return -1;
    case 'g': p->script = arg; return -1;
    case 'l': p->labels[k->nlabels++] = arg; return -1;
    case 'k': {
      int kind = 0;
      while (kind < NKINDS && strcmp(arg, kinds[kind].name) != 0) kind++;
      if (kind == NKINDS) {
        rr_cli_error("plot", "--kind '%s': expected %s", arg, KIND_LIST);
        return RR_EXIT_INPUT;
      }
      p->kind = kind;
      return -1;
    }
    case 'd':
      if (parse_int(arg, 0, 2, &p->derivative) != 0) {
        rr_cli_error("plot", "--derivative '%s': expected 0, 1 or 2", arg);
        return RR_EXIT_INPUT;
      }
      return -1;
    case 'n':
      if (parse_int(arg, 0, 1000, &p->snapshots) != 0) {
        rr_cli_error("plot", "--snapshots '%s': expected an integer in [0, 1000]", arg);
        return RR_EXIT_INPUT;
      }
      return -1;
    case 'z':
      if (sscanf(arg, "%dx%d", &p->width, &p->height) != 2 || p->width < 100 || p->height < 100 ||
          p->width > 10000 || p->height > 10000) {
        rr_cli_error("plot", "--size '%s': expected WxH in pixels, each in [100, 10000]", arg);
        return RR_EXIT_INPUT;
      }
      return -1;
    case 'w': {
      char extra;
      if (sscanf(arg, "%lf:%lf%c", &p->t_from, &p->t_to, &extra) != 2 || !isfinite(p->t_from) ||
          !isfinite(p->t_to) || !(p->t_to > p->t_from)) {
        rr_cli_error("plot", "--time '%s': expected T0:T1 with T0 < T1 (s)", arg);
        return RR_EXIT_INPUT;
      }
      return -1;
    }
    case 'L': p->library = arg; return -1;
    case 'X': p->xaxis = arg; return -1;
    case 'Y': p->yaxis = arg; return -1;
    case 'V': p->value = arg; return -1;
    case 'F': p->fixes[p->nfixes++] = arg; return -1; /* fixes has room for argc entries */
    case 'h': usage(stdout); return RR_EXIT_OK;
    default: return RR_EXIT_INPUT; /* not reached: getopt knows only ours */
  }
}

/* the command line into p and fo; -1 to go on, else the exit code */
static int parse(int argc, char **argv, Plot *p, rr_FigureOpts *fo) {
  struct option opts[32];
  int n = 0;
  opts[n++] = (struct option){"out", required_argument, NULL, 'o'};
  opts[n++] = (struct option){"kind", required_argument, NULL, 'k'};
  opts[n++] = (struct option){"derivative", required_argument, NULL, 'd'};
  opts[n++] = (struct option){"label", required_argument, NULL, 'l'};
  opts[n++] = (struct option){"title", required_argument, NULL, 't'};
  opts[n++] = (struct option){"snapshots", required_argument, NULL, 'n'};
  opts[n++] = (struct option){"size", required_argument, NULL, 'z'};
  opts[n++] = (struct option){"time", required_argument, NULL, 'w'};
  opts[n++] = (struct option){"script", required_argument, NULL, 'g'};
  opts[n++] = (struct option){"library", required_argument, NULL, 'L'};
  opts[n++] = (struct option){"x", required_argument, NULL, 'X'};
  opts[n++] = (struct option){"y", required_argument, NULL, 'Y'};
  opts[n++] = (struct option){"value", required_argument, NULL, 'V'};
  opts[n++] = (struct option){"fix", required_argument, NULL, 'F'};
  opts[n++] = (struct option){"help", no_argument, NULL, 'h'};
  n = rr_figure_add_options(opts, n);
  opts[n] = (struct option){NULL, 0, NULL, 0};
  p->kind = -1; /* by the trajectory: pose for a PPR robot, else nominal */
  p->snapshots = 6;
  Parsing k = {p, fo, 0};
  int code = rr_cli_getopt("plot", argc, argv, opts, on_opt, on_arg, &k);
  if (code >= 0) return code;
  int nlabels = k.nlabels;
  if (p->kind == KIND_MOTION_MAP ? !p->library || p->ninputs : p->ninputs == 0) {
    rr_cli_error("plot", p->kind == KIND_MOTION_MAP
                             ? "--kind motion-map draws --library FILE.db (and no other input)"
                             : "no trajectory given (usage: rootless plot TRAJECTORY.csv --out FILE.svg)");
    return RR_EXIT_INPUT;
  }
  if (p->kind != KIND_MOTION_MAP && (p->library || p->xaxis || p->yaxis || p->value || p->nfixes)) {
    rr_cli_error("plot", "--library, --x, --y, --value and --fix apply to --kind motion-map only");
    return RR_EXIT_INPUT;
  }
  if (nlabels > p->ninputs) {
    rr_cli_error("plot", "%d --label options for %d inputs", nlabels, p->ninputs);
    return RR_EXIT_INPUT;
  }
  if (!p->out) {
    rr_cli_error("plot", "no --out FILE.svg, FILE.png or FILE.pdf given");
    return RR_EXIT_INPUT;
  }
  const Kind *kd = &kinds[p->kind < 0 ? KIND_NOMINAL : p->kind];
  if (p->derivative > kd->max_derivative) {
    rr_cli_error("plot", "--derivative %d does not apply to --kind %s", p->derivative, kd->name);
    return RR_EXIT_INPUT;
  }
  if (!kd->time_window && p->t_to > p->t_from) {
    rr_cli_error("plot", "--time applies to nominal, joints, torques, pose and joints-map, not to "
                 "--kind %s", kd->name);
    return RR_EXIT_INPUT;
  }
  if (p->kind != KIND_PATH && (fo->target || fo->tolerance || fo->plan)) {
    rr_cli_error("plot", "--target, --tolerance and --plan apply to --kind path only");
    return RR_EXIT_INPUT;
  }
  return -1;
}

static int ends_with(const char *s, const char *suffix) {
  size_t n = strlen(s), k = strlen(suffix);
  return n >= k && !strcmp(s + n - k, suffix);
}

/* copy the finished script to --script FILE */
static int save_script(FILE *script, const char *path, char *err, int errlen) {
  rr_AtomicFile af;
  if (rr_atomic_open(&af, path, err, errlen) != 0) return RR_EXIT_INPUT;
  char buf[1 << 14];
  size_t k;
  rewind(script);
  while ((k = fread(buf, 1, sizeof buf, script)) > 0) fwrite(buf, 1, k, af.f);
  return rr_atomic_commit(&af, err, errlen) != 0 ? RR_EXIT_INPUT : 0;
}

/* a --time window must hold samples of every input: say which times it has */
static int check_window(const Plot *p) {
  if (!(p->t_to > p->t_from)) return 0;
  for (int i = 0; i < p->ninputs; i++) {
    const rr_Trajectory *tr = &p->traj[i];
    long n = 0;
    for (long r = 0; r < tr->nrows; r++) {
      double t = tr->v[(size_t)r * (size_t)tr->ncols];
      n += t >= p->t_from && t <= p->t_to;
    }
    if (n < 2) {
      rr_cli_error("plot", "%s: the --time window %g:%g s holds %s; the file has t = %g to %g s",
                   p->inputs[i], p->t_from, p->t_to, n ? "one sample only" : "no samples", tr->v[0],
                   tr->v[(size_t)(tr->nrows - 1) * (size_t)tr->ncols]);
      return RR_EXIT_INPUT;
    }
  }
  return 0;
}

static int draw(Plot *p, char *err, int errlen) {
  rr_FigureFormat fmt = ends_with(p->out, ".png")   ? RR_FIGURE_PNG
                        : ends_with(p->out, ".pdf") ? RR_FIGURE_PDF
                                                    : RR_FIGURE_SVG;
  if (fmt == RR_FIGURE_SVG && !ends_with(p->out, ".svg")) {
    snprintf(err, (size_t)errlen, "--out %s: the file name must end in .svg, .png or .pdf", p->out);
    return RR_EXIT_INPUT;
  }
  if (!p->width && p->kind == KIND_PATH) {
    /* the plot area (about width - 130 px: the key is below it) at the data's
     * aspect, plus the title, the x axis and two rows of key */
    p->width = 1000;
    double hgt = 870 * rr_plot_path_aspect(p) + 200;
    p->height = (int)(hgt < 380 ? 380 : hgt > 1400 ? 1400 : hgt);
  } else if (!p->width) {
    int panels = p->kind == KIND_JOINTS || p->kind == KIND_TORQUES || p->kind == KIND_JOINTS_MAP;
    p->width = 900;
    p->height = p->kind == KIND_NOMINAL || p->kind == KIND_POSE || p->kind == KIND_SCHEDULE ? 900
                : panels ? 200 + 260 * p->ninputs
                         : 600;
  }
  FILE *script = tmpfile();
  if (!script) {
    snprintf(err, (size_t)errlen, "cannot create a scratch file for the gnuplot script");
    return RR_EXIT_INTERNAL;
  }
  static const char *const nominal_what[3] = {
      "Nominal joint displacements", "Nominal joint velocities", "Nominal joint accelerations"};
  const char *what = p->kind == KIND_NOMINAL ? nominal_what[p->derivative]
                     : p->kind == KIND_JOINTS && p->derivative ? "Joint rates"
                     : p->kind == KIND_PATH && p->target.set   ? "Head path and body with the target"
                                                               : kinds[p->kind].what;
  rr_plot_terminal(script, p, fmt, what);
  int code = kinds[p->kind].script(script, p, err, errlen);
  if (!code && p->script) code = save_script(script, p->script, err, errlen);
  rr_AtomicFile af;
  if (!code && rr_atomic_open(&af, p->out, err, errlen) != 0) code = RR_EXIT_INPUT;
  else if (!code) {
    code = rr_gnuplot_run(script, af.f, p->out, fmt, err, errlen);
    if (!code && rr_atomic_commit(&af, err, errlen) != 0) code = RR_EXIT_INPUT;
    if (code) rr_atomic_abort(&af);
  }
  fclose(script);
  return code;
}

int rr_cmd_plot(int argc, char **argv) {
  Plot p = {0};
  rr_FigureOpts fo = {0};
  char err[1024];
  p.inputs = calloc((size_t)argc + 1, sizeof *p.inputs);
  p.labels = calloc((size_t)argc + 1, sizeof *p.labels);
  fo.sets = calloc((size_t)argc + 1, sizeof *fo.sets);
  p.traj = calloc((size_t)argc + 1, sizeof *p.traj);
  p.fixes = calloc((size_t)argc + 1, sizeof *p.fixes);
  int code = !p.inputs || !p.labels || !fo.sets || !p.traj || !p.fixes ? RR_EXIT_INTERNAL
                                                           : parse(argc, argv, &p, &fo);
  if (code >= 0) goto done;
  rr_CliFile *files = calloc((size_t)p.ninputs + 5, sizeof *files);
  for (int i = 0; files && i < p.ninputs; i++) files[i] = (rr_CliFile){"", p.inputs[i], 0};
  if (files) {
    files[p.ninputs] = (rr_CliFile){"--problem", fo.problem, 0};
    files[p.ninputs + 1] = (rr_CliFile){"--plan", fo.plan, 0};
    files[p.ninputs + 2] = (rr_CliFile){"--out", p.out, 1};
    files[p.ninputs + 3] = (rr_CliFile){"--script", p.script, 1};
    files[p.ninputs + 4] = (rr_CliFile){"--library", p.library, 0};
  }
  code = files ? rr_cli_distinct_files("plot", files, p.ninputs + 5) : RR_EXIT_INTERNAL;
  free(files);
  if (code) goto done;
  char stems[64][128];
  int input = kinds[p.kind < 0 ? KIND_NOMINAL : p.kind].input;
  for (int i = 0; i < p.ninputs && !code && input == IN_TRAJECTORY; i++) {
    code = rr_trajectory_read(p.inputs[i], &p.traj[i], err, sizeof err);
    if (code) rr_cli_error("plot", "%s", err);
  }
  for (int i = 0; i < p.ninputs && !code; i++)
    if (!p.labels[i]) p.labels[i] = i < 64 ? stem(p.inputs[i], stems[i], sizeof stems[i]) : p.inputs[i];
  /* the default kind: the pose for a PPR robot (its RPR coordinates are about
   * an arbitrary point), the nominal mechanism otherwise */
  if (p.kind < 0)
    p.kind = !code && !p.derivative && !strcmp(p.traj[0].nominal, "PPR") ? KIND_POSE : KIND_NOMINAL;
  if (!code && kinds[p.kind].time_window) code = check_window(&p);
  if (!code && p.kind == KIND_PATH) {
    for (int i = 1; i < p.ninputs && !code; i++)
      if (p.traj[i].nj != p.traj[0].nj) {
        rr_cli_error("plot", "%s has %d joints but %s has %d: one robot per path figure",
                     p.inputs[i], p.traj[i].nj, p.inputs[0], p.traj[0].nj);
        code = RR_EXIT_INPUT;
      }
    if (!code) code = rr_figure_lengths("plot", &fo, &p.traj[0], 1, &p.length);
    if (!code) code = rr_figure_target("plot", &fo, &p.target);
  } else if (!code && (fo.problem || fo.length || fo.nsets)) {
    rr_cli_error("plot", "--problem, --set and --length apply to --kind path only");
    code = RR_EXIT_INPUT;
  }
  if (!code) {
    code = draw(&p, err, sizeof err);
    if (code) rr_cli_error("plot", "%s", err);
  }
done:
  if (p.traj)
    for (int i = 0; i < p.ninputs; i++) rr_trajectory_free(&p.traj[i]);
  free(p.traj);
  free(p.length);
  free(p.inputs);
  free(p.labels);
  free(p.fixes);
  free(fo.sets);
  return code;
}

