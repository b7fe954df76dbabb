/* cmd_plot.c: `rootless plot TRAJECTORY.csv... --kind K --out FILE.svg|.png`:
 * figures of trajectories, drawn by gnuplot (gnuplot.c) from a script with
 * the data inline. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless plot TRAJECTORY.csv [MORE.csv...] --out FILE.svg|.png|.pdf [options]\n\n"
          "Draw trajectory CSVs (of rootless simulate or plan) with gnuplot. Several inputs\n"
          "share the axes (nominal, path) or get a panel each (joints, torques).\n\n"
          "kinds (--kind):\n"
          "  nominal   theta_1, d_2, theta_3 of the RPR nominal mechanism against time\n"
          "            (--derivative 1: their velocities, 2: accelerations)\n"
          "  joints    joint angles q1.. against time (--derivative 1: rates)\n"
          "  torques   joint torques tau1.. against time\n"
          "  path      the head's path, the whole body at regular times, the start, the end\n"
          "            and the target with its tolerance (needs the link lengths)\n\n"
          "options:\n"
          "  --out FILE           .svg, .png or .pdf (written atomically: whole or not at all)\n"
          "  --kind K             nominal (default), joints, torques, path\n"
          "  --derivative D       0 (default), 1 or 2 (nominal); 0 or 1 (joints)\n"
          "  --label TEXT         legend label of the next input (repeatable, in order;\n"
          "                       default: the file name)\n"
          "  --title TEXT         figure title\n"
          "  --problem FILE.yaml  link lengths from this problem's robot.length ...\n"
          "  --set KEY=VALUE      ... with the same overrides as the run (repeatable)\n"
          "  --length L[,L2..]    ... or given directly (m): one for all links, or one each\n"
          "  --snapshots K        path: bodies drawn at K regular times (default 6; 0: none)\n"
          "  --target X,Y,PHI     path: the target head pose (m, m, rad; PHI may be `free`)\n"
          "  --tolerance P[,H]    path: its position (m) and heading (rad) tolerance\n"
          "  --plan RESULT.json   path: the target and tolerance of a plan result\n"
          "  --time T0:T1         nominal, joints, torques: only this time window (s)\n"
          "  --size WxH           image size in pixels\n"
          "  --script FILE.gp     also write the gnuplot script (to restyle the figure)\n"
          "  --help               this text\n\n"
          "gnuplot is run as `gnuplot` from PATH, or as $ROOTLESS_GNUPLOT.\n"
          "exit codes: 0 ok, 1 gnuplot missing or failed (or exited 0 without a whole\n"
          "figure: nothing is written then), 2 bad input (a CSV with missing\n"
          "columns, rows of the wrong length or non-finite values; bad options)\n");
}

enum { KIND_NOMINAL, KIND_JOINTS, KIND_TORQUES, KIND_PATH, NKINDS };
static const char *const kind_names[NKINDS] = {"nominal", "joints", "torques", "path"};
#define KIND_LIST "nominal, joints, torques or path"

/* line colours, one per input (or per joint in the joints panels) */
static const char *const colours[] = {"#1f4fd0", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                      "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
#define NCOLOURS ((int)(sizeof colours / sizeof colours[0]))
static const char *colour(int i) { return colours[i % NCOLOURS]; }

typedef struct Plot {
  int kind, derivative, snapshots, width, height;
  double t_from, t_to;           /* --time window; t_to <= t_from: the whole run */
  const char *title, *out, *script;
  int ninputs;
  const char **inputs, **labels; /* (ninputs) */
  rr_Trajectory *traj;           /* (ninputs) */
  double *length;                /* (N) path only */
  rr_FigureTarget target;
} Plot;

/* the file name without directory and .csv, as a default label */
static const char *stem(const char *path, char *buf, size_t len) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  snprintf(buf, len, "%s", b);
  size_t n = strlen(buf);
  if (n > 4 && !strcmp(buf + n - 4, ".csv")) buf[n - 4] = '\0';
  return buf;
}

/* a datablock $NAME with time and the given columns of one trajectory */
static void put_columns(FILE *f, const char *name, const rr_Trajectory *tr, const int *cols, int n) {
  fprintf(f, "$%s << EOD\n", name);
  for (long r = 0; r < tr->nrows; r++) {
    const double *row = tr->v + (size_t)r * (size_t)tr->ncols;
    fprintf(f, "%.10g", row[0]);
    for (int k = 0; k < n; k++) fprintf(f, " %.10g", row[cols[k]]);
    fputc('\n', f);
  }
  fputs("EOD\n", f);
}

/* the SVG's <title> (gnuplot's default: "Gnuplot"): --title, or what the
 * figure shows. The svg terminal's `name` takes letters, digits and _ only,
 * so every other run of characters becomes one _ */
static void figure_name(const Plot *p, char *buf, size_t len) {
  static const char *const what[3] = {"displacements", "velocities", "accelerations"};
  char text[256];
  if (p->title) snprintf(text, sizeof text, "%s", p->title);
  else if (p->kind == KIND_NOMINAL) snprintf(text, sizeof text, "Nominal joint %s", what[p->derivative]);
  else if (p->kind == KIND_JOINTS) snprintf(text, sizeof text, p->derivative ? "Joint rates" : "Joint angles");
  else if (p->kind == KIND_TORQUES) snprintf(text, sizeof text, "Joint torques");
  else snprintf(text, sizeof text, "Head path and body%s", p->target.set ? " with the target" : "");
  size_t n = 0;
  for (const char *c = text; *c && n + 2 < len; c++) {
    int ok = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9');
    if (ok) buf[n++] = *c;
    else if (n > 0 && buf[n - 1] != '_') buf[n++] = '_';
  }
  while (n > 0 && buf[n - 1] == '_') n--;
  buf[n] = '\0';
  if (n == 0) snprintf(buf, len, "rootless_plot");
}

static void put_terminal(FILE *f, const Plot *p, rr_FigureFormat fmt) {
  if (fmt == RR_FIGURE_PNG) {
    fprintf(f, "set terminal pngcairo size %d,%d enhanced font 'Sans,11' background rgb 'white'\n",
            p->width, p->height);
  } else if (fmt == RR_FIGURE_PDF) {
    /* the same figure as the PNG's, at 96 pixels an inch */
    fprintf(f, "set terminal pdfcairo size %.4gin,%.4gin enhanced font 'Sans,9' background rgb 'white'\n",
            p->width / 96.0, p->height / 96.0);
  } else {
    char name[128];
    figure_name(p, name, sizeof name);
    fprintf(f,
            "set terminal svg size %d,%d dynamic enhanced font 'Sans,12' background rgb 'white' "
            "name '%s'\n",
            p->width, p->height, name);
  }
  fputs("set encoding utf8\nset grid lc rgb '#dddddd' lw 1\nset border lc rgb '#444444'\n"
        "set key box opaque samplen 2 spacing 1.1\n",
        f);
}

/* a title: the user's drawn as typed, ours with enhanced-text subscripts */
static void put_title(FILE *f, const char *cmd, const Plot *p, const char *fallback) {
  fprintf(f, "%s ", cmd);
  rr_gp_string(f, p->title ? p->title : fallback);
  fputs(p->title ? " noenhanced\n" : "\n", f);
}

/* the --time window, when given */
static void put_xrange(FILE *f, const Plot *p) {
  if (p->t_to > p->t_from) fprintf(f, "set xrange [%.10g:%.10g]\n", p->t_from, p->t_to);
}

/* Figs. 2-4: theta_1, d_2, theta_3 (or their rates) against time, inputs overlaid */
static int script_nominal(FILE *f, const Plot *p, char *err, int errlen) {
  static const char *const names[3][3] = {
      {"th1", "d2", "th3"}, {"dth1", "dd2", "dth3"}, {"ddth1", "ddd2", "ddth3"}};
  static const char *const ylabels[3][3] = {
      {"θ_1 (rad)", "d_2 (m)", "θ_3 (rad)"},
      {"dθ_1/dt (rad/s)", "dd_2/dt (m/s)", "dθ_3/dt (rad/s)"},
      {"d^2θ_1/dt^2 (rad/s^2)", "d^2d_2/dt^2 (m/s^2)", "d^2θ_3/dt^2 (rad/s^2)"}};
  static const char *const what[3] = {"displacements", "velocities", "accelerations"};
  const char *const *need = names[p->derivative];
  for (int i = 0; i < p->ninputs; i++) {
    const char *req[4] = {need[0], need[1], need[2], NULL};
    int code = rr_trajectory_require(&p->traj[i], req, err, errlen);
    if (code) return code;
    int cols[3];
    for (int k = 0; k < 3; k++) cols[k] = rr_trajectory_col(&p->traj[i], need[k]);
    char name[16];
    snprintf(name, sizeof name, "D%d", i);
    put_columns(f, name, &p->traj[i], cols, 3);
  }
  char fallback[256];
  snprintf(fallback, sizeof fallback, "Nominal joint %s (RPR: θ_1, d_2, θ_3)", what[p->derivative]);
  put_title(f, "set multiplot layout 3,1 title", p, fallback);
  /* drawn last input first, so the first lies on top; the key keeps the order */
  fputs("set lmargin 14\nset key top right invert\n", f);
  put_xrange(f, p);
  for (int k = 0; k < 3; k++) {
    fprintf(f, "set ylabel '%s'\n", ylabels[p->derivative][k]);
    fprintf(f, k == 2 ? "set xlabel 't (s)'\n" : "unset xlabel\n");
    if (k > 0 && p->ninputs > 1) fputs("unset key\n", f);
    fputs("plot ", f);
    for (int i = p->ninputs - 1; i >= 0; i--) {
      fprintf(f, "%s$D%d using 1:%d with lines lw 1.5 lc rgb '%s' title ",
              i < p->ninputs - 1 ? ", " : "", i, k + 2, colour(i));
      rr_gp_string(f, p->labels[i]);
      fputs(" noenhanced", f);
    }
    fputc('\n', f);
  }
  fputs("unset multiplot\n", f);
  return 0;
}

/* joint angles, rates or torques against time: a panel per input */
static int script_joints(FILE *f, const Plot *p, char *err, int errlen) {
  const char *prefix = p->kind == KIND_TORQUES ? "tau" : p->derivative ? "dq" : "q";
  const char *ylabel = p->kind == KIND_TORQUES ? "joint torque (N m)"
                       : p->derivative         ? "joint rate (rad/s)"
                                               : "joint angle (rad)";
  for (int i = 0; i < p->ninputs; i++) {
    const rr_Trajectory *tr = &p->traj[i];
    int *cols = malloc((size_t)tr->nj * sizeof *cols);
    if (!cols) return RR_EXIT_INTERNAL;
    for (int j = 0; j < tr->nj; j++) {
      char name[32];
      snprintf(name, sizeof name, "%s%d", prefix, j + 1);
      if ((cols[j] = rr_trajectory_col(tr, name)) < 0) {
        snprintf(err, (size_t)errlen, "%s: no column '%s' (is this a rootless trajectory CSV?)",
                 tr->source, name);
        free(cols);
        return RR_EXIT_INPUT;
      }
    }
    char name[16];
    snprintf(name, sizeof name, "D%d", i);
    put_columns(f, name, tr, cols, tr->nj);
    free(cols);
  }
  const char *fallback = p->kind == KIND_TORQUES ? "Joint torques"
                         : p->derivative         ? "Joint rates"
                                                 : "Joint angles";
  char cmd[64];
  snprintf(cmd, sizeof cmd, "set multiplot layout %d,1 title", p->ninputs);
  put_title(f, cmd, p, fallback);
  fprintf(f, "set lmargin 12\nset rmargin 12\nset key outside right top\n"
             "set ylabel '%s'\nset xlabel 't (s)'\n",
          ylabel);
  put_xrange(f, p);
  for (int i = 0; i < p->ninputs; i++) {
    const rr_Trajectory *tr = &p->traj[i];
    if (p->ninputs > 1) {
      fputs("set title ", f);
      rr_gp_string(f, p->labels[i]);
      fputs(" noenhanced\n", f);
    }
    fputs("plot ", f);
    for (int j = 0; j < tr->nj; j++)
      fprintf(f, "%s$D%d using 1:%d with lines lw 1.2 lc rgb '%s' title '%s%d'", j ? ", " : "", i,
              j + 2, colour(j), prefix, j + 1);
    fputc('\n', f);
  }
  fputs("unset multiplot\n", f);
  return 0;
}

/* the row nearest time t */
static long nearest_row(const rr_Trajectory *tr, double t) {
  long lo = 0, hi = tr->nrows - 1;
  while (hi - lo > 1) {
    long mid = (lo + hi) / 2;
    if (tr->v[(size_t)mid * (size_t)tr->ncols] <= t) lo = mid;
    else hi = mid;
  }
  double tl = tr->v[(size_t)lo * (size_t)tr->ncols], th = tr->v[(size_t)hi * (size_t)tr->ncols];
  return t - tl <= th - t ? lo : hi;
}

/* the target: its tolerance circle, heading arrow and heading tolerance lines;
 * a free heading (NaN) has the circle alone, its $TH a single point and no $TA.
 * Every datablock must end in EOD: an open one swallows the rest of the script
 * as data, and gnuplot then draws nothing and still exits 0. */
static void script_target(FILE *f, const Plot *p, double scale) {
  const rr_FigureTarget *t = &p->target;
  double x = t->pose[0], y = t->pose[1], phi = t->pose[2];
  double len = fmax(scale, 1.5 * t->position_tol);
  fputs("$TC << EOD\n", f);
  if (t->position_tol > 0)
    for (int k = 0; k <= 72; k++) {
      double a = 2 * 3.14159265358979323846 * k / 72;
      fprintf(f, "%.10g %.10g\n", x + t->position_tol * cos(a), y + t->position_tol * sin(a));
    }
  else
    fprintf(f, "%.10g %.10g\n", x, y);
  fputs("EOD\n$TH << EOD\n", f);
  if (t->heading_tol > 0 && !isnan(phi))
    for (int s = -1; s <= 1; s += 2)
      fprintf(f, "%.10g %.10g\n%.10g %.10g\n\n", x, y, x + len * cos(phi + s * t->heading_tol),
              y + len * sin(phi + s * t->heading_tol));
  else
    fprintf(f, "%.10g %.10g\n", x, y);
  fputs("EOD\n", f);
  if (isnan(phi)) return; /* a free heading: no arrow */
  fprintf(f, "$TA << EOD\n%.10g %.10g %.10g %.10g\nEOD\n", x, y, len * cos(phi), len * sin(phi));
}

/* the head's path, bodies at regular times, start, end and target */
static int script_path(FILE *f, const Plot *p) {
  int nl = p->traj[0].nj + 1;
  double *xy = malloc(2 * (size_t)(nl + 1) * sizeof *xy);
  if (!xy) return RR_EXIT_INTERNAL;
  double body = 0;
  for (int i = 0; i < nl; i++) body += p->length[i];
  for (int i = 0; i < p->ninputs; i++) {
    const rr_Trajectory *tr = &p->traj[i];
    int cx = rr_trajectory_col(tr, "x"), cy = rr_trajectory_col(tr, "y");
    int cols[2] = {cx, cy};
    char name[16];
    snprintf(name, sizeof name, "P%d", i);
    put_columns(f, name, tr, cols, 2);
    /* bodies: x, y and a colour whose alpha fades the early ones */
    fprintf(f, "$S%d << EOD\n", i);
    double t0 = tr->v[0], t1 = tr->v[(size_t)(tr->nrows - 1) * (size_t)tr->ncols];
    unsigned rgb = (unsigned)strtoul(colour(i) + 1, NULL, 16);
    for (int k = 0; k < p->snapshots; k++) {
      double frac = p->snapshots > 1 ? (double)k / (p->snapshots - 1) : 1.0;
      long r = nearest_row(tr, t0 + frac * (t1 - t0));
      rr_trajectory_body(tr, r, p->length, xy);
      unsigned alpha = (unsigned)lround(180.0 * (1.0 - (0.25 + 0.75 * frac)));
      for (int j = 0; j <= nl; j++)
        fprintf(f, "%.10g %.10g %u\n", xy[2 * j], xy[2 * j + 1], (alpha << 24) | rgb);
      fputc('\n', f);
    }
    if (p->snapshots == 0) fprintf(f, "%.10g %.10g 0\n", tr->v[cx], tr->v[cy]);
    fputs("EOD\n", f);
    /* start and end of the head */
    const double *last = tr->v + (size_t)(tr->nrows - 1) * (size_t)tr->ncols;
    fprintf(f, "$E%d << EOD\n%.10g %.10g\n\n\n%.10g %.10g\nEOD\n", i, tr->v[cx], tr->v[cy], last[cx],
            last[cy]);
  }
  free(xy);
  if (p->target.set) script_target(f, p, p->length[0] > 0 ? fmax(p->length[0], 0.1 * body) : 0.1);

  char fallback[256];
  snprintf(fallback, sizeof fallback, "Head path and body%s", p->target.set ? " with the target" : "");
  put_title(f, "set title", p, fallback);
  fputs("set size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n"
        "set key outside right top vertical\n"
        "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\nplot ",
        f);
  double dt = 0;
  for (int i = 0; i < p->ninputs; i++) {
    const rr_Trajectory *tr = &p->traj[i];
    double span = tr->v[(size_t)(tr->nrows - 1) * (size_t)tr->ncols] - tr->v[0];
    dt = p->snapshots > 1 ? span / (p->snapshots - 1) : 0;
    const char *sep = i ? ", " : "";
    char label[300];
    snprintf(label, sizeof label, "%s%shead path", p->labels[i], p->ninputs > 1 ? ": " : "");
    fprintf(f, "%s$P%d using 2:3 with lines lw 1.5 lc rgb '%s' title ", sep, i, colour(i));
    rr_gp_string(f, p->ninputs > 1 ? label : "head path");
    fputs(" noenhanced", f);
    if (p->snapshots > 0) {
      snprintf(label, sizeof label, "body every %.3g s (faded: earlier)", dt);
      fprintf(f, ", $S%d using 1:2:3 with linespoints lw 2.5 pt 7 ps 0.45 lc rgb variable %s", i,
              i == 0 ? "title " : "notitle");
      if (i == 0) rr_gp_string(f, label);
    }
    fprintf(f, ", $E%d index 0 using 1:2 with points pt 4 ps 1.6 lw 2 lc rgb '#000000' %s", i,
            i == 0 ? "title 'start'" : "notitle");
    fprintf(f, ", $E%d index 1 using 1:2 with points pt 9 ps 1.6 lc rgb '%s' %s", i, colour(i),
            i == 0 ? "title 'end'" : "notitle");
  }
  if (p->target.set) {
    char label[200];
    if (p->target.position_tol > 0)
      snprintf(label, sizeof label, "target ±%.3g m", p->target.position_tol);
    else
      snprintf(label, sizeof label, "target");
    fprintf(f, ", $TC using 1:2 with %s lw 2 lc rgb '#1a9e3a' title '%s%s'",
            p->target.position_tol > 0 ? "lines" : "points pt 2 ps 2", label,
            isnan(p->target.pose[2]) ? " (any heading)" : "");
    if (!isnan(p->target.pose[2]))
      fprintf(f, ", $TA using 1:2:3:4 with vectors head filled size screen 0.015,20 lw 2.5 "
                 "lc rgb '#1a9e3a' title 'target heading'");
    else if (p->target.position_tol > 0) /* no arrow to start at the point: mark it ($TH is it) */
      fputs(", $TH using 1:2 with points pt 1 ps 2 lw 2 lc rgb '#1a9e3a' notitle", f);
    if (p->target.heading_tol > 0 && !isnan(p->target.pose[2]))
      fprintf(f, ", $TH using 1:2 with lines dt 2 lw 1.5 lc rgb '#1a9e3a' title 'heading ±%.3g rad'",
              p->target.heading_tol);
  }
  fputc('\n', f);
  return 0;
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
      while (kind < NKINDS && strcmp(arg, kind_names[kind]) != 0) kind++;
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
    case 'h': usage(stdout); return RR_EXIT_OK;
    default: return RR_EXIT_INPUT; /* not reached: getopt knows only ours */
  }
}

/* the command line into p and fo; -1 to go on, else the exit code */
static int parse(int argc, char **argv, Plot *p, rr_FigureOpts *fo) {
  struct option opts[24];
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
  opts[n++] = (struct option){"help", no_argument, NULL, 'h'};
  n = rr_figure_add_options(opts, n);
  opts[n] = (struct option){NULL, 0, NULL, 0};
  p->kind = KIND_NOMINAL;
  p->snapshots = 6;
  Parsing k = {p, fo, 0};
  int code = rr_cli_getopt("plot", argc, argv, opts, on_opt, on_arg, &k);
  if (code >= 0) return code;
  int nlabels = k.nlabels;
  if (p->ninputs == 0) {
    rr_cli_error("plot", "no trajectory given (usage: rootless plot TRAJECTORY.csv --out FILE.svg)");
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
  if ((p->kind == KIND_JOINTS && p->derivative > 1) || (p->kind >= KIND_TORQUES && p->derivative)) {
    rr_cli_error("plot", "--derivative %d does not apply to --kind %s", p->derivative,
                 kind_names[p->kind]);
    return RR_EXIT_INPUT;
  }
  if (p->kind == KIND_PATH && p->t_to > p->t_from) {
    rr_cli_error("plot", "--time applies to nominal, joints and torques, not to --kind path");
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

/* height over width of what a path figure shows: head paths, bodies, target */
static double path_aspect(const Plot *p) {
  double box[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  int nl = p->traj[0].nj + 1;
  double *xy = malloc(2 * (size_t)(nl + 1) * sizeof *xy);
  if (!xy) return 0.6;
  for (int i = 0; i < p->ninputs; i++) {
    const rr_Trajectory *tr = &p->traj[i];
    long step = tr->nrows > 400 ? tr->nrows / 400 : 1;
    for (long r = 0; r < tr->nrows; r += step) {
      rr_trajectory_body(tr, r, p->length, xy);
      for (int j = 0; j <= nl; j++) {
        box[0] = fmin(box[0], xy[2 * j]), box[2] = fmax(box[2], xy[2 * j]);
        box[1] = fmin(box[1], xy[2 * j + 1]), box[3] = fmax(box[3], xy[2 * j + 1]);
      }
    }
  }
  free(xy);
  if (p->target.set) {
    double r = fmax(p->target.position_tol, p->length[0]);
    box[0] = fmin(box[0], p->target.pose[0] - r), box[2] = fmax(box[2], p->target.pose[0] + r);
    box[1] = fmin(box[1], p->target.pose[1] - r), box[3] = fmax(box[3], p->target.pose[1] + r);
  }
  double w = box[2] - box[0], h = box[3] - box[1];
  return w > 0 && h > 0 ? h / w : 1.0;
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
    /* the plot area (about width - 420 px beside the key) at the data's aspect */
    p->width = 1100;
    double hgt = 680 * path_aspect(p) * 1.1 + 180;
    p->height = (int)(hgt < 380 ? 380 : hgt > 1100 ? 1100 : hgt);
  } else if (!p->width) {
    p->width = 900;
    p->height = p->kind == KIND_NOMINAL ? 900
                : p->kind == KIND_PATH  ? 700
                                        : 200 + 260 * p->ninputs;
  }
  FILE *script = tmpfile();
  if (!script) {
    snprintf(err, (size_t)errlen, "cannot create a scratch file for the gnuplot script");
    return RR_EXIT_INTERNAL;
  }
  put_terminal(script, p, fmt);
  int code = p->kind == KIND_NOMINAL ? script_nominal(script, p, err, errlen)
             : p->kind == KIND_PATH  ? script_path(script, p)
                                     : script_joints(script, p, err, errlen);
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
  int code = !p.inputs || !p.labels || !fo.sets || !p.traj ? RR_EXIT_INTERNAL
                                                           : parse(argc, argv, &p, &fo);
  if (code >= 0) goto done;
  rr_CliFile *files = calloc((size_t)p.ninputs + 4, sizeof *files);
  for (int i = 0; files && i < p.ninputs; i++) files[i] = (rr_CliFile){"", p.inputs[i], 0};
  if (files) {
    files[p.ninputs] = (rr_CliFile){"--problem", fo.problem, 0};
    files[p.ninputs + 1] = (rr_CliFile){"--plan", fo.plan, 0};
    files[p.ninputs + 2] = (rr_CliFile){"--out", p.out, 1};
    files[p.ninputs + 3] = (rr_CliFile){"--script", p.script, 1};
  }
  code = files ? rr_cli_distinct_files("plot", files, p.ninputs + 4) : RR_EXIT_INTERNAL;
  free(files);
  if (code) goto done;
  char stems[64][128];
  for (int i = 0; i < p.ninputs && !code; i++) {
    code = rr_trajectory_read(p.inputs[i], &p.traj[i], err, sizeof err);
    if (code) rr_cli_error("plot", "%s", err);
    else if (!p.labels[i])
      p.labels[i] = i < 64 ? stem(p.inputs[i], stems[i], sizeof stems[i]) : p.inputs[i];
  }
  if (!code && p.kind == KIND_PATH) {
    for (int i = 1; i < p.ninputs && !code; i++)
      if (p.traj[i].nj != p.traj[0].nj) {
        rr_cli_error("plot", "%s has %d joints but %s has %d: one robot per path figure",
                     p.inputs[i], p.traj[i].nj, p.inputs[0], p.traj[0].nj);
        code = RR_EXIT_INPUT;
      }
    if (!code) code = rr_figure_lengths("plot", &fo, p.traj[0].nj + 1, 1, &p.length);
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
  free(fo.sets);
  return code;
}
