/* plot_path.c: the path figure: the head's path, the whole body at regular
 * times, the start, the end and the target with its tolerances. */
#include <math.h>
#include <stdlib.h>

#include "cli/plot.h"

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
int rr_plot_path(FILE *f, const Plot *p) {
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
    rr_plot_columns(f, name, p, tr, cols, 2);
    /* bodies: x, y and a colour whose alpha fades the early ones */
    fprintf(f, "$S%d << EOD\n", i);
    double t0 = tr->v[0], t1 = tr->v[(size_t)(tr->nrows - 1) * (size_t)tr->ncols];
    unsigned rgb = (unsigned)strtoul(rr_plot_colour(i) + 1, NULL, 16);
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
  rr_plot_title(f, "set title", p, fallback);
  fputs("set size ratio -1\nset xlabel 'x (m)' offset 0,0.4\nset ylabel 'y (m)'\n"
        "set key outside bottom center horizontal maxcols 4 samplen 2\n"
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
    fprintf(f, "%s$P%d using 2:3 with lines lw 1.5 lc rgb '%s' title ", sep, i, rr_plot_colour(i));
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
    fprintf(f, ", $E%d index 1 using 1:2 with points pt 9 ps 1.6 lc rgb '%s' %s", i, rr_plot_colour(i),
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


/* height over width of what a path figure shows: head paths, bodies, target */
double rr_plot_path_aspect(const Plot *p) {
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

