/* plot_library.c: a motion library (rootless library build) as a heat map
 * over two gait axes, the way geometric gait analysis shows what gaits do:
 * the forward, lateral or turning motion per cycle, the speed or the cost of
 * transport of each stored gait, the axes not shown fixed at one grid value. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/plot.h"
#include "rootless/library.h"

static const char *const axis_names[4] = {"amplitude", "frequency", "phase_lag", "offset"};
static const char *const axis_units[4] = {"A (rad)", "ω (rad/s)", "β (rad)", "γ (rad)"};
static const char *const axis_symbols[4] = {"A", "ω", "β", "γ"};
static const char *const value_names[5] = {"forward", "lateral", "turn", "speed", "cot"};
static const char *const value_units[5] = {"forward motion (m per cycle)",
                                           "lateral motion (m per cycle)",
                                           "turn (rad per cycle)", "speed (m/s)",
                                           "cost of transport"};

static int find(const char *const *names, int n, const char *s) {
  for (int i = 0; i < n; i++)
    if (!strcmp(names[i], s)) return i;
  return -1;
}

static double motion_value(const rr_MotionResult *m, int v) {
  return v == 0 ? m->forward : v == 1 ? m->lateral : v == 2 ? m->turn : v == 3 ? m->speed : m->cot;
}

/* the axes and fixed indices from --x, --y, --fix; 0 or RR_EXIT_INPUT with err */
static int choose(const Plot *p, const rr_Problem *spec, int *xa, int *ya, int fixed[4], char *err,
                  int errlen) {
  *xa = *ya = -1;
  /* default: the first two axes with more than one value */
  for (int a = 0; a < 4; a++)
    if (rr_library_axis_count(spec, a) > 1) {
      if (*xa < 0) *xa = a;
      else if (*ya < 0) *ya = a;
    }
  if (p->xaxis && (*xa = find(axis_names, 4, p->xaxis)) < 0) {
    snprintf(err, (size_t)errlen, "--x '%s': expected amplitude, frequency, phase_lag or offset",
             p->xaxis);
    return RR_EXIT_INPUT;
  }
  if (p->yaxis && (*ya = find(axis_names, 4, p->yaxis)) < 0) {
    snprintf(err, (size_t)errlen, "--y '%s': expected amplitude, frequency, phase_lag or offset",
             p->yaxis);
    return RR_EXIT_INPUT;
  }
  if (*xa < 0 || *ya < 0 || *xa == *ya) {
    snprintf(err, (size_t)errlen, "%s: give two different gait axes (--x AXIS --y AXIS): the grid "
             "has fewer than two with more than one value", p->library);
    return RR_EXIT_INPUT;
  }
  for (int a = 0; a < 4; a++) fixed[a] = 0; /* the first value, unless --fix says */
  for (int k = 0; k < p->nfixes; k++) {
    const char *eq = strchr(p->fixes[k], '=');
    char name[32];
    double v;
    int a = -1;
    if (eq && (size_t)(eq - p->fixes[k]) < sizeof name) {
      snprintf(name, sizeof name, "%.*s", (int)(eq - p->fixes[k]), p->fixes[k]);
      a = find(axis_names, 4, name);
    }
    if (a < 0 || rr_cli_parse_double(eq + 1, &v) != 0 || a == *xa || a == *ya) {
      snprintf(err, (size_t)errlen, "--fix '%s': expected AXIS=VALUE for an axis not drawn "
               "(amplitude, frequency, phase_lag or offset)", p->fixes[k]);
      return RR_EXIT_INPUT;
    }
    /* the grid value nearest v */
    int n = rr_library_axis_count(spec, a);
    for (int i = 1; i < n; i++)
      if (fabs(rr_library_axis_value(spec, a, i) - v) <
          fabs(rr_library_axis_value(spec, a, fixed[a]) - v))
        fixed[a] = i;
  }
  return 0;
}

int rr_plot_motion_map(FILE *f, const Plot *p, char *err, int errlen) {
  int v = p->value ? find(value_names, 5, p->value) : 0;
  if (v < 0) {
    snprintf(err, (size_t)errlen, "--value '%s': expected forward, lateral, turn, speed or cot",
             p->value);
    return RR_EXIT_INPUT;
  }
  rr_Library *lib = NULL;
  if (rr_library_open(p->library, &lib, err, errlen) != RR_OK) return RR_EXIT_INPUT;
  const rr_Problem *spec = rr_library_spec(lib);
  int xa, ya, fixed[4], code = 0;
  if (rr_library_kind(lib) != RR_LIBRARY_MOTION) {
    snprintf(err, (size_t)errlen, "%s is a %s library: motion-map draws a motion library",
             p->library, rr_library_kind_str(rr_library_kind(lib)));
    code = RR_EXIT_INPUT;
  }
  if (!code) code = choose(p, spec, &xa, &ya, fixed, err, errlen);
  long size = code ? 0 : rr_library_size(spec), cells = 0;
  double step[2] = {1, 1};
  for (int k = 0; k < 2 && !code; k++) { /* half a cell each side of a grid value */
    int a = k ? ya : xa, n = rr_library_axis_count(spec, a);
    step[k] = n > 1 ? fabs(rr_library_axis_value(spec, a, 1) - rr_library_axis_value(spec, a, 0)) : 1;
  }
  if (!code) fputs("$L << EOD\n", f);
  for (long idx = 0; idx < size && !code; idx++) {
    rr_GaitParams g;
    double target[3];
    int index[RR_NAXES];
    if (rr_library_point(spec, idx, &g, target, index) != RR_OK) continue;
    int on = 1;
    for (int a = 0; a < 4; a++) on &= a == xa || a == ya || index[a] == fixed[a];
    rr_LibraryEntry e;
    if (!on || rr_library_get(lib, idx, &e) != RR_OK || e.status != RR_MOTION_OK) continue;
    double z = motion_value(&e.motion, v);
    if (!isfinite(z)) continue; /* a cost of transport without distance: no cell */
    fprintf(f, "%.10g %.10g %.10g %.10g %.10g\n", rr_library_axis_value(spec, xa, index[xa]),
            rr_library_axis_value(spec, ya, index[ya]), step[0] / 2, step[1] / 2, z);
    cells++;
  }
  if (!code) fputs("EOD\n", f);
  if (!code && cells == 0) {
    snprintf(err, (size_t)errlen, "%s: no stored gait of this slice (build the library first: "
             "rootless library build SPEC.yaml --db %s)", p->library, p->library);
    code = RR_EXIT_INPUT;
  }
  if (!code) {
    /* what the axes not drawn are fixed at, in the title */
    char fallback[400];
    int n = snprintf(fallback, sizeof fallback, "Motion library: %s", value_units[v]);
    for (int a = 0; a < 4; a++)
      if (a != xa && a != ya && n < (int)sizeof fallback)
        n += snprintf(fallback + n, sizeof fallback - (size_t)n, ", %s = %.4g", axis_symbols[a],
                      rr_library_axis_value(spec, a, fixed[a]));
    rr_plot_title(f, "set title", p, fallback);
    fprintf(f, "set xlabel '%s'\nset ylabel '%s'\nset cblabel '%s'\nunset key\nset autoscale fix\n",
            axis_units[xa], axis_units[ya], value_units[v]);
    /* motion has a sign (diverging about 0); speed and cost of transport do not */
    if (v <= 2) fputs("set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')\n"
                      "stats $L using 5 nooutput\nM = abs(STATS_min) > abs(STATS_max) ? abs(STATS_min) : abs(STATS_max)\n"
                      "set cbrange [-(M > 0 ? M : 1):(M > 0 ? M : 1)]\n", f);
    else fputs("set palette cubehelix\n", f);
    fputs("plot $L using 1:2:3:4:5 with boxxyerror fillstyle solid 1.0 noborder lc palette\n", f);
  }
  rr_library_close(lib);
  return code;
}
