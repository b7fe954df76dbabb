/* result_json.c: plan results written and read as JSON with cJSON. */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "json_number.h"
#include "read_bounded.h"
#include "result_impl.h"
#include "rootless/result.h"

static const char *objective_name(rr_Objective o) {
  switch (o) {
    case RR_OBJECTIVE_EFFORT: return "effort";
    case RR_OBJECTIVE_ENERGY: return "energy";
    case RR_OBJECTIVE_TIME: return "time";
    case RR_OBJECTIVE_NONE: return "none";
  }
  return "?";
}

/* A number that reads back to the same double. cJSON's own writer prints 15
 * digits whenever they come within an epsilon of the value, so a gait read
 * back from its file could differ in the last bit from the one verified;
 * the shortest of 15, 16 or 17 digits that round-trips is written instead.
 * Non-finite numbers become null (free target components read back as NaN). */
cJSON *rr__json_number(double v) {
  if (!isfinite(v)) return cJSON_CreateNull();
  char buf[32];
  for (int digits = 15; digits <= 17; digits++) {
    snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (strtod(buf, NULL) == v) break;
  }
  /* the C locale's '.' whatever the locale (JSON has no other) */
  const char *dp = localeconv()->decimal_point;
  if (dp && dp[0] && dp[0] != '.' && !dp[1])
    for (char *c = buf; *c; c++)
      if (*c == dp[0]) *c = '.';
  return cJSON_CreateRaw(buf);
}

static void add_number(cJSON *o, const char *key, double v) {
  cJSON_AddItemToObject(o, key, rr__json_number(v));
}

static cJSON *vec(const double *v, int n) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < n; i++) cJSON_AddItemToArray(a, rr__json_number(v[i]));
  return a;
}

static void add_gait_params(cJSON *o, const rr_GaitParams *g) {
  add_number(o, "amplitude", g->amplitude);
  add_number(o, "frequency", g->frequency);
  add_number(o, "phase_lag", g->phase_lag);
  add_number(o, "offset", g->offset);
}

static cJSON *gait_json(const rr_PlanResult *r) {
  cJSON *g = cJSON_CreateObject();
  if (!g) return NULL;
  cJSON_AddStringToObject(g, "mode", r->nnodes > 1 ? "schedule" : "constant");
  add_number(g, "phase0", r->phase0);
  if (r->nnodes == 1) {
    add_gait_params(g, &r->params[0]);
    return g;
  }
  cJSON *nodes = cJSON_AddArrayToObject(g, "nodes");
  for (int i = 0; nodes && i < r->nnodes; i++) {
    cJSON *nd = cJSON_CreateObject();
    if (!nd) break;
    add_number(nd, "t", r->times[i]);
    add_gait_params(nd, &r->params[i]);
    add_number(nd, "phase", r->phases[i]);
    cJSON_AddItemToArray(nodes, nd);
  }
  return g;
}

/* The history, one line per entry: cJSON_Print would spread each small
 * object over seven lines, so the array is printed here (unformatted
 * entries) and added as raw text. NULL when out of memory. */
static cJSON *history_json(const rr_PlanResult *r) {
  size_t cap = 64 + (size_t)r->nhistory * 128, len = 0;
  char *text = malloc(cap);
  if (!text) return NULL;
  text[len++] = '[';
  for (int i = 0; i < r->nhistory; i++) {
    const rr_PlanIterate *h = &r->history[i];
    cJSON *e = cJSON_CreateObject();
    if (e) {
      add_number(e, "start", h->start);
      add_number(e, "phase", h->phase);
      add_number(e, "iteration", h->iteration);
      add_number(e, "objective", h->objective);
      add_number(e, "infeasibility", h->infeasibility);
    }
    char *one = e ? cJSON_PrintUnformatted(e) : NULL;
    cJSON_Delete(e);
    size_t n = one ? strlen(one) : 0;
    char *grown = one && len + n + 8 > cap ? realloc(text, cap = 2 * (len + n + 8)) : text;
    if (!one || !grown) {
      free(one);
      free(grown ? grown : text);
      return NULL;
    }
    text = grown;
    if (i) memcpy(text + len, ",\n\t\t", 4), len += 4;
    memcpy(text + len, one, n), len += n;
    free(one);
  }
  text[len++] = ']';
  text[len] = '\0';
  cJSON *raw = cJSON_CreateRaw(text);
  free(text);
  return raw;
}

char *rr_result_to_json(const rr_PlanResult *r, const rr_Problem *p, int partial) {
  cJSON *o = cJSON_CreateObject();
  if (!o) return NULL;
  cJSON_AddStringToObject(o, "status", partial ? "interrupted" : rr_plan_status_str(r->status));
  cJSON_AddBoolToObject(o, "partial", partial);
  cJSON_AddStringToObject(o, "message", r->message);
  cJSON *s = cJSON_AddObjectToObject(o, "solver");
  cJSON_AddStringToObject(s, "name", r->solver);
  cJSON_AddStringToObject(s, "status", r->solver_status);
  add_number(s, "code", r->solver_code);
  if (p) {
    cJSON *t = cJSON_AddObjectToObject(o, "target");
    cJSON_AddStringToObject(t, "point", p->target.point == RR_TARGET_COM ? "com" : "head");
    cJSON_AddItemToObject(t, "pose", vec(p->target.pose, 3));
    cJSON *tol = cJSON_AddObjectToObject(t, "tolerance");
    add_number(tol, "position", p->target.tol_position);
    add_number(tol, "heading", p->target.tol_heading);
  }
  if (r->status != RR_PLAN_FAILED) { /* failed: no verification run ended, no pose to give */
    cJSON *rc = cJSON_AddObjectToObject(o, "reached");
    cJSON_AddItemToObject(rc, "pose", vec(r->reached, 3));
    cJSON_AddItemToObject(rc, "head", vec(r->head, 3));
    cJSON_AddItemToObject(rc, "com", vec(r->com, 2));
    cJSON *e = cJSON_AddObjectToObject(o, "error");
    add_number(e, "position", r->err_position);
    add_number(e, "heading", r->err_heading);
  }
  if (r->params) cJSON_AddItemToObject(o, "gait", gait_json(r));
  add_number(o, "horizon", r->horizon);
  cJSON *ob = cJSON_AddObjectToObject(o, "objective");
  cJSON_AddStringToObject(ob, "kind", p ? objective_name(p->plan.objective) : "?");
  if (r->status != RR_PLAN_FAILED) add_number(ob, "value", r->objective); /* the verified one */
  add_number(ob, "solver_value", r->solver_objective);
  add_number(o, "iterations", r->iterations);
  /* horizon equivalents are sums of segment shares (1/S, or t/T when the
   * horizon is free): rounded to 1e-6 so 637 is not 637.00000000007636 */
  add_number(o, "simulations", round(r->simulations * 1e6) / 1e6);
  add_number(o, "rhs_evaluations", (double)r->rhs_evaluations);
  add_number(o, "wall_time_s", r->wall_time);
  cJSON *st = cJSON_AddObjectToObject(o, "starts");
  add_number(st, "run", r->starts);
  add_number(st, "best", r->start);
  /* where the winning start began (plan.guess) */
  if (r->guess[0]) {
    cJSON *gs = cJSON_AddObjectToObject(st, "guess");
    cJSON_AddStringToObject(gs, "source", r->guess);
    add_gait_params(gs, &r->guess_gait);
  }
  /* the gait-cycle map the guesses came from, and why given motions were not used */
  if (r->map[0] || r->map_note[0]) {
    cJSON *mp = cJSON_AddObjectToObject(o, "map");
    cJSON_AddStringToObject(mp, "source", r->map[0] ? r->map : "none");
    add_number(mp, "simulations", round(r->map_simulations * 1e6) / 1e6);
    if (r->map_note[0]) cJSON_AddStringToObject(mp, "note", r->map_note);
  }
  if (r->segments > 0) add_number(o, "segments", r->segments);
  if (r->jacobian_check >= 0) add_number(o, "derivative_check", r->jacobian_check);
  if (r->peak_torque_joint > 0) {
    /* over the verified trajectory, not only at the nodes (rootless/plan.h) */
    cJSON *pt = cJSON_AddObjectToObject(o, "peak_torque");
    add_number(pt, "value", r->peak_torque);
    add_number(pt, "t", r->peak_torque_time);
    add_number(pt, "joint", r->peak_torque_joint);
    if (p && p->plan.torque_limit > 0) add_number(pt, "limit", p->plan.torque_limit);
  }
  /* every start's solver history (rootless/plan.h: rr_PlanIterate) */
  if (r->nhistory > 0) {
    cJSON *h = history_json(r);
    if (!h) {
      cJSON_Delete(o);
      return NULL;
    }
    cJSON_AddItemToObject(o, "history", h);
  }
  if (p) {
    char *pj = rr_problem_to_json(p);
    cJSON *pp = pj ? cJSON_Parse(pj) : NULL;
    free(pj);
    if (pp) cJSON_AddItemToObject(o, "problem", pp);
  }
  char *text = cJSON_Print(o);
  cJSON_Delete(o);
  return text;
}

rr_Status rr_result_write_json(const rr_PlanResult *r, const rr_Problem *p, int partial, FILE *f) {
  char *text = rr_result_to_json(r, p, partial);
  if (!text) return RR_ERR_MEMORY;
  int ok = fputs(text, f) >= 0 && fputc('\n', f) != EOF;
  free(text);
  return ok ? RR_OK : RR_ERR_IO;
}

/* --- reading --------------------------------------------------------------------- */

typedef struct Reader {
  const char *name;
  char *err;
  int errlen;
} Reader;

static rr_Status fail(const Reader *R, const char *field, const char *what) {
  if (R->err) snprintf(R->err, (size_t)R->errlen, "%s: %s: %s", R->name, field, what);
  return RR_ERR_INPUT;
}

static rr_Status number(const Reader *R, const cJSON *o, const char *key, const char *field,
                        double *out) {
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!v) return fail(R, field, "missing");
  if (!cJSON_IsNumber(v)) return fail(R, field, "expected a number");
  if (!isfinite(v->valuedouble)) return fail(R, field, "not a finite number");
  *out = v->valuedouble;
  return RR_OK;
}

static rr_Status params(const Reader *R, const cJSON *o, const char *at, rr_GaitParams *g) {
  static const char *keys[4] = {"amplitude", "frequency", "phase_lag", "offset"};
  double *dst[4] = {&g->amplitude, &g->frequency, &g->phase_lag, &g->offset};
  char field[96];
  for (int k = 0; k < 4; k++) {
    snprintf(field, sizeof field, "%s.%s", at, keys[k]);
    rr_Status st = number(R, o, keys[k], field, dst[k]);
    if (st) return st;
  }
  return RR_OK;
}

static rr_Status read_gait(const Reader *R, const cJSON *g, rr_PlanResult *r) {
  const cJSON *mode = cJSON_GetObjectItemCaseSensitive(g, "mode");
  if (!cJSON_IsString(mode)) return fail(R, "gait.mode", "expected \"constant\" or \"schedule\"");
  rr_Status st = number(R, g, "phase0", "gait.phase0", &r->phase0);
  if (st) return st;
  int schedule = strcmp(mode->valuestring, "schedule") == 0;
  if (!schedule && strcmp(mode->valuestring, "constant") != 0)
    return fail(R, "gait.mode", "expected \"constant\" or \"schedule\"");
  const cJSON *nodes = schedule ? cJSON_GetObjectItemCaseSensitive(g, "nodes") : NULL;
  if (schedule && !cJSON_IsArray(nodes)) return fail(R, "gait.nodes", "expected a list of nodes");
  int nn = schedule ? cJSON_GetArraySize(nodes) : 1;
  if (nn < 1 || nn > 10001) return fail(R, "gait.nodes", "expected 2 to 10001 nodes");
  if (schedule && nn < 2) return fail(R, "gait.nodes", "a schedule needs at least 2 nodes");
  r->params = calloc((size_t)nn, sizeof(rr_GaitParams));
  r->times = calloc((size_t)nn, sizeof(double));
  r->phases = calloc((size_t)nn, sizeof(double));
  if (!r->params || !r->times || !r->phases) return RR_ERR_MEMORY;
  r->nnodes = nn;
  r->mode = schedule ? RR_PLAN_SCHEDULE : RR_PLAN_CONSTANT;
  if (!schedule) {
    r->phases[0] = r->phase0;
    return params(R, g, "gait", &r->params[0]);
  }
  char at[64];
  for (int i = 0; i < nn; i++) {
    const cJSON *nd = cJSON_GetArrayItem(nodes, i);
    snprintf(at, sizeof at, "gait.nodes[%d]", i);
    if (!cJSON_IsObject(nd)) return fail(R, at, "expected an object");
    char field[96];
    snprintf(field, sizeof field, "%s.t", at);
    if ((st = number(R, nd, "t", field, &r->times[i]))) return st;
    if (i > 0 && !(r->times[i] > r->times[i - 1])) return fail(R, field, "node times must increase");
    snprintf(field, sizeof field, "%s.phase", at);
    if ((st = number(R, nd, "phase", field, &r->phases[i]))) return st;
    if ((st = params(R, nd, at, &r->params[i]))) return st;
  }
  return RR_OK;
}

/* an integer in [0, 2^31) at key of o (field names it) */
static rr_Status count(const Reader *R, const cJSON *o, const char *key, const char *field,
                       int *out) {
  double v = 0;
  rr_Status st = number(R, o, key, field, &v);
  if (st) return st;
  if (!(v >= 0 && v < 2147483648.0 && v == floor(v))) return fail(R, field, "expected an integer >= 0");
  *out = (int)v;
  return RR_OK;
}

/* `history` (optional: files before it have none), every entry checked */
static rr_Status read_history(const Reader *R, const cJSON *h, rr_PlanResult *r) {
  if (!h) return RR_OK;
  if (!cJSON_IsArray(h)) return fail(R, "history", "expected a list of iterates");
  int n = cJSON_GetArraySize(h);
  if (n == 0) return RR_OK;
  r->history = calloc((size_t)n, sizeof *r->history);
  if (!r->history) return RR_ERR_MEMORY;
  r->nhistory = n;
  int i = 0;
  for (const cJSON *e = h->child; e; e = e->next, i++) {
    rr_PlanIterate *it = &r->history[i];
    char at[48], field[80];
    snprintf(at, sizeof at, "history[%d]", i);
    if (!cJSON_IsObject(e)) return fail(R, at, "expected an object");
    rr_Status st;
    snprintf(field, sizeof field, "%s.start", at);
    if ((st = count(R, e, "start", field, &it->start))) return st;
    snprintf(field, sizeof field, "%s.iteration", at);
    if ((st = count(R, e, "iteration", field, &it->iteration))) return st;
    snprintf(field, sizeof field, "%s.phase", at);
    if (cJSON_GetObjectItemCaseSensitive(e, "phase") && (st = count(R, e, "phase", field, &it->phase)))
      return st;
    snprintf(field, sizeof field, "%s.objective", at);
    if ((st = number(R, e, "objective", field, &it->objective))) return st;
    snprintf(field, sizeof field, "%s.infeasibility", at);
    if ((st = number(R, e, "infeasibility", field, &it->infeasibility))) return st;
  }
  return RR_OK;
}

rr_Status rr_result_parse_json(const char *text, const char *name, rr_PlanResult *r, char *err,
                               int errlen) {
  Reader R = {name ? name : "result", err, errlen};
  memset(r, 0, sizeof *r);
  r->jacobian_check = -1;
  cJSON *o = cJSON_Parse(text);
  if (!o) return fail(&R, "JSON", "not valid JSON");
  rr_Status st = RR_OK;
  if (!cJSON_IsObject(o)) st = fail(&R, "JSON", "expected an object");
  const cJSON *g = st ? NULL : cJSON_GetObjectItemCaseSensitive(o, "gait");
  if (!st && !cJSON_IsObject(g)) st = fail(&R, "gait", "missing (not a plan result?)");
  if (!st) st = read_gait(&R, g, r);
  if (!st) st = number(&R, o, "horizon", "horizon", &r->horizon);
  if (!st && !(r->horizon > 0)) st = fail(&R, "horizon", "must be > 0");
  if (!st && r->nnodes > 1 && fabs(r->times[r->nnodes - 1] - r->horizon) > 1e-9 * r->horizon)
    st = fail(&R, "gait.nodes", "the last node time must equal the horizon");
  const cJSON *s = st ? NULL : cJSON_GetObjectItemCaseSensitive(o, "status");
  r->status = RR_PLAN_FAILED; /* without a status string: not a reach (0 would be one) */
  if (!st && cJSON_IsString(s)) {
    static const rr_PlanStatus all[] = {RR_PLAN_REACHED, RR_PLAN_NOT_REACHED, RR_PLAN_INFEASIBLE,
                                        RR_PLAN_FAILED};
    for (int i = 0; i < 4; i++)
      if (strcmp(s->valuestring, rr_plan_status_str(all[i])) == 0) r->status = all[i];
  }
  if (!st) st = read_history(&R, cJSON_GetObjectItemCaseSensitive(o, "history"), r);
  const cJSON *e = st ? NULL : cJSON_GetObjectItemCaseSensitive(o, "error");
  if (!st && cJSON_IsObject(e)) {
    double v;
    if (number(&R, e, "position", "error.position", &v) == RR_OK) r->err_position = v;
    if (number(&R, e, "heading", "error.heading", &v) == RR_OK) r->err_heading = v;
    if (err && errlen > 0) err[0] = '\0';
  }
  cJSON_Delete(o);
  if (st) rr_plan_result_free(r);
  return st;
}

rr_Status rr__result_read_json(const char *path, const volatile sig_atomic_t *stop,
                               rr_PlanResult *r, char *err, int errlen) {
  memset(r, 0, sizeof *r);
  char *text = NULL, why[256];
  size_t len = 0;
  rr_Status st = rr__read_bounded(path, RR_READ_CAP, stop, &text, &len, why, sizeof why);
  if (st != RR_OK) {
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "%s: %s", path, why);
    return st;
  }
  st = rr_result_parse_json(text, path, r, err, errlen);
  free(text);
  return st;
}

rr_Status rr_result_read_json(const char *path, rr_PlanResult *r, char *err, int errlen) {
  return rr__result_read_json(path, NULL, r, err, errlen);
}
