/* problem_read.c: a problem file's keys into rr_Problem, and the loader.
 *
 *   bounded read (rr__read_bounded) -> rr__parse_document -> overrides ->
 *   rr__walk (unknown keys, sections that are not mappings) -> every key in
 *   table order over the defaults (required, type, tag, range, list length)
 *   -> the rows' cross-key checks -> the library's own checks (model, sim,
 *   plan, gait, and a library spec's grid: problem_grid.c).
 *
 * Scalars follow the YAML 1.2 core schema; an explicit tag is honoured:
 * `!!str 0.1` is a string, refused where a number is expected. */
#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "problem_impl.h"
#include "read_bounded.h"
#include "solve_ipopt.h"

#define NOWHERE rr__nowhere

/* ---- scalars --------------------------------------------------------------- */

char *rr__dup_text(const char *s, size_t n) {
  char *d = malloc(n + 1);
  if (!d) return NULL;
  memcpy(d, s, n);
  d[n] = '\0';
  return d;
}

/* A scalar's explicit tag: none, one of the YAML 1.2 core schema's, or another. */
typedef enum Tag { TAG_NONE, TAG_STR, TAG_INT, TAG_FLOAT, TAG_BOOL, TAG_NULL, TAG_OTHER } Tag;

static Tag tag_of(struct fy_node *n) {
  static const struct {
    const char *name;
    Tag tag;
  } core[] = {{"tag:yaml.org,2002:str", TAG_STR},     {"tag:yaml.org,2002:int", TAG_INT},
              {"tag:yaml.org,2002:float", TAG_FLOAT}, {"tag:yaml.org,2002:bool", TAG_BOOL},
              {"tag:yaml.org,2002:null", TAG_NULL}};
  size_t len = 0;
  const char *t = n ? fy_node_get_tag(n, &len) : NULL;
  if (!t || len == 0) return TAG_NONE;
  for (size_t i = 0; i < sizeof core / sizeof core[0]; i++)
    if (len == strlen(core[i].name) && memcmp(t, core[i].name, len) == 0) return core[i].tag;
  return TAG_OTHER; /* "!" (non-specific: a string), "!foo", !!binary, ... */
}

/* A scalar whose type the core schema resolves from its text (a number, a
 * bool, null): plain and untagged, or tagged !!int, !!float, !!bool or
 * !!null. `!!str 0.1` and "0.1" are strings. */
int rr__is_plain(struct fy_node *n) {
  Tag t = tag_of(n);
  if (t == TAG_NONE) return fy_node_get_style(n) == FYNS_PLAIN;
  return t == TAG_INT || t == TAG_FLOAT || t == TAG_BOOL || t == TAG_NULL;
}

/* YAML 1.2 core schema null: no value, ~, null */
int rr__is_null(struct fy_node *n) {
  if (!n) return 1;
  Tag t = tag_of(n);
  if (t == TAG_NULL) return 1;
  if (t != TAG_NONE) return 0; /* `!!str` with no text: the empty string */
  if (fy_node_is_null(n)) return 1;
  if (!fy_node_is_scalar(n) || !rr__is_plain(n)) return 0;
  size_t len = 0;
  const char *s = fy_node_get_scalar(n, &len);
  if (!s || len == 0) return 1;
  const char *names[] = {"~", "null", "Null", "NULL"};
  for (int i = 0; i < 4; i++)
    if (len == strlen(names[i]) && memcmp(s, names[i], len) == 0) return 1;
  return 0;
}

/* The text of a non-null scalar, NUL-terminated into buf; 0 if n is not one
 * or does not fit. */
int rr__scalar_text(struct fy_node *n, char *buf, size_t size) {
  if (!n || !fy_node_is_scalar(n) || rr__is_null(n)) return 0;
  size_t len = 0;
  const char *s = fy_node_get_scalar(n, &len);
  if (!s || len >= size || memchr(s, '\0', len)) return 0;
  memcpy(buf, s, len);
  buf[len] = '\0';
  return 1;
}

static int digits(const char **s) {
  int n = 0;
  for (; **s >= '0' && **s <= '9'; (*s)++) n++;
  return n;
}

/* YAML 1.2 core int: [-+]?[0-9]+ */
static int is_integer_text(const char *s) {
  if (*s == '-' || *s == '+') s++;
  return digits(&s) > 0 && *s == '\0';
}

/* YAML 1.2 core float: [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)? */
static int is_number_text(const char *s) {
  if (*s == '-' || *s == '+') s++;
  int n = digits(&s);
  if (*s == '.') {
    s++;
    n += digits(&s);
  }
  if (n == 0) return 0;
  if (*s == 'e' || *s == 'E') {
    s++;
    if (*s == '-' || *s == '+') s++;
    if (digits(&s) == 0) return 0;
  }
  return *s == '\0';
}

/* YAML 1.2 core .inf and .nan */
static int is_nonfinite_text(const char *s) {
  const char *inf[] = {".inf", ".Inf", ".INF"}, *nan[] = {".nan", ".NaN", ".NAN"};
  const char *t = (*s == '-' || *s == '+') ? s + 1 : s;
  for (int i = 0; i < 3; i++)
    if (strcmp(t, inf[i]) == 0 || strcmp(s, nan[i]) == 0) return 1;
  return 0;
}

/* strtod in any locale: the file's decimal point is always '.' */
static double parse_double(const char *text) {
  char buf[TEXT_LEN];
  snprintf(buf, sizeof buf, "%s", text);
  const char *dp = localeconv()->decimal_point;
  if (dp && dp[0] && dp[0] != '.' && !dp[1])
    for (char *c = buf; *c; c++)
      if (*c == '.') *c = dp[0];
  return strtod(buf, NULL);
}

/* "null", "a list", "a mapping", 2.5, 'abc', the string "5" */
const char *rr__describe(struct fy_node *n, char *buf, size_t size) {
  char text[TEXT_LEN];
  if (rr__is_null(n)) return "null";
  if (fy_node_is_sequence(n)) return "a list";
  if (fy_node_is_mapping(n)) return "a mapping";
  if (!rr__scalar_text(n, text, sizeof text)) return "a long string";
  Tag t = tag_of(n);
  if (t == TAG_STR || t == TAG_OTHER) {
    /* the tag as written: !!str for the core schema's long form */
    size_t len = 0;
    const char *tag = fy_node_get_tag(n, &len), *core = "tag:yaml.org,2002:";
    int is_core = len > strlen(core) && memcmp(tag, core, strlen(core)) == 0;
    if (is_core) tag += strlen(core), len -= strlen(core);
    snprintf(buf, size, "%s\"%.60s\" (tagged %s%.*s)", t == TAG_STR ? "the string " : "", text,
             is_core ? "!!" : "", (int)(len < 40 ? len : 40), tag);
  } else if (!rr__is_plain(n))
    snprintf(buf, size, "the string \"%.60s\"", text);
  else if (is_number_text(text) || is_nonfinite_text(text))
    snprintf(buf, size, "%.60s", text);
  else
    snprintf(buf, size, "'%.60s'", text);
  return buf;
}

/* "must be > 0", "must be in [1e-15, 1)" */
static void range_text(const Key *k, char *buf, size_t size) {
  if (k->lo_kind && k->hi_kind)
    snprintf(buf, size, "must be in %c%.15g, %.15g%c", k->lo_kind == B_OPEN ? '(' : '[', k->lo,
             k->hi, k->hi_kind == B_OPEN ? ')' : ']');
  else if (k->lo_kind)
    snprintf(buf, size, "must be %s %.15g", k->lo_kind == B_OPEN ? ">" : ">=", k->lo);
  else
    snprintf(buf, size, "must be %s %.15g", k->hi_kind == B_OPEN ? "<" : "<=", k->hi);
}

static int in_range(const Key *k, double v) {
  if (k->lo_kind == B_OPEN && !(v > k->lo)) return 0;
  if (k->lo_kind == B_CLOSED && !(v >= k->lo)) return 0;
  if (k->hi_kind == B_OPEN && !(v < k->hi)) return 0;
  if (k->hi_kind == B_CLOSED && !(v <= k->hi)) return 0;
  return 1;
}

static rr_Status check_range(Loader *L, const Key *k, double v, const char *text,
                             struct fy_node *n, struct fy_node *fb, const char *path) {
  if (in_range(k, v)) return RR_OK;
  char must[96];
  range_text(k, must, sizeof must);
  return rr__fail_at(L, n, fb, path, "%s, got %s", must, text);
}

/* A number (or the key's word) at node n; path names it in messages. */
static rr_Status read_number(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                             const char *path, double *out) {
  char text[TEXT_LEN], got[96], what[48];
  int ok = rr__scalar_text(n, text, sizeof text);
  if (ok && k->word && strcmp(text, k->word) == 0) {
    *out = k->word_value;
    return RR_OK;
  }
  if (ok && rr__is_plain(n) && is_nonfinite_text(text))
    return rr__fail_at(L, n, fb, path, "not a finite number: %s", text);
  if (!ok || !rr__is_plain(n) || !is_number_text(text)) {
    snprintf(what, sizeof what, "a number%s%s%s", k->word ? " or '" : "",
             k->word ? k->word : "", k->word ? "'" : "");
    return rr__fail_at(L, n, fb, path, "expected %s, got %s", what, rr__describe(n, got, sizeof got));
  }
  double v = parse_double(text);
  if (!isfinite(v))
    return rr__fail_at(L, n, fb, path, "not a finite number: %s is out of range of a double", text);
  *out = v;
  return check_range(L, k, v, text, n, fb, path);
}

static rr_Status read_integer(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                              long min, long max, long *out) {
  char text[TEXT_LEN], got[96];
  if (!rr__scalar_text(n, text, sizeof text) || !rr__is_plain(n) || !is_integer_text(text))
    return rr__fail_at(L, n, fb, k->path, "expected an integer, got %s", rr__describe(n, got, sizeof got));
  errno = 0;
  long v = strtol(text, NULL, 10);
  if (errno == ERANGE || v < min || v > max)
    return rr__fail_at(L, n, fb, k->path, "integer out of range: %s", text);
  *out = v;
  return check_range(L, k, (double)v, text, n, fb, k->path);
}

/* "RPR or PPR", "viscous, coulomb or none" */
static void names_text(const Name *names, char *buf, size_t size) {
  size_t len = 0;
  buf[0] = '\0';
  for (const Name *e = names; e->name && len < size; e++) {
    int n = snprintf(buf + len, size - len, "%s%s", e == names ? "" : e[1].name ? ", " : " or ",
                     e->name);
    if (n < 0) return;
    len += (size_t)n;
  }
}

static rr_Status read_enum(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                           int *out) {
  char text[TEXT_LEN], got[96], allowed[160];
  names_text(k->names, allowed, sizeof allowed);
  if (!rr__scalar_text(n, text, sizeof text))
    return rr__fail_at(L, n, fb, k->path, "expected %s, got %s", allowed, rr__describe(n, got, sizeof got));
  for (const Name *e = k->names; e->name; e++)
    if (strcmp(text, e->name) == 0) {
      *out = e->value;
      return RR_OK;
    }
  return rr__fail_at(L, n, fb, k->path, "unknown value '%.60s' (expected %s)", text, allowed);
}

static rr_Status read_string(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                             char **out) {
  char got[96];
  size_t len = 0;
  const char *s = (n && fy_node_is_scalar(n) && !rr__is_null(n)) ? fy_node_get_scalar(n, &len) : NULL;
  if (!s) return rr__fail_at(L, n, fb, k->path, "expected a string, got %s", rr__describe(n, got, sizeof got));
  *out = rr__dup_text(s, len);
  return *out ? RR_OK : rr__no_memory(L);
}

static rr_Status read_bool(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                           int *out) {
  static const char *yes[] = {"true", "True", "TRUE"}, *no[] = {"false", "False", "FALSE"};
  char text[TEXT_LEN], got[96];
  if (rr__scalar_text(n, text, sizeof text) && rr__is_plain(n))
    for (int i = 0; i < 3; i++) {
      if (strcmp(text, yes[i]) == 0) return (*out = 1, RR_OK);
      if (strcmp(text, no[i]) == 0) return (*out = 0, RR_OK);
    }
  return rr__fail_at(L, n, fb, k->path, "expected true or false, got %s", rr__describe(n, got, sizeof got));
}

/* A free-form mapping of solver options: each value an integer, a number or
 * a word, kept as given for the solver to judge. */
static rr_Status read_options(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                              rr_SolverOptions *out) {
  char got[96], path[PATH_LEN], text[TEXT_LEN];
  out->n = 0;
  out->items = NULL;
  if (rr__is_null(n)) return RR_OK;
  if (!fy_node_is_mapping(n))
    return rr__fail_at(L, n, fb, k->path, "expected a mapping of solver options, got %s",
                   rr__describe(n, got, sizeof got));
  int m = fy_node_mapping_item_count(n);
  out->items = calloc((size_t)(m > 0 ? m : 1), sizeof(rr_SolverOption));
  if (!out->items) return rr__no_memory(L);
  void *it = NULL;
  struct fy_node_pair *pr;
  while ((pr = fy_node_mapping_iterate(n, &it))) {
    struct fy_node *kn = fy_node_pair_key(pr), *v = fy_node_pair_value(pr);
    rr_SolverOption *o = &out->items[out->n];
    if (!rr__scalar_text(kn, o->name, sizeof o->name))
      return rr__fail_at(L, kn, n, k->path, "option names must be short words, got %s",
                     rr__describe(kn, got, sizeof got));
    snprintf(path, sizeof path, "%s.%s", k->path, o->name);
    if (!rr__scalar_text(v, text, sizeof text) || strlen(text) >= sizeof o->string)
      return rr__fail_at(L, v, kn, path, "expected a number or a word, got %s",
                     rr__describe(v, got, sizeof got));
    if (rr__is_plain(v) && is_nonfinite_text(text))
      return rr__fail_at(L, v, kn, path, "not a finite number: %s", text);
    if (rr__is_plain(v) && is_integer_text(text)) {
      errno = 0;
      o->integer = strtol(text, NULL, 10);
      if (errno == ERANGE) return rr__fail_at(L, v, kn, path, "integer out of range: %s", text);
      o->type = RR_OPT_INTEGER;
    } else if (rr__is_plain(v) && is_number_text(text)) {
      o->number = parse_double(text);
      if (!isfinite(o->number)) return rr__fail_at(L, v, kn, path, "not a finite number: %s", text);
      o->type = RR_OPT_NUMBER;
    } else {
      memcpy(o->string, text, strlen(text) + 1); /* fits: checked above */
      o->type = RR_OPT_STRING;
    }
    out->n++;
  }
  /* plan.ipopt: refused (files, printing) or checked by Ipopt, silently */
  int bad = -1;
  char why[256];
  if (strcmp(k->path, "plan.ipopt") != 0 || !rr__ipopt_options_check(out, &bad, why, sizeof why))
    return RR_OK;
  if (bad < 0) return rr__no_memory(L);
  it = NULL;
  for (int j = 0; (pr = fy_node_mapping_iterate(n, &it)); j++)
    if (j == bad) break;
  snprintf(path, sizeof path, "%s.%s", k->path, out->items[bad].name);
  return rr__fail_at(L, pr ? fy_node_pair_value(pr) : n, pr ? fy_node_pair_key(pr) : fb, path, "%s",
                     why);
}

/* ---- lists ----------------------------------------------------------------- */

/* "3 values", "9 values, one per link (robot.links = 9)" */
static void count_text(const Key *k, int count, char *buf, size_t size) {
  if (k->count == PER_LINK)
    snprintf(buf, size, "%d values, one per link (robot.links = %d)", count, count);
  else if (k->count == PER_JOINT)
    snprintf(buf, size, "%d values, one per joint (robot.links - 1 = %d)", count, count);
  else
    snprintf(buf, size, "%d values", count);
}

static rr_Status read_list(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                           double *dst, int count) {
  char want[96], got[96], path[PATH_LEN];
  count_text(k, count, want, sizeof want);
  if (n && fy_node_is_sequence(n)) {
    int m = fy_node_sequence_item_count(n);
    if (m != count) return rr__fail_at(L, n, fb, k->path, "expected %s, got %d", want, m);
    void *it = NULL;
    struct fy_node *item;
    for (int j = 0; (item = fy_node_sequence_iterate(n, &it)); j++) {
      snprintf(path, sizeof path, "%s[%d]", k->path, j);
      rr_Status st = read_number(L, k, item, n, path, &dst[j]);
      if (st) return st;
    }
    return RR_OK;
  }
  if ((k->flags & BCAST) && n && fy_node_is_scalar(n) && !rr__is_null(n)) {
    double v = 0;
    rr_Status st = read_number(L, k, n, fb, k->path, &v);
    for (int j = 0; j < count && !st; j++) dst[j] = v;
    return st;
  }
  return rr__fail_at(L, n, fb, k->path, "expected %s%s, got %s",
                 (k->flags & BCAST) ? "a number or a list of " : "a list of ", want,
                 rr__describe(n, got, sizeof got));
}

/* an owned per-link or per-joint array, allocated here */
static rr_Status read_owned_list(Loader *L, const Key *k, struct fy_node *n, struct fy_node *kn) {
  int count = rr__list_count(k, L->p);
  double **slot = rr__field(L->p, k);
  *slot = calloc((size_t)(count > 0 ? count : 1), sizeof(double));
  if (!*slot) return rr__no_memory(L);
  if (kn) return read_list(L, k, n, kn, *slot, count);
  double v = k->fill ? k->fill() : 0.0;
  for (int j = 0; j < count; j++) (*slot)[j] = v;
  return RR_OK;
}

/* ---- reading every key ------------------------------------------------------ */

/* Key k from value node n (key node kn; both NULL when the key is absent). */
static rr_Status read_key(Loader *L, const Key *k, struct fy_node *n, struct fy_node *kn) {
  void *dst = rr__field(L->p, k);
  long v = 0;
  int e = 0;
  char text[TEXT_LEN];
  rr_Status st = RR_OK;
  if (!kn && (k->flags & REQ))
    return rr__report(L, RR_ERR_INPUT, rr__locate_key(L, (size_t)(k - SCHEMA)), k->path,
                  "required key is missing");
  if (rr__per_n(k)) return read_owned_list(L, k, n, kn);
  if (!kn) {
    /* absent: the default stays; strings are never NULL */
    if (k->kind != K_STRING) return RR_OK;
    *(char **)dst = rr__dup_text("", 0);
    return *(char **)dst ? RR_OK : rr__no_memory(L);
  }
  switch (k->kind) {
    case K_SECTION: return RR_OK;
    case K_INT:
      /* the word plain or quoted, as read_number takes it: a result's JSON
       * writes its problem's plan.segments: auto as the string "auto" */
      if (k->word && rr__scalar_text(n, text, sizeof text) && !strcmp(text, k->word)) {
        *(int *)dst = (int)k->word_value; /* plan.segments: auto */
        return RR_OK;
      }
      st = read_integer(L, k, n, kn, INT_MIN, INT_MAX, &v);
      if (!st) *(int *)dst = (int)v;
      return st;
    case K_LONG:
      st = read_integer(L, k, n, kn, LONG_MIN, LONG_MAX, &v);
      if (!st) *(long *)dst = v;
      return st;
    case K_REAL: return read_number(L, k, n, kn, k->path, dst);
    case K_REALS: return read_list(L, k, n, kn, dst, k->count);
    case K_ENUM:
      st = read_enum(L, k, n, kn, &e);
      if (!st) memcpy(dst, &e, sizeof e);
      return st;
    case K_STRING: return read_string(L, k, n, kn, dst);
    case K_BOOL: return read_bool(L, k, n, kn, dst);
    case K_OPTIONS: return read_options(L, k, n, kn, dst);
  }
  return RR_OK;
}

/* Every key in table order (so robot.links is known before the lists it
 * sizes), then the checks that involve several keys. */
static rr_Status read_all(Loader *L) {
  for (size_t i = 0; i < NKEYS; i++) {
    rr_Status st = read_key(L, &SCHEMA[i], L->value[i], L->keyn[i]);
    if (st) return st;
  }
  char msg[256];
  for (size_t i = 0; i < NKEYS; i++)
    if (SCHEMA[i].check && SCHEMA[i].check(L->p, msg, sizeof msg))
      return rr__report(L, RR_ERR_INPUT, rr__locate_key(L, i), SCHEMA[i].path, "%s%s", msg,
                    L->keyn[i] ? "" : " (the default)");
  return RR_OK;
}

static void link_model(rr_Problem *p) {
  if (!(p->plan.horizon > 0)) p->plan.horizon = p->sim.duration;
  if (p->solver && !p->solver[0]) {
    free(p->solver);
    p->solver = rr__dup_text("ipopt", 5);
  }
  snprintf(p->plan.solver, sizeof p->plan.solver, "%s", p->solver ? p->solver : "ipopt");
  p->model.nlinks = p->links;
  p->model.length = p->length;
  p->model.mass = p->mass;
  p->model.inertia = p->inertia;
  p->model.stiffness = p->stiffness;
  p->model.damping = p->damping;
  for (int a = 0; a < RR_NAXES; a++)
    rr__axis_resolved(p, a, &p->library.axis[a].from, &p->library.axis[a].to);
}

/* A library check's message, "KEY: reason" when it names a key: reported at
 * that key's line and column (or its override), else at the file. */
static rr_Status report_check(Loader *L, const char *fallback_key, const char *msg) {
  const char *colon = strstr(msg, ": ");
  if (colon && (size_t)(colon - msg) < PATH_LEN) {
    char key[PATH_LEN];
    snprintf(key, sizeof key, "%.*s", (int)(colon - msg), msg);
    int i = rr__find_key(key);
    if (i >= 0 && SCHEMA[i].kind != K_SECTION)
      return rr__report(L, RR_ERR_INPUT, rr__locate_key(L, (size_t)i), SCHEMA[i].path, "%s%s", colon + 2,
                    L->keyn[i] ? "" : " (the default)");
  }
  return rr__report(L, RR_ERR_INPUT, NOWHERE, fallback_key, "%s", msg);
}

/* The library's own checks, so that nothing the schema missed slips through. */
static rr_Status library_checks(Loader *L) {
  char msg[256] = "";
  rr_Model *m = rr_model_create(&L->p->model, msg, sizeof msg);
  if (!m) return rr__report(L, RR_ERR_INPUT, NOWHERE, "", "model: %s", msg);
  rr_model_destroy(m);
  if (rr_sim_options_check(&L->p->sim, msg, sizeof msg) != RR_OK)
    return report_check(L, "", msg);
  if (rr_plan_options_check(&L->p->plan, NULL, msg, (int)sizeof msg) != RR_OK)
    return report_check(L, "plan", msg);
  rr_Gait g;
  rr_problem_gait(L->p, &g);
  if (rr_gait_check(&g, msg, (int)sizeof msg) != RR_OK) return report_check(L, "", msg);
  char key[64] = "library";
  if (L->p->library.kind != RR_LIBRARY_NONE &&
      rr_library_spec_check(L->p, key, sizeof key, msg, (int)sizeof msg) != RR_OK) {
    int i = rr__find_key(key);
    return rr__report(L, RR_ERR_INPUT, i >= 0 ? rr__locate_key(L, (size_t)i) : NOWHERE, key, "%s", msg);
  }
  return RR_OK;
}

/* ---- loading ------------------------------------------------------------------- */

static rr_Status new_problem(Loader *L) {
  L->p = calloc(1, sizeof *L->p);
  if (L->p) L->p->source = rr__dup_text(L->path, strlen(L->path));
  if (!L->p || !L->p->source) return rr__no_memory(L);
  rr__problem_defaults(L->p);
  return RR_OK;
}

static rr_Status read_file(Loader *L) {
  char why[160];
  rr_Status st = rr__read_bounded(L->path, RR_READ_CAP, NULL, &L->text, &L->len, why, sizeof why);
  return st ? rr__report(L, st, NOWHERE, "", "%s", why) : RR_OK;
}

static void loader_free(Loader *L) {
  rr_problem_free(L->p);
  if (L->doc) fy_parse_document_destroy(L->parser, L->doc);
  if (L->parser) fy_parser_destroy(L->parser);
  if (L->diag) fy_diag_destroy(L->diag);
  free(L->text);
  free(L->origin);
  free(L->value);
  free(L->keyn);
}

/* Load from L->text (read from the file unless given), then everything after. */
static rr_Status load(Loader *L, const char *const *overrides, int noverrides, rr_Problem **out) {
  rr_Status st = L->text ? RR_OK : read_file(L);
  if (!st) {
    /* Arrays of node pointers: sized by the pointer type (clang-tidy's
     * bugprone-sizeof-expression reads `sizeof *L->value` as a struct
     * pointer's size taken by mistake). */
    L->value = calloc(NKEYS, sizeof(struct fy_node *));
    L->keyn = calloc(NKEYS, sizeof(struct fy_node *));
    if (!L->value || !L->keyn) st = rr__no_memory(L);
  }
  if (!st) st = rr__parse_document(L);
  if (!st) st = rr__apply_overrides(L, overrides, noverrides);
  if (!st) st = rr__walk(L, L->root, "");
  if (!st) st = new_problem(L);
  if (!st) st = read_all(L);
  if (!st) link_model(L->p);
  if (!st) st = library_checks(L);
  if (!st) {
    *out = L->p;
    L->p = NULL;
  }
  loader_free(L);
  return st;
}

rr_Status rr_problem_parse(const char *text, size_t len, const char *name,
                           const char *const *overrides, int noverrides, rr_Problem **out,
                           rr_ProblemError *err) {
  Loader L;
  memset(&L, 0, sizeof L);
  L.path = name ? name : "(string)";
  L.err = err;
  if (err) memset(err, 0, sizeof *err);
  if (out) *out = NULL;
  if (!text || !out || noverrides < 0 || (noverrides > 0 && !overrides))
    return rr__report(&L, RR_ERR_INPUT, NOWHERE, "", "invalid arguments to rr_problem_parse");
  if (len > RR_READ_CAP)
    return rr__report(&L, RR_ERR_INPUT, NOWHERE, "", "larger than %zu MiB, the cap on an input file",
                      RR_READ_CAP >> 20);
  L.text = rr__dup_text(text, len);
  if (!L.text) return rr__no_memory(&L);
  L.len = len;
  return load(&L, overrides, noverrides, out);
}

rr_Status rr_problem_load(const char *path, const char *const *overrides, int noverrides,
                          rr_Problem **out, rr_ProblemError *err) {
  Loader L;
  memset(&L, 0, sizeof L);
  L.path = path ? path : "(null)";
  L.err = err;
  if (err) memset(err, 0, sizeof *err);
  if (out) *out = NULL;
  if (!path || !out || noverrides < 0 || (noverrides > 0 && !overrides))
    return rr__report(&L, RR_ERR_INPUT, NOWHERE, "", "invalid arguments to rr_problem_load");
  return load(&L, overrides, noverrides, out);
}

void rr_problem_free(rr_Problem *p) {
  if (!p) return;
  for (size_t i = 0; i < NKEYS; i++) {
    if (SCHEMA[i].kind == K_STRING) free(*(char **)rr__field(p, &SCHEMA[i]));
    if (rr__per_n(&SCHEMA[i])) free(*(double **)rr__field(p, &SCHEMA[i]));
    if (SCHEMA[i].kind == K_OPTIONS) free(((rr_SolverOptions *)rr__field(p, &SCHEMA[i]))->items);
  }
  free(p->source);
  free(p);
}

rr_Status rr_problem_gait(const rr_Problem *p, rr_Gait *out) {
  if (!p || !out) return RR_ERR_INPUT;
  *out = rr_gait_constant(&p->gait, p->phase0);
  return RR_OK;
}
