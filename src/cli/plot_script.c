/* plot_script.c: the pieces every plot script has: the terminal of the
 * format, colours, titles, the time window, datablocks of trajectory columns.
 * Every string of a user or a file goes through rr_gp_string. */
#include <string.h>

#include "cli/plot.h"

/* line colours, one per input (or per joint in the joints panels) */
static const char *const colours[] = {"#1f4fd0", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                      "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
#define NCOLOURS ((int)(sizeof colours / sizeof colours[0]))
const char *rr_plot_colour(int i) { return colours[i % NCOLOURS]; }


/* a datablock $NAME with time and the given columns of one trajectory */
void rr_plot_columns(FILE *f, const char *name, const Plot *p, const rr_Trajectory *tr,
                     const int *cols, int n) {
  int window = p->t_to > p->t_from;
  fprintf(f, "$%s << EOD\n", name);
  for (long r = 0; r < tr->nrows; r++) {
    const double *row = tr->v + (size_t)r * (size_t)tr->ncols;
    if (window && (row[0] < p->t_from || row[0] > p->t_to)) continue;
    fprintf(f, "%.10g", row[0]);
    for (int k = 0; k < n; k++) fprintf(f, " %.10g", row[cols[k]]);
    fputc('\n', f);
  }
  fputs("EOD\n", f);
}


/* the SVG's <title> (gnuplot's default: "Gnuplot"): --title, or what the
 * figure shows. The svg terminal's `name` takes letters, digits and _ only,
 * so every other run of characters becomes one _ */
static void figure_name(const char *text, char *buf, size_t len) {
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


void rr_plot_terminal(FILE *f, const Plot *p, rr_FigureFormat fmt, const char *what) {
  if (fmt == RR_FIGURE_PNG) {
    fprintf(f, "set terminal pngcairo size %d,%d enhanced font 'Sans,11' background rgb 'white'\n",
            p->width, p->height);
  } else if (fmt == RR_FIGURE_PDF) {
    /* the same figure as the PNG's, at 96 pixels an inch */
    fprintf(f, "set terminal pdfcairo size %.4gin,%.4gin enhanced font 'Sans,9' background rgb 'white'\n",
            p->width / 96.0, p->height / 96.0);
  } else {
    char name[128];
    figure_name(p->title ? p->title : what, name, sizeof name);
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
void rr_plot_title(FILE *f, const char *cmd, const Plot *p, const char *fallback) {
  fprintf(f, "%s ", cmd);
  rr_gp_string(f, p->title ? p->title : fallback);
  fputs(p->title ? " noenhanced\n" : "\n", f);
}


/* the --time window, when given */
void rr_plot_xrange(FILE *f, const Plot *p) {
  if (p->t_to > p->t_from) fprintf(f, "set xrange [%.10g:%.10g]\n", p->t_from, p->t_to);
}

