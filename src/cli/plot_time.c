/* plot_time.c: the figures against time: the RPR nominal coordinates
 * (the paper's Figs. 2-4), joint angles, rates and torques, the pose, and the
 * joints as a heat map. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/plot.h"

/* Figs. 2-4: theta_1, d_2, theta_3 (or their rates) against time, inputs overlaid */
int rr_plot_nominal(FILE *f, const Plot *p, char *err, int errlen) {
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
    rr_plot_columns(f, name, p, &p->traj[i], cols, 3);
  }
  char fallback[256];
  snprintf(fallback, sizeof fallback, "Nominal joint %s (RPR: θ_1, d_2, θ_3)", what[p->derivative]);
  rr_plot_title(f, "set multiplot layout 3,1 title", p, fallback);
  /* drawn last input first, so the first lies on top; the key keeps the order */
  fputs("set lmargin 14\nset key top right invert\n", f);
  rr_plot_xrange(f, p);
  for (int k = 0; k < 3; k++) {
    fprintf(f, "set ylabel '%s'\n", ylabels[p->derivative][k]);
    fprintf(f, k == 2 ? "set xlabel 't (s)'\n" : "unset xlabel\n");
    if (k > 0 && p->ninputs > 1) fputs("unset key\n", f);
    fputs("plot ", f);
    for (int i = p->ninputs - 1; i >= 0; i--) {
      fprintf(f, "%s$D%d using 1:%d with lines lw 1.5 lc rgb '%s' title ",
              i < p->ninputs - 1 ? ", " : "", i, k + 2, rr_plot_colour(i));
      rr_gp_string(f, p->labels[i]);
      fputs(" noenhanced", f);
    }
    fputc('\n', f);
  }
  fputs("unset multiplot\n", f);
  return 0;
}

/* joint angles, rates or torques against time: a panel per input */
int rr_plot_joints(FILE *f, const Plot *p, char *err, int errlen) {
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
    rr_plot_columns(f, name, p, tr, cols, tr->nj);
    free(cols);
  }
  const char *fallback = p->kind == KIND_TORQUES ? "Joint torques"
                         : p->derivative         ? "Joint rates"
                                                 : "Joint angles";
  char cmd[64];
  snprintf(cmd, sizeof cmd, "set multiplot layout %d,1 title", p->ninputs);
  rr_plot_title(f, cmd, p, fallback);
  fprintf(f, "set lmargin 12\nset rmargin 12\nset key outside right top\n"
             "set ylabel '%s'\nset xlabel 't (s)'\n",
          ylabel);
  rr_plot_xrange(f, p);
  for (int i = 0; i < p->ninputs; i++) {
    const rr_Trajectory *tr = &p->traj[i];
    if (p->ninputs > 1) {
      fputs("set title ", f);
      rr_gp_string(f, p->labels[i]);
      fputs(" noenhanced\n", f);
    }
    fputs("plot ", f);
    /* ten colours tell ten joints apart; more run from blue to red, and only
     * the first, middle and last are named in the key */
    int many = tr->nj > 10;
    for (int j = 0; j < tr->nj; j++) {
      char rgb[16];
      double u = tr->nj > 1 ? (double)j / (tr->nj - 1) : 0;
      if (many) snprintf(rgb, sizeof rgb, "#%02x%02x%02x", (int)lround(31 + u * (214 - 31)),
                         (int)lround(79 + u * (39 - 79)), (int)lround(208 + u * (40 - 208)));
      else snprintf(rgb, sizeof rgb, "%s", rr_plot_colour(j));
      int named = !many || j == 0 || j == tr->nj / 2 || j == tr->nj - 1;
      fprintf(f, "%s$D%d using 1:%d with lines lw 1.2 lc rgb '%s' ", j ? ", " : "", i, j + 2, rgb);
      if (named) fprintf(f, "title '%s%d'", prefix, j + 1);
      else fputs("notitle", f);
    }
    fputc('\n', f);
  }
  fputs("unset multiplot\n", f);
  return 0;
}


/* a legend entry: "what" for one input, "LABEL: what" for several */
static void put_entry(FILE *f, const Plot *p, int i, const char *what) {
  char text[512];
  if (p->ninputs > 1) snprintf(text, sizeof text, "%s: %s", p->labels[i], what);
  else snprintf(text, sizeof text, "%s", what);
  rr_gp_string(f, text);
  fputs(" noenhanced", f);
}

/* the head pose (x, y, phi) and the centre of mass against time, inputs
 * overlaid: the figure of a PPR robot, whose nominal coordinates are the pose */
int rr_plot_pose(FILE *f, const Plot *p, char *err, int errlen) {
  static const char *const need[] = {"x", "y", "phi", "comx", "comy", NULL};
  for (int i = 0; i < p->ninputs; i++) {
    int code = rr_trajectory_require(&p->traj[i], need, err, errlen);
    if (code) return code;
    int cols[5];
    for (int k = 0; k < 5; k++) cols[k] = rr_trajectory_col(&p->traj[i], need[k]);
    char name[16];
    snprintf(name, sizeof name, "D%d", i);
    rr_plot_columns(f, name, p, &p->traj[i], cols, 5);
  }
  rr_plot_title(f, "set multiplot layout 3,1 title", p, "Head pose and centre of mass");
  fputs("set lmargin 12\nset key top right\n", f);
  rr_plot_xrange(f, p);
  static const char *const ylabels[3] = {"x (m)", "y (m)", "φ (rad)"};
  for (int k = 0; k < 3; k++) {
    fprintf(f, "set ylabel '%s'\n", ylabels[k]);
    fputs(k == 2 ? "set xlabel 't (s)'\n" : "unset xlabel\n", f);
    fputs("plot ", f);
    for (int i = 0; i < p->ninputs; i++) {
      fprintf(f, "%s$D%d using 1:%d with lines lw 1.5 lc rgb '%s' title ", i ? ", " : "", i, k + 2,
              rr_plot_colour(i));
      put_entry(f, p, i, k == 2 ? "head heading" : "head");
      if (k < 2) { /* the centre of mass has x and y only */
        fprintf(f, ", $D%d using 1:%d with lines lw 1.5 dt 2 lc rgb '%s' title ", i, k + 5,
                rr_plot_colour(i));
        put_entry(f, p, i, "centre of mass");
      }
    }
    fputc('\n', f);
  }
  fputs("unset multiplot\n", f);
  return 0;
}

/* joint angles (or rates) as a joint-by-time heat map, a panel per input:
 * what tells many links apart where a line each would not */
int rr_plot_joints_map(FILE *f, const Plot *p, char *err, int errlen) {
  const char *prefix = p->derivative ? "dq" : "q";
  double peak = 0;
  for (int i = 0; i < p->ninputs; i++) {
    const rr_Trajectory *tr = &p->traj[i];
    char name[32];
    snprintf(name, sizeof name, "%s1", prefix);
    int c1 = rr_trajectory_col(tr, name);
    for (int j = 0; j < tr->nj; j++) {
      snprintf(name, sizeof name, "%s%d", prefix, j + 1);
      if (c1 < 0 || rr_trajectory_col(tr, name) != c1 + j) {
        snprintf(err, (size_t)errlen, "%s: no column '%s' after %s%d (is this a rootless trajectory CSV?)",
                 tr->source, name, prefix, j);
        return RR_EXIT_INPUT;
      }
    }
    /* one scan line per sample time, a pixel per joint; at most about 1000
     * times drawn (an image finer than the figure shows nothing more) */
    long step = tr->nrows > 1000 ? tr->nrows / 1000 : 1;
    fprintf(f, "$M%d << EOD\n", i);
    for (long r = 0; r < tr->nrows; r += step) {
      const double *row = tr->v + (size_t)r * (size_t)tr->ncols;
      if (p->t_to > p->t_from && (row[0] < p->t_from || row[0] > p->t_to)) continue;
      for (int j = 0; j < tr->nj; j++) {
        fprintf(f, "%.10g %d %.10g\n", row[0], j + 1, row[c1 + j]);
        peak = fmax(peak, fabs(row[c1 + j]));
      }
      fputc('\n', f);
    }
    fputs("EOD\n", f);
  }
  if (!(peak > 0)) peak = 1;
  char cmd[64];
  snprintf(cmd, sizeof cmd, "set multiplot layout %d,1 title", p->ninputs);
  rr_plot_title(f, cmd, p, p->derivative ? "Joint rates" : "Joint angles");
  /* a diverging palette about zero: the sign of a bend shows as its colour */
  fprintf(f, "set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')\n"
             "set cbrange [%.6g:%.6g]\nset cblabel '%s'\nset ylabel 'joint'\nset xlabel 't (s)'\n"
             "set lmargin 10\nset rmargin 14\nunset key\nset grid front\nset autoscale xfix\n",
          -peak, peak, p->derivative ? "dq/dt (rad/s)" : "q (rad)");
  rr_plot_xrange(f, p);
  for (int i = 0; i < p->ninputs; i++) {
    const rr_Trajectory *tr = &p->traj[i];
    fprintf(f, "set yrange [0.5:%.1f]\nset ytics %d\n", tr->nj + 0.5, tr->nj > 20 ? tr->nj / 10 : 1);
    if (p->ninputs > 1) {
      fputs("set title ", f);
      rr_gp_string(f, p->labels[i]);
      fputs(" noenhanced\n", f);
    }
    fprintf(f, "plot $M%d using 1:2:3 with image\n", i);
  }
  fputs("unset multiplot\n", f);
  return 0;
}
