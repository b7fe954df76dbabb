/* problem_write.c: a resolved problem as YAML and JSON, and as a library
 * spec: its hashes and comparisons.
 *
 * One walk over the schema's rows (each_line) yields every written line as
 * (dotted key, value text): the writer indents it, the hashes feed it to
 * FNV-1a, the comparisons line it up against another problem's. So a key
 * added to the schema is written, and hashed and compared according to its
 * row's IN_* flags, with no second reader of the text. */
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "problem_impl.h"
#include "problem_spec.h"

/* ---- values as text ---------------------------------------------------------- */

/* a growing text buffer; failed: out of memory (then it holds nothing more) */
typedef struct Text {
  char *s;
  size_t n, cap;
  int failed;
} Text;

static void put(Text *t, const char *s, size_t n) {
  if (t->failed) return;
  if (t->n + n + 1 > t->cap) {
    size_t cap = t->cap ? t->cap : 64;
    while (cap < t->n + n + 1) cap *= 2;
    char *b = realloc(t->s, cap);
    if (!b) {
      t->failed = 1;
      return;
    }
    t->s = b;
    t->cap = cap;
  }
  memcpy(t->s + t->n, s, n);
  t->n += n;
  t->s[t->n] = '\0';
}

static void puts_text(Text *t, const char *s) { put(t, s, strlen(s)); }

/* %.17g with '.' for the decimal point whatever the locale */
static void format_double(char *buf, size_t size, double v) {
  snprintf(buf, size, "%.17g", v);
  const char *dp = localeconv()->decimal_point;
  if (dp && dp[0] && dp[0] != '.' && !dp[1])
    for (char *c = buf; *c; c++)
      if (*c == dp[0]) *c = '.';
}


static void put_real(Text *t, const Key *k, double v) {
  char buf[40];
  if (k->word && (v == k->word_value || (isnan(v) && isnan(k->word_value)))) {
    puts_text(t, k->word);
    return;
  }
  if (isnan(v))
    snprintf(buf, sizeof buf, ".nan");
  else if (isinf(v))
    snprintf(buf, sizeof buf, "%s.inf", v < 0 ? "-" : "");
  else
    format_double(buf, sizeof buf, v);
  puts_text(t, buf);
}

static void put_reals(Text *t, const Key *k, const double *v, int n) {
  if (!v) n = 0; /* a problem filled by hand */
  int same = (k->flags & BCAST) && n > 0;
  for (int j = 1; j < n && same; j++) same = v[j] == v[0];
  if (same) {
    put_real(t, k, v[0]);
    return;
  }
  puts_text(t, "[");
  for (int j = 0; j < n; j++) {
    if (j) puts_text(t, ", ");
    put_real(t, k, v[j]);
  }
  puts_text(t, "]");
}

/* a YAML double-quoted scalar */
static void put_string(Text *t, const char *s) {
  char esc[8];
  puts_text(t, "\"");
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      snprintf(esc, sizeof esc, "\\%c", c);
    else if (c == '\n')
      snprintf(esc, sizeof esc, "\\n");
    else if (c == '\t')
      snprintf(esc, sizeof esc, "\\t");
    else if (c < 0x20 || c == 0x7f)
      snprintf(esc, sizeof esc, "\\x%02x", c);
    else
      snprintf(esc, sizeof esc, "%c", c);
    puts_text(t, esc);
  }
  puts_text(t, "\"");
}

static void put_option(Text *t, const Key *k, const rr_SolverOption *o) {
  char buf[32];
  if (o->type == RR_OPT_INTEGER) {
    snprintf(buf, sizeof buf, "%ld", o->integer);
    puts_text(t, buf);
  } else if (o->type == RR_OPT_NUMBER)
    put_real(t, k, o->number);
  else
    put_string(t, o->string);
}

/* key k's value as written after "key: " */
static void put_value(Text *t, const rr_Problem *p, const Key *k) {
  const void *src = rr__cfield(p, k);
  char buf[32];
  int e = 0;
  switch (k->kind) {
    case K_SECTION: break;
    case K_INT:
      if (k->word && *(const int *)src == (int)k->word_value) puts_text(t, k->word); /* auto */
      else snprintf(buf, sizeof buf, "%d", *(const int *)src), puts_text(t, buf);
      break;
    case K_LONG: snprintf(buf, sizeof buf, "%ld", *(const long *)src), puts_text(t, buf); break;
    case K_REAL: put_real(t, k, *(const double *)src); break;
    case K_REALS:
      put_reals(t, k, rr__per_n(k) ? *(const double *const *)src : (const double *)src,
                rr__list_count(k, p));
      break;
    case K_ENUM:
      memcpy(&e, src, sizeof e);
      puts_text(t, rr__enum_name(k, e));
      break;
    case K_STRING: put_string(t, *(const char *const *)src); break;
    case K_BOOL: puts_text(t, *(const int *)src ? "true" : "false"); break;
    case K_OPTIONS: /* its entries are lines of their own */
      if (((const rr_SolverOptions *)src)->n == 0) puts_text(t, "{}");
      break;
  }
}

/* ---- the lines of a problem ---------------------------------------------------- */

/* One written line: its row (NULL for an entry of a mapping of solver
 * options), dotted key, last name, depth and value. */
typedef void (*LineFn)(void *ctx, const Key *k, const char *path, const char *name, int depth,
                       const char *value, size_t vlen);

/* Every line rr_problem_write_yaml writes, in order; with part set only
 * the rows whose flags have one of its bits. RR_ERR_MEMORY or RR_OK. */
static rr_Status each_line(const rr_Problem *p, unsigned part, LineFn fn, void *ctx) {
  Text v = {0};
  char path[PATH_LEN];
  for (size_t i = 0; i < NKEYS && !v.failed; i++) {
    const Key *k = &SCHEMA[i];
    if ((k->flags & LIB) && p->library.kind == RR_LIBRARY_NONE) continue;
    if (part && !(k->flags & part)) continue;
    v.n = 0;
    put(&v, "", 0);
    put_value(&v, p, k);
    if (v.failed) break;
    int d = rr__depth(k->path);
    fn(ctx, k, k->path, rr__last_name(k->path), d, v.s, v.n);
    const rr_SolverOptions *o = k->kind == K_OPTIONS ? rr__cfield(p, k) : NULL;
    for (int j = 0; o && j < o->n && !v.failed; j++) {
      v.n = 0;
      put(&v, "", 0);
      put_option(&v, k, &o->items[j]);
      snprintf(path, sizeof path, "%s.%s", k->path, o->items[j].name);
      if (!v.failed) fn(ctx, NULL, path, o->items[j].name, d + 1, v.s, v.n);
    }
  }
  free(v.s);
  return v.failed ? RR_ERR_MEMORY : RR_OK;
}

/* the IN_* flags of a part: a motion spec's entries, a targets spec's, or
 * (not a library spec) every key with a part */
static unsigned part_flags(const rr_Problem *p, rr__SpecPart part) {
  if (part == RR_SPEC_ROBOT) return IN_ROBOT;
  if (p->library.kind == RR_LIBRARY_MOTION) return IN_MOTION;
  if (p->library.kind == RR_LIBRARY_TARGETS) return IN_TARGETS;
  return IN_ROBOT | IN_MOTION | IN_TARGETS;
}

/* ---- YAML and JSON ----------------------------------------------------------------- */

static void write_line(void *ctx, const Key *k, const char *path, const char *name, int depth,
                       const char *value, size_t vlen) {
  FILE *f = ctx;
  (void)path;
  if (k && k->kind == K_SECTION && depth == 0) fputc('\n', f);
  fprintf(f, "%*s%s:", 2 * depth, "", name);
  if (!k || k->kind != K_SECTION) fputc(' ', f);
  fwrite(value, 1, vlen, f);
  fputc('\n', f);
}

rr_Status rr_problem_write_yaml(const rr_Problem *p, FILE *f) {
  if (!p || !f) return RR_ERR_INPUT;
  fputs("# rootless problem, resolved: every key with its value\n", f);
  rr_Status st = each_line(p, 0, write_line, f);
  if (st) return st;
  return ferror(f) ? RR_ERR_IO : RR_OK;
}

static void text_line(void *ctx, const Key *k, const char *path, const char *name, int depth,
                      const char *value, size_t vlen) {
  Text *t = ctx;
  char head[PATH_LEN + 8];
  (void)path;
  if (k && k->kind == K_SECTION && depth == 0) puts_text(t, "\n");
  snprintf(head, sizeof head, "%*s%s:%s", 2 * depth, "", name,
           !k || k->kind != K_SECTION ? " " : "");
  puts_text(t, head);
  put(t, value, vlen);
  puts_text(t, "\n");
}

char *rr__problem_yaml(const rr_Problem *p, size_t *len) {
  Text t = {0};
  puts_text(&t, "# rootless problem, resolved: every key with its value\n");
  if (each_line(p, 0, text_line, &t) != RR_OK || t.failed) {
    free(t.s);
    return NULL;
  }
  if (len) *len = t.n;
  return t.s;
}

/* The resolved problem as JSON (for plan results): our YAML, re-emitted by
 * libfyaml in JSON mode. */
char *rr_problem_to_json(const rr_Problem *p) {
  size_t len = 0;
  char *text = p ? rr__problem_yaml(p, &len) : NULL, *json = NULL;
  if (!text) return NULL;
  struct fy_parse_cfg cfg;
  memset(&cfg, 0, sizeof cfg);
  cfg.flags = FYPCF_QUIET;
  cfg.diag = rr__quiet_diag();
  struct fy_document *doc = fy_document_build_from_string(&cfg, text, len);
  if (doc) {
    json = fy_emit_document_to_string(doc, FYECF_MODE_JSON | FYECF_WIDTH_INF);
    fy_document_destroy(doc);
  }
  if (cfg.diag) fy_diag_destroy(cfg.diag);
  free(text);
  return json;
}

/* ---- hashes ------------------------------------------------------------------------- */

static void fnv(uint64_t *h, const char *s, size_t n) {
  for (size_t i = 0; i < n; i++) {
    *h ^= (unsigned char)s[i];
    *h *= 1099511628211ull;
  }
}

/* the old hash of the text, line by line: "path: value\n" */
static void hash_line(void *ctx, const Key *k, const char *path, const char *name, int depth,
                      const char *value, size_t vlen) {
  (void)k, (void)name, (void)depth;
  fnv(ctx, path, strlen(path));
  fnv(ctx, ": ", 2);
  fnv(ctx, value, vlen);
  fnv(ctx, "\n", 1);
}

rr_Status rr__problem_hash(const rr_Problem *p, rr__SpecPart part, char out[17]) {
  uint64_t h = 14695981039346656037ull;
  rr_Status st = each_line(p, part_flags(p, part), hash_line, &h);
  snprintf(out, 17, "%016llx", (unsigned long long)h);
  return st;
}

/* ---- comparisons -------------------------------------------------------------------- */

typedef struct Lines {
  Text path, value; /* NUL-separated */
  int n;
} Lines;

static void collect_line(void *ctx, const Key *k, const char *path, const char *name, int depth,
                         const char *value, size_t vlen) {
  Lines *l = ctx;
  (void)k, (void)name, (void)depth;
  put(&l->path, path, strlen(path) + 1);
  put(&l->value, value, vlen);
  put(&l->value, "", 1);
  l->n++;
}

static int collect(const rr_Problem *p, rr__SpecPart part, Lines *l) {
  memset(l, 0, sizeof *l);
  return each_line(p, part_flags(p, part), collect_line, l) == RR_OK && !l->path.failed &&
         !l->value.failed;
}

int rr__problem_diff(const rr_Problem *a, const rr_Problem *b, rr__SpecPart part,
                     const char *label_a, const char *label_b, char *why, size_t whylen) {
  if (part == RR_SPEC_ENTRIES && a->library.kind != b->library.kind) {
    snprintf(why, whylen, "library.kind: %s in %s, %s in %s", rr_library_kind_str(a->library.kind),
             label_a, rr_library_kind_str(b->library.kind), label_b);
    return 1;
  }
  Lines la, lb;
  int ok = collect(a, part, &la) & collect(b, part, &lb), differ = 0;
  const char *pa = la.path.s, *pb = lb.path.s, *va = la.value.s, *vb = lb.value.s;
  for (int i = 0; ok && !differ && (i < la.n || i < lb.n); i++) {
    if (i < la.n && i < lb.n && strcmp(pa, pb) == 0) {
      if (strcmp(va, vb) != 0) {
        snprintf(why, whylen, "%s: %.60s in %s, %.60s in %s", pa, va, label_a, vb, label_b);
        differ = 1;
      }
    } else {
      if (i < la.n && (i >= lb.n || strcmp(pa, pb) != 0))
        snprintf(why, whylen, "%s: in %s only", pa, label_a);
      else
        snprintf(why, whylen, "%s: in %s only", pb, label_b);
      differ = 1;
    }
    if (i < la.n) pa += strlen(pa) + 1, va += strlen(va) + 1;
    if (i < lb.n) pb += strlen(pb) + 1, vb += strlen(vb) + 1;
  }
  free(la.path.s), free(la.value.s), free(lb.path.s), free(lb.value.s);
  if (!ok) snprintf(why, whylen, "out of memory");
  return ok ? differ : -1;
}
