/* plot_result.c: figures of what plan and bench write: a plan result's gait
 * over its horizon (schedule), its solver's iterations (convergence), and a
 * benchmark run's performance profile (Dolan and More 2002). */
#include <libfyaml.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/plot.h"
#include "result_impl.h"
#include "rootless/result.h"

/* the four gait parameters: result fields, axis labels */
static const char *const gait_labels[4] = {"A (rad)", "ω (rad/s)", "β (rad)", "γ (rad)"};
static double gait_value(const rr_GaitParams *g, int k) {
  return k == 0 ? g->amplitude : k == 1 ? g->frequency : k == 2 ? g->phase_lag : g->offset;
}

/* the gait parameters over the horizon: between nodes the smoothstep blend
 * s(u) = 3u^2 - 2u^3 of rootless/gait.h, the nodes marked; a panel each */
int rr_plot_schedule(FILE *f, const Plot *p, char *err, int errlen) {
  for (int i = 0; i < p->ninputs; i++) {
    rr_PlanResult r;
    memset(&r, 0, sizeof r);
    rr_Status st = rr__result_read_json(p->inputs[i], &rr_cli_interrupted, &r, err, errlen);
    if (st != RR_OK) {
      rr_plan_result_free(&r);
      return rr_cli_exit_code(st == RR_ERR_IO ? RR_ERR_INPUT : st);
    }
    /* $G: t and the 4 parameters, 50 samples per segment; $N: the nodes */
    fprintf(f, "$G%d << EOD\n", i);
    if (r.nnodes == 1) {
      for (int e = 0; e < 2; e++) {
        fprintf(f, "%.10g", e ? r.horizon : 0.0);
        for (int k = 0; k < 4; k++) fprintf(f, " %.10g", gait_value(&r.params[0], k));
        fputc('\n', f);
      }
    } else {
      for (int s = 0; s + 1 < r.nnodes; s++)
        for (int n = s ? 1 : 0; n <= 50; n++) {
          double u = n / 50.0, w = u * u * (3 - 2 * u);
          fprintf(f, "%.10g", r.times[s] + u * (r.times[s + 1] - r.times[s]));
          for (int k = 0; k < 4; k++) {
            double a = gait_value(&r.params[s], k), b = gait_value(&r.params[s + 1], k);
            fprintf(f, " %.10g", a + w * (b - a));
          }
          fputc('\n', f);
        }
    }
    fprintf(f, "EOD\n$N%d << EOD\n", i);
    for (int s = 0; s < r.nnodes; s++) {
      fprintf(f, "%.10g", r.nnodes == 1 ? 0.0 : r.times[s]);
      for (int k = 0; k < 4; k++) fprintf(f, " %.10g", gait_value(&r.params[s], k));
      fputc('\n', f);
    }
    fputs("EOD\n", f);
    rr_plan_result_free(&r);
  }
  rr_plot_title(f, "set multiplot layout 4,1 title", p, "Gait parameters over the horizon");
  fputs("set lmargin 12\nset key top right\nset offsets 0, 0, graph 0.1, graph 0.1\n", f);
  for (int k = 0; k < 4; k++) {
    fprintf(f, "set ylabel '%s'\n", gait_labels[k]);
    fputs(k == 3 ? "set xlabel 't (s)'\n" : "unset xlabel\n", f);
    if (k > 0) fputs("unset key\n", f);
    fputs("plot ", f);
    for (int i = 0; i < p->ninputs; i++) {
      fprintf(f, "%s$G%d using 1:%d with lines lw 1.8 lc rgb '%s' title ", i ? ", " : "", i, k + 2,
              rr_plot_colour(i));
      rr_gp_string(f, p->labels[i]);
      fprintf(f, " noenhanced, $N%d using 1:%d with points pt 7 ps 0.9 lc rgb '%s' %s", i, k + 2,
              rr_plot_colour(i), i ? "notitle" : "title 'nodes'");
    }
    fputc('\n', f);
  }
  fputs("unset multiplot\n", f);
  return 0;
}

/* a number at a path of a document, 0 when it is one */
static int number_at(struct fy_node *root, const char *path, double *out) {
  struct fy_node *n = fy_node_by_path(root, path, (size_t)-1, FYNWF_DONT_FOLLOW);
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : NULL;
  return s && rr_cli_parse_double(s, out) == 0 ? 0 : -1;
}

/* the history rows of one input: start, iteration, objective, violation */
static int read_history(const char *path, double **rows, int *nrows, char *err, int errlen) {
  struct fy_document *doc;
  int code = rr_figure_read_json(path, &doc, err, errlen);
  if (code) return code;
  struct fy_node *root = fy_document_root(doc);
  struct fy_node *h = root ? fy_node_by_path(root, "/history", (size_t)-1, FYNWF_DONT_FOLLOW) : NULL;
  int n = h && fy_node_is_sequence(h) ? fy_node_sequence_item_count(h) : 0;
  *rows = n > 0 ? malloc((size_t)n * 4 * sizeof **rows) : NULL;
  *nrows = n;
  if (n == 0) {
    snprintf(err, (size_t)errlen, "%s: no iteration history (`history`: see docs/cli.md)", path);
    code = RR_EXIT_INPUT;
  } else if (!*rows) {
    snprintf(err, (size_t)errlen, "out of memory");
    code = RR_EXIT_INTERNAL;
  }
  static const char *const keys[4] = {"start", "iteration", "objective", "infeasibility"};
  for (int k = 0; k < n && !code; k++)
    for (int c = 0; c < 4 && !code; c++) {
      char at[64];
      double *v = *rows + 4 * k + c;
      snprintf(at, sizeof at, "/history/%d/%s", k, keys[c]);
      if (number_at(root, at, v) != 0 || (c < 2 && (*v < 0 || *v > 1e6 || *v != floor(*v)))) {
        snprintf(err, (size_t)errlen, "%s: history[%d].%s: not a%s number", path, k, keys[c],
                 c < 2 ? "n integer" : "");
        code = RR_EXIT_INPUT;
      }
    }
  fy_document_destroy(doc);
  if (code) free(*rows), *rows = NULL;
  return code;
}

/* per iteration of every start, the objective and the constraint violation
 * (log scale) of a plan result's `history` (rootless/result.h) */
int rr_plot_convergence(FILE *f, const Plot *p, char *err, int errlen) {
  enum { MAXCURVES = 64 };
  char labels[MAXCURVES][300];
  int ncurves = 0;
  for (int i = 0; i < p->ninputs; i++) {
    double *rows;
    int n;
    int code = read_history(p->inputs[i], &rows, &n, err, errlen);
    if (code) return code;
    /* a datablock per start, in the order the starts first appear */
    for (int k = 0; k < n && ncurves < MAXCURVES; k++) {
      int s = (int)rows[4 * k], seen = 0;
      for (int e = 0; e < k && !seen; e++) seen = (int)rows[4 * e] == s;
      if (seen) continue;
      fprintf(f, "$H%d << EOD\n", ncurves);
      for (int e = k; e < n; e++)
        if ((int)rows[4 * e] == s) /* a violation of 0 has no logarithm: the axis floor */
          fprintf(f, "%d %.10g %.10g\n", (int)rows[4 * e + 1], rows[4 * e + 2],
                  fmax(rows[4 * e + 3], 1e-16));
      fputs("EOD\n", f);
      snprintf(labels[ncurves++], sizeof labels[0], "%s%sstart %d", p->ninputs > 1 ? p->labels[i] : "",
               p->ninputs > 1 ? ", " : "", s + 1);
    }
    free(rows);
  }
  rr_plot_title(f, "set multiplot layout 2,1 title", p, "Solver convergence");
  fputs("set lmargin 12\nset key top right\nset xlabel 'iteration'\n", f);
  for (int panel = 0; panel < 2; panel++) {
    fputs(panel ? "set ylabel 'constraint violation'\nset logscale y\nset format y '10^{%T}'\n"
                : "set ylabel 'objective'\n",
          f);
    fputs("plot ", f);
    for (int c = 0; c < ncurves; c++) {
      fprintf(f, "%s$H%d using 1:%d with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '%s' title ",
              c ? ", " : "", c, panel + 2, rr_plot_colour(c));
      rr_gp_string(f, labels[c]);
      fputs(" noenhanced", f);
    }
    fputc('\n', f);
  }
  fputs("unset multiplot\n", f);
  return 0;
}
