/* plot.h: what the files of `rootless plot` share (cmd_plot.c parses and
 * draws; plot_script.c writes the pieces every figure's script has;
 * plot_time.c, plot_path.c, plot_result.c, plot_profile.c and plot_library.c
 * write each kind's script). */
#ifndef ROOTLESS_CLI_PLOT_H
#define ROOTLESS_CLI_PLOT_H

#include "cli/cli.h"

enum {
  KIND_NOMINAL, KIND_JOINTS, KIND_TORQUES, KIND_PATH, KIND_POSE, KIND_JOINTS_MAP, KIND_SCHEDULE,
  KIND_CONVERGENCE, KIND_PROFILE, KIND_MOTION_MAP, NKINDS
};

typedef struct Plot {
  int kind, derivative, snapshots, width, height;
  double t_from, t_to;           /* --time window; t_to <= t_from: the whole run */
  const char *title, *out, *script;
  int ninputs;
  const char **inputs, **labels; /* (ninputs) */
  rr_Trajectory *traj;           /* (ninputs) trajectory kinds only */
  double *length;                /* (N) path only */
  rr_FigureTarget target;
  /* motion-map: --library FILE.db, --x/--y AXIS, --value V, --fix AXIS=VALUE */
  const char *library, *xaxis, *yaxis, *value;
  const char **fixes;            /* (nfixes) argv storage */
  int nfixes;
} Plot;

/* line colour i (cycling through ten) */
const char *rr_plot_colour(int i);
/* a datablock $NAME with time and the given columns (n) of one trajectory,
 * the rows in the --time window only (all when none is given) */
void rr_plot_columns(FILE *f, const char *name, const Plot *p, const rr_Trajectory *tr,
                     const int *cols, int n);
/* the terminal of the format, sized p->width x p->height, and the common style */
void rr_plot_terminal(FILE *f, const Plot *p, rr_FigureFormat fmt, const char *what);
/* "CMD TITLE": the user's --title drawn as typed, or ours (enhanced text) */
void rr_plot_title(FILE *f, const char *cmd, const Plot *p, const char *fallback);
/* set xrange to the --time window, when given */
void rr_plot_xrange(FILE *f, const Plot *p);

/* each kind's script: 0, or an exit code with err saying why */
int rr_plot_nominal(FILE *f, const Plot *p, char *err, int errlen);
int rr_plot_joints(FILE *f, const Plot *p, char *err, int errlen);   /* joints, torques */
int rr_plot_pose(FILE *f, const Plot *p, char *err, int errlen);
int rr_plot_joints_map(FILE *f, const Plot *p, char *err, int errlen);
int rr_plot_path(FILE *f, const Plot *p);
/* height over width of what a path figure shows */
double rr_plot_path_aspect(const Plot *p);
int rr_plot_schedule(FILE *f, const Plot *p, char *err, int errlen);
int rr_plot_convergence(FILE *f, const Plot *p, char *err, int errlen);
int rr_plot_profile(FILE *f, const Plot *p, char *err, int errlen);
int rr_plot_motion_map(FILE *f, const Plot *p, char *err, int errlen);

#endif
