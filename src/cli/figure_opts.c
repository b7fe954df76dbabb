/* figure_opts.c: what plot and animate need beyond the trajectory: the link
 * lengths (the CSV does not hold them) and the target pose to draw. */
#include <errno.h>
#include <getopt.h>
#include <libfyaml.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "read_bounded.h"

/* parse "a,b,c" into at most max finite doubles; returns the count or -1 */
static int parse_list(const char *s, double *out, int max) {
  int n = 0;
  const char *p = s;
  for (;;) {
    char buf[64];
    const char *e = strchr(p, ',');
    size_t len = e ? (size_t)(e - p) : strlen(p);
    if (n >= max || len == 0 || len >= sizeof buf) return -1;
    memcpy(buf, p, len);
    buf[len] = '\0';
    if (rr_cli_parse_double(buf, &out[n++]) != 0) return -1;
    if (!e) return n;
    p = e + 1;
  }
}

int rr_figure_lengths(const char *cmd, const rr_FigureOpts *o, const rr_Trajectory *tr,
                      int required, double **length) {
  int nlinks = tr->nj + 1;
  *length = NULL;
  if (o->problem && o->length) {
    rr_cli_error(cmd, "give the link lengths once: --problem or --length, not both");
    return RR_EXIT_INPUT;
  }
  if (!o->problem && !o->length && !tr->nlinks) {
    if (!required) return 0;
    rr_cli_error(cmd,
                 "%s holds no robot, so no link lengths (a CSV of an older rootless): give "
                 "--problem PROBLEM.yaml "
                 "(with the same --set overrides as the run) or --length L[,L2,...]",
                 tr->source);
    return RR_EXIT_INPUT;
  }
  double *len = malloc((size_t)nlinks * sizeof *len);
  if (!len) return RR_EXIT_INTERNAL;
  if (!o->problem && !o->length) { /* the file's own robot (checked when read) */
    memcpy(len, tr->length, (size_t)nlinks * sizeof *len);
    *length = len;
    return 0;
  }
  if (o->length) {
    int n = parse_list(o->length, len, nlinks);
    if (n == 1)
      for (int i = 1; i < nlinks; i++) len[i] = len[0];
    if (n != 1 && n != nlinks) {
      rr_cli_error(cmd, "--length '%s': expected one length or %d, comma-separated (m)", o->length,
                   nlinks);
      free(len);
      return RR_EXIT_INPUT;
    }
  } else {
    rr_Problem *p = NULL;
    rr_ProblemError perr;
    rr_Status st = rr_cli_problem_load(o->problem, o->sets, o->nsets, &p, &perr);
    if (st != RR_OK) {
      fprintf(stderr, "rootless %s: --problem: %s\n", cmd, perr.message);
      free(len);
      return rr_cli_exit_code(st);
    }
    if (p->links != nlinks) {
      rr_cli_error(cmd, "--problem %s has %d links, but the trajectory has %d (%d joint columns)",
                   o->problem, p->links, nlinks, nlinks - 1);
      rr_problem_free(p);
      free(len);
      return RR_EXIT_INPUT;
    }
    memcpy(len, p->length, (size_t)nlinks * sizeof *len);
    rr_problem_free(p);
  }
  for (int i = 0; i < nlinks; i++)
    if (!(len[i] > 0)) {
      rr_cli_error(cmd, "link %d: length %g is not positive", i + 1, len[i]);
      free(len);
      return RR_EXIT_INPUT;
    }
  *length = len;
  return 0;
}

/* a number at a path of the plan result ("/target/pose/0"), 0 when found */
static int json_number(struct fy_document *doc, const char *path, double *out) {
  struct fy_node *n = fy_node_by_path(fy_document_root(doc), path, (size_t)-1, FYNWF_DONT_FOLLOW);
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : NULL;
  return s && rr_cli_parse_double(s, out) == 0 ? 0 : -1;
}

int rr_figure_read_json(const char *path, struct fy_document **doc, char *err, int errlen) {
  char *text = NULL, why[256];
  size_t len = 0;
  *doc = NULL;
  rr_Status st = rr__read_bounded(path, RR_READ_CAP, &rr_cli_interrupted, &text, &len, why, sizeof why);
  if (st != RR_OK) {
    snprintf(err, (size_t)errlen, "%s: %s", path, why);
    return rr_cli_exit_code(st == RR_ERR_IO ? RR_ERR_INPUT : st);
  }
  struct fy_parse_cfg cfg = {.flags = FYPCF_QUIET};
  if (!(*doc = fy_document_build_from_malloc_string(&cfg, text, len))) {
    free(text);
    snprintf(err, (size_t)errlen, "%s: cannot read it as JSON (a syntax error)", path);
    return RR_EXIT_INPUT;
  }
  return 0;
}

/* the target of a plan result: target: {pose: [x, y, phi], tolerance: {position, heading}} */
static int read_plan(const char *cmd, const char *path, rr_FigureTarget *t) {
  struct fy_document *doc;
  char err[512];
  int code = rr_figure_read_json(path, &doc, err, sizeof err);
  if (code) {
    rr_cli_error(cmd, "--plan %s", err);
    return code;
  }
  static const char *const pose[3] = {"/target/pose/0", "/target/pose/1", "/target/pose/2"};
  for (int i = 0; i < 3; i++)
    if (json_number(doc, pose[i], &t->pose[i]) != 0) {
      /* a free heading (null) draws the position alone; x and y must be given */
      struct fy_node *n = fy_node_by_path(fy_document_root(doc), pose[i], (size_t)-1, FYNWF_DONT_FOLLOW);
      if (i == 2 && n && fy_node_is_scalar(n) && !strcmp(fy_node_get_scalar0(n), "null")) {
        t->pose[2] = NAN;
        continue;
      }
      rr_cli_error(cmd, "--plan %s: no numeric target.pose [x, y, phi] (phi may be free)", path);
      fy_document_destroy(doc);
      return RR_EXIT_INPUT;
    }
  t->set = 1;
  /* tolerances are optional: a plan without them draws the pose alone */
  if (json_number(doc, "/target/tolerance/position", &t->position_tol) != 0) t->position_tol = 0;
  if (json_number(doc, "/target/tolerance/heading", &t->heading_tol) != 0) t->heading_tol = 0;
  fy_document_destroy(doc);
  return 0;
}

int rr_figure_target(const char *cmd, const rr_FigureOpts *o, rr_FigureTarget *t) {
  memset(t, 0, sizeof *t);
  if (o->plan) {
    int code = read_plan(cmd, o->plan, t);
    if (code) return code;
  }
  if (o->target) {
    /* as for rootless plan, the heading may be `free` (drawn without it); a
     * free position has nothing to draw */
    char buf[200];
    const char *c = strrchr(o->target, ',');
    int free_phi = c && !strcmp(c + 1, "free") && (size_t)(c - o->target) < sizeof buf;
    if (free_phi) snprintf(buf, sizeof buf, "%.*s", (int)(c - o->target), o->target);
    if (free_phi ? parse_list(buf, t->pose, 2) != 2 : parse_list(o->target, t->pose, 3) != 3) {
      rr_cli_error(cmd, "--target '%s': expected X,Y,PHI (m, m, rad; PHI may be `free`)",
                   o->target);
      return RR_EXIT_INPUT;
    }
    if (free_phi) t->pose[2] = NAN;
    t->set = 1;
  }
  if (o->tolerance) {
    double tol[2] = {0, 0};
    int n = parse_list(o->tolerance, tol, 2);
    if (n < 1 || tol[0] < 0 || tol[1] < 0) {
      rr_cli_error(cmd, "--tolerance '%s': expected POS[,HEADING] >= 0 (m, rad)", o->tolerance);
      return RR_EXIT_INPUT;
    }
    if (!t->set) {
      rr_cli_error(cmd, "--tolerance needs a target (--target X,Y,PHI or --plan RESULT.json)");
      return RR_EXIT_INPUT;
    }
    t->position_tol = tol[0];
    if (n == 2) t->heading_tol = tol[1];
  }
  return 0;
}

int rr_figure_add_options(struct option *opts, int n) {
  static const struct option shared[] = {
      {"problem", required_argument, NULL, 300}, {"set", required_argument, NULL, 301},
      {"length", required_argument, NULL, 302},  {"target", required_argument, NULL, 303},
      {"tolerance", required_argument, NULL, 304}, {"plan", required_argument, NULL, 305}};
  for (size_t i = 0; i < sizeof shared / sizeof shared[0]; i++) opts[n++] = shared[i];
  return n;
}

int rr_figure_opt(rr_FigureOpts *o, int val, const char *arg) {
  switch (val) {
    case 300: o->problem = arg; return 1;
    case 301: o->sets[o->nsets++] = arg; return 1; /* sets has room for argc entries */
    case 302: o->length = arg; return 1;
    case 303: o->target = arg; return 1;
    case 304: o->tolerance = arg; return 1;
    case 305: o->plan = arg; return 1;
    default: return 0;
  }
}
