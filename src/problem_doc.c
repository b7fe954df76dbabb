/* problem_doc.c: a problem file's YAML document (libfyaml) and the messages
 * that point into it.
 *
 * The text is checked (printable UTF-8), counted (the node limit, by
 * libfyaml's event stream, before any node is built), parsed with libfyaml
 * (its diagnostics collected, never printed), checked for duplicate keys
 * (sorted per mapping: n log n) and shadowed anchors, its alias expansion
 * bounded, and its aliases resolved. rr__walk then matches every key
 * against the schema.
 *
 * Every message points at the offending node ("FILE:LINE:COL: key: ..."), or
 * at the override it came from ("--set KEY=VALUE: key: ..."): override nodes
 * carry their Origin as libfyaml node meta. A mapping that holds an
 * override's node anywhere below it is not placed by libfyaml (its report on
 * such a mapping dereferences the override's missing input): it is placed at
 * that override. */
#include <stdlib.h>
#include <string.h>

#include "problem_impl.h"

const Where rr__nowhere = {NULL, 0, 0};
#define NOWHERE rr__nowhere

void rr__where_text(const Loader *L, Where w, char *buf, size_t size) {
  if (w.origin)
    snprintf(buf, size, "--set %s", w.origin->text ? w.origin->text : "");
  else if (w.line > 0)
    snprintf(buf, size, "%s:%d:%d", L->path, w.line, w.column);
  else
    snprintf(buf, size, "%s", L->path);
}

static rr_Status vreport(Loader *L, rr_Status st, Where w, const char *key, const char *fmt,
                         va_list ap) {
  if (!L->err) return st;
  char msg[400], at[160];
  if (!key) key = "";
  vsnprintf(msg, sizeof msg, fmt, ap);
  rr__where_text(L, w, at, sizeof at);
  /* a message too long for the buffer is cut, not an error */
  if (snprintf(L->err->message, sizeof L->err->message, "%s: %s%s%s", at, key, *key ? ": " : "",
               msg) < 0)
    L->err->message[0] = '\0';
  if (snprintf(L->err->key, sizeof L->err->key, "%s", key) < 0) L->err->key[0] = '\0';
  L->err->line = w.origin ? 0 : w.line;
  L->err->column = w.origin ? 0 : w.column;
  return st;
}

rr_Status rr__report(Loader *L, rr_Status st, Where w, const char *key, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vreport(L, st, w, key, fmt, ap);
  va_end(ap);
  return st;
}

rr_Status rr__fail_at(Loader *L, struct fy_node *n, struct fy_node *fb, const char *key,
                      const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vreport(L, RR_ERR_INPUT, L->err ? rr__locate(n, fb) : NOWHERE, key, fmt, ap);
  va_end(ap);
  return RR_ERR_INPUT;
}

rr_Status rr__no_memory(Loader *L) {
  return rr__report(L, RR_ERR_MEMORY, NOWHERE, "", "out of memory");
}

static void diag_sink(struct fy_diag *diag, void *user, const char *buf, size_t len) {
  (void)diag;
  (void)user;
  (void)buf;
  (void)len;
}

struct fy_diag *rr__quiet_diag(void) {
  struct fy_diag_cfg cfg;
  fy_diag_cfg_default(&cfg);
  cfg.fp = NULL;
  cfg.output_fn = diag_sink;
  cfg.user = NULL;
  cfg.colorize = false;
  struct fy_diag *d = fy_diag_create(&cfg);
  if (d) fy_diag_set_collect_errors(d, true);
  return d;
}

struct fy_diag_error *rr__diag_error(struct fy_diag *d, int index) {
  void *it = NULL;
  struct fy_diag_error *e;
  while ((e = fy_diag_errors_iterate(d, &it)))
    if (index-- == 0) return e;
  return NULL;
}

int rr__diag_count(struct fy_diag *d) {
  void *it = NULL;
  int n = 0;
  while (fy_diag_errors_iterate(d, &it)) n++;
  return n;
}

/* the override a node came from, if any: it or an ancestor carries the meta */
static const Origin *origin_of(struct fy_node *n) {
  for (; n; n = fy_node_get_parent(n)) {
    void *m = fy_node_get_meta(n);
    if (m) return m;
  }
  return NULL;
}

/* Does any node below n (n included) come from an override? A mapping of
 * the file that an override added to, or changed a value deep inside of,
 * spans two inputs: libfyaml's node report on it reads the override's input,
 * which has none, and crashes (issue 12: a NULL name in the cross-key check
 * on library.grid after --set library.grid.offset.count=...; earlier, a
 * null key first and a --set after it, found by fuzz_problem). */
static int override_below(struct fy_node *n, int depth) {
  if (!n || depth > 1000 || fy_node_get_meta(n)) return n != NULL;
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    struct fy_node_pair *pr;
    while ((pr = fy_node_mapping_iterate(n, &it)))
      if (override_below(fy_node_pair_key(pr), depth + 1) ||
          override_below(fy_node_pair_value(pr), depth + 1))
        return 1;
  } else if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    while ((item = fy_node_sequence_iterate(n, &it)))
      if (override_below(item, depth + 1)) return 1;
  }
  return 0;
}

/* The 1-based start of a node of the file. Scalars carry a token; for
 * collections the public API's only route to a position is a node report,
 * so one is made into a throw-away collecting diag, but never on a
 * collection an override reached (override_below): that one, and one the
 * report cannot place, is placed by its first child from the file. */

static int position(struct fy_node *n, int *line, int *column) {
  if (!n) return 0;
  if (fy_node_is_scalar(n)) {
    struct fy_token *t = fy_node_get_scalar_token(n);
    const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
    if (!m) return 0;
    /* a quoted scalar's token starts after its opening quote */
    int quoted = fy_node_get_style(n) == FYNS_SINGLE_QUOTED ||
                 fy_node_get_style(n) == FYNS_DOUBLE_QUOTED;
    *line = m->line + 1;
    *column = m->column + (quoted && m->column > 0 ? 0 : 1);
    return 1;
  }
  struct fy_diag *d = override_below(n, 0) ? NULL : rr__quiet_diag();
  struct fy_diag_error *e = NULL;
  if (d) {
    fy_diag_node_report(d, n, FYET_ERROR, "%s", "position");
    e = rr__diag_error(d, 0);
    if (e && e->line > 0) {
      *line = e->line;
      *column = e->column;
    }
  }
  int found = e && e->line > 0;
  if (d) fy_diag_destroy(d);
  if (found) return 1;
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    struct fy_node_pair *pr;
    while ((pr = fy_node_mapping_iterate(n, &it)))
      if (!fy_node_get_meta(fy_node_pair_key(pr))) return position(fy_node_pair_key(pr), line, column);
    return 0;
  }
  struct fy_node *item;
  while (fy_node_is_sequence(n) && (item = fy_node_sequence_iterate(n, &it)))
    if (!fy_node_get_meta(item)) return position(item, line, column);
  return 0;
}

/* an override n came from or holds; else n's place in the file */
static int place_of(struct fy_node *n, Where *w) {
  if (!n) return 0;
  w->origin = origin_of(n);
  return w->origin || position(n, &w->line, &w->column);
}

Where rr__locate(struct fy_node *n, struct fy_node *fb) {
  Where w = NOWHERE;
  if (place_of(n, &w)) return w;
  w = NOWHERE;
  if (place_of(fb, &w)) return w;
  return NOWHERE;
}

Where rr__locate_key(const Loader *L, size_t i) {
  if (L->keyn[i]) return rr__locate(L->value[i], L->keyn[i]);
  char parent[PATH_LEN];
  snprintf(parent, sizeof parent, "%s", SCHEMA[i].path);
  for (;;) {
    parent[rr__parent_len(parent)] = '\0';
    if (!*parent) return rr__locate(L->root, NULL);
    int j = rr__find_key(parent);
    if (j >= 0 && L->keyn[j]) return rr__locate(L->value[j], L->keyn[j]);
  }
}

static size_t utf8_char(const unsigned char *s, size_t avail, unsigned long *cp) {
  unsigned long v, min;
  size_t n;
  if (s[0] < 0x80) {
    *cp = s[0];
    return 1;
  }
  if (s[0] >= 0xC2 && s[0] <= 0xDF) n = 2, v = s[0] & 0x1Fu, min = 0x80;
  else if (s[0] >= 0xE0 && s[0] <= 0xEF) n = 3, v = s[0] & 0x0Fu, min = 0x800;
  else if (s[0] >= 0xF0 && s[0] <= 0xF4) n = 4, v = s[0] & 0x07u, min = 0x10000;
  else return 0;
  if (avail < n) return 0;
  for (size_t k = 1; k < n; k++) {
    if ((s[k] & 0xC0) != 0x80) return 0;
    v = v << 6 | (s[k] & 0x3Fu);
  }
  if (v < min || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF)) return 0;
  *cp = v;
  return n;
}

/* YAML 1.2's c-printable: tab, line breaks, and no other control characters */
static int printable(unsigned long c) {
  return c == 0x09 || c == 0x0A || c == 0x0D || (c >= 0x20 && c <= 0x7E) || c == 0x85 ||
         (c >= 0xA0 && c <= 0xD7FF) || (c >= 0xE000 && c <= 0xFFFD) || c >= 0x10000;
}

/* A YAML stream is printable Unicode in UTF-8. Checked before libfyaml sees
 * the text: it loops forever on some invalid UTF-8 (in a directive), and
 * skips other bytes to report an empty document. 0, or the 1-based place
 * of the first bad character in *line, *col and a reason in msg. */
int rr__check_text(const char *text, size_t len, int *line, int *col, char *msg, size_t size) {
  const unsigned char *s = (const unsigned char *)text;
  *line = *col = 1;
  for (size_t i = 0; i < len;) {
    unsigned long c = 0;
    size_t n = utf8_char(s + i, len - i, &c);
    if (n == 0) {
      snprintf(msg, size, "byte 0x%02x is not UTF-8 (not a text file?)", s[i]);
      return 1;
    }
    if (!printable(c)) {
      snprintf(msg, size, "control character U+%04lX is not allowed in YAML (not a text file?)", c);
      return 1;
    }
    if (c == '\n') *line += 1, *col = 1;
    else *col += 1;
    i += n;
  }
  return 0;
}

static rr_Status syntax_error(Loader *L, struct fy_diag_error *e) {
  Where w = {NULL, e->line, e->column};
  return rr__report(L, RR_ERR_INPUT, w, "", "YAML syntax error: %s", e->msg ? e->msg : "?");
}

/* One key of a mapping, for the duplicate check: its text and place. */
typedef struct KeyText {
  const char *text; /* not NUL-terminated; NULL: not a scalar (never a duplicate) */
  size_t len;
  int index;        /* the pair's place in the mapping */
} KeyText;

static int cmp_keytext(const void *pa, const void *pb) {
  const KeyText *a = pa, *b = pb;
  size_t n = a->len < b->len ? a->len : b->len;
  int c = memcmp(a->text, b->text, n);
  if (c) return c;
  if (a->len != b->len) return a->len < b->len ? -1 : 1;
  return (a->index > b->index) - (a->index < b->index);
}

static int same_text(const KeyText *a, const KeyText *b) {
  return a->len == b->len && memcmp(a->text, b->text, a->len) == 0;
}

/* Among map's named (scalar) keys, numbered in order: the first that repeats
 * an earlier one, and in *first the one it repeats; -1 when none does. By
 * sorting (n log n; the pairwise scan it replaces took 48 s on 10000 keys).
 * keys has room for every pair. */
static int first_duplicate(struct fy_node *map, KeyText *keys, int room, int *first) {
  void *it = NULL;
  struct fy_node_pair *pr;
  int m = 0;
  while (m < room && (pr = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(pr);
    size_t len = 0;
    const char *t = k && fy_node_is_scalar(k) && !rr__is_null(k) ? fy_node_get_scalar(k, &len) : NULL;
    if (t) {
      keys[m] = (KeyText){t, len, m};
      m++;
    }
  }
  qsort(keys, (size_t)m, sizeof *keys, cmp_keytext);
  int dup = -1;
  for (int i = 0, j; i < m; i = j) {
    for (j = i + 1; j < m && same_text(&keys[j], &keys[i]);) j++;
    /* keys[i .. j) are one name, in document order */
    if (j > i + 1 && (dup < 0 || keys[i + 1].index < dup)) {
      dup = keys[i + 1].index;
      *first = keys[i].index;
    }
  }
  return dup;
}

/* the pair of map whose key is the index-th named (scalar) key */
static struct fy_node_pair *named_pair(struct fy_node *map, int index) {
  void *it = NULL;
  struct fy_node_pair *pr;
  while ((pr = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(pr);
    if (k && fy_node_is_scalar(k) && !rr__is_null(k) && index-- == 0) return pr;
  }
  return NULL;
}

/* Duplicate keys anywhere under node n (at key path `path`), the first in
 * document order reported: values before the repeat are searched first. */
static rr_Status duplicates(Loader *L, struct fy_node *n, const char *path, int depth) {
  char name[PATH_LEN], sub[PATH_LEN];
  void *it = NULL;
  if (depth > 1000) return RR_OK; /* libfyaml's depth limit is far below */
  if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    for (int j = 0; (item = fy_node_sequence_iterate(n, &it)); j++) {
      snprintf(sub, sizeof sub, "%s[%d]", path, j);
      rr_Status st = duplicates(L, item, sub, depth + 1);
      if (st) return st;
    }
    return RR_OK;
  }
  if (!fy_node_is_mapping(n)) return RR_OK;
  int count = fy_node_mapping_item_count(n), first = -1, dup = -1;
  if (count > 1) {
    KeyText *keys = malloc((size_t)count * sizeof *keys);
    if (!keys) return rr__no_memory(L);
    dup = first_duplicate(n, keys, count, &first);
    free(keys);
  }
  struct fy_node_pair *dpr = dup >= 0 ? named_pair(n, dup) : NULL;
  struct fy_node_pair *pr;
  while ((pr = fy_node_mapping_iterate(n, &it))) {
    struct fy_node *kn = fy_node_pair_key(pr);
    int known = rr__scalar_text(kn, name, sizeof name);
    if (pr == dpr) {
      struct fy_node_pair *fpr = named_pair(n, first);
      if (!known || !rr__join_path(sub, sizeof sub, path, name))
        snprintf(sub, sizeof sub, "%s", known ? name : "?");
      return rr__fail_at(L, kn, n, sub, "duplicate key (first given at line %d)",
                         fpr ? rr__locate(fy_node_pair_key(fpr), NULL).line : 0);
    }
    if (!rr__join_path(sub, sizeof sub, path, known ? name : "?")) snprintf(sub, sizeof sub, "...");
    rr_Status st = duplicates(L, fy_node_pair_value(pr), sub, depth + 1);
    if (st) return st;
  }
  return RR_OK;
}

/* ---- alias expansion ---------------------------------------------------- */

/* Aliases are resolved into copies, so ten nested lists of ten aliases each
 * (a "billion laughs") would take all memory; the expanded size is counted
 * first, each anchored node once. A problem file has a few thousand nodes
 * (a 1000-link robot with every list written out: about 6000). */
enum { MAX_EXPANDED_NODES = RR_MAX_NODES, MAX_ANCHORS = 4096 };

typedef struct Anchored {
  struct fy_node *node;
  double size; /* nodes once expanded; -1 while being counted (a cycle) */
} Anchored;

typedef struct Expansion {
  Anchored memo[MAX_ANCHORS];
  int n;
  struct fy_document *doc;
} Expansion;

/* Two anchors of one name: YAML lets the later shadow the earlier for the
 * aliases after it, which the expansion bound below (it finds an alias's
 * node by name) would miscount, so that a document it passes could still
 * expand exponentially (found by fuzz_problem). A problem file has no use
 * for shadowed anchors: they are refused. */
static rr_Status duplicate_anchors(Loader *L) {
  void *it = NULL;
  struct fy_anchor *a;
  int count = 0;
  while ((a = fy_document_anchor_iterate(L->doc, &it))) {
    if (++count > MAX_ANCHORS)
      return rr__fail_at(L, fy_anchor_node(a), NULL, "", "more than %d anchors", MAX_ANCHORS);
    size_t la = 0;
    const char *ta = fy_anchor_get_text(a, &la);
    void *jt = NULL;
    struct fy_anchor *b;
    while (ta && (b = fy_document_anchor_iterate(L->doc, &jt)) && b != a) {
      size_t lb = 0;
      const char *tb = fy_anchor_get_text(b, &lb);
      if (tb && la == lb && memcmp(ta, tb, la) == 0) {
        Where first = rr__locate(fy_anchor_node(b), NULL);
        return rr__fail_at(L, fy_anchor_node(a), NULL, "",
                       "anchor &%.*s is defined twice (first at line %d): give each anchor "
                       "its own name",
                       (int)(la < 64 ? la : 64), ta, first.line);
      }
    }
  }
  return RR_OK;
}

static double expanded_size(Expansion *x, struct fy_node *n, int depth) {
  if (!n || depth > 1000) return 1; /* libfyaml reports what is wrong there */
  if (fy_node_is_alias(n)) {
    size_t len = 0;
    const char *name = fy_node_get_scalar(n, &len);
    struct fy_anchor *a = name ? fy_document_lookup_anchor(x->doc, name, len) : NULL;
    return a ? expanded_size(x, fy_anchor_node(a), depth + 1) : 1;
  }
  int m = -1;
  if (fy_node_get_anchor(n)) {
    for (int i = 0; i < x->n && m < 0; i++)
      if (x->memo[i].node == n) m = i;
    if (m >= 0) return x->memo[m].size < 0 ? 1 : x->memo[m].size; /* a cycle: reported later */
    if (x->n == MAX_ANCHORS) return MAX_EXPANDED_NODES + 1.0;
    m = x->n++;
    x->memo[m] = (Anchored){n, -1};
  }
  double size = 1;
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    struct fy_node_pair *pr;
    while ((pr = fy_node_mapping_iterate(n, &it)) && size <= MAX_EXPANDED_NODES)
      size += expanded_size(x, fy_node_pair_key(pr), depth + 1) +
              expanded_size(x, fy_node_pair_value(pr), depth + 1);
  } else if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    while ((item = fy_node_sequence_iterate(n, &it)) && size <= MAX_EXPANDED_NODES)
      size += expanded_size(x, item, depth + 1);
  }
  if (m >= 0) x->memo[m].size = size;
  return size;
}

/* Nodes in YAML text, counted from libfyaml's events before a node is
 * built, up to budget + 1: a 3-million-number list is refused at its
 * 100001st number in a few ms, not after a gigabyte of nodes (issue 12).
 * *at: the 1-based place of the node past the budget. -1: out of memory.
 * A syntax error ends the count; with bad (size > 0), its message is put
 * there (empty if the events end cleanly, or at the budget), else it is
 * left to the parse proper to report. */
long rr__count_nodes(const char *text, size_t len, long budget, int *line, int *column, char *bad,
                     size_t size) {
  struct fy_parse_cfg cfg;
  memset(&cfg, 0, sizeof cfg);
  cfg.flags = (enum fy_parse_cfg_flags)(FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS);
  cfg.diag = rr__quiet_diag();
  struct fy_parser *fyp = cfg.diag ? fy_parser_create(&cfg) : NULL;
  long nodes = -1;
  if (fyp && fy_parser_set_string(fyp, text, len) == 0) nodes = 0;
  if (bad && size) bad[0] = '\0';
  struct fy_event *ev;
  while (nodes >= 0 && nodes <= budget && (ev = fy_parser_parse(fyp))) {
    enum fy_event_type t = ev->type;
    nodes += t == FYET_SCALAR || t == FYET_ALIAS || t == FYET_MAPPING_START ||
             t == FYET_SEQUENCE_START;
    if (nodes > budget) {
      const struct fy_mark *m = fy_event_start_mark(ev);
      *line = m ? m->line + 1 : 1;
      *column = m ? m->column + 1 : 1;
    }
    fy_parser_event_free(fyp, ev);
  }
  if (nodes >= 0 && nodes <= budget && bad && size && fy_parser_get_stream_error(fyp)) {
    struct fy_diag_error *e = rr__diag_error(cfg.diag, 0);
    snprintf(bad, size, "%s", e && e->msg ? e->msg : "cannot parse it");
  }
  if (fyp) fy_parser_destroy(fyp);
  if (cfg.diag) fy_diag_destroy(cfg.diag);
  return nodes;
}

rr_Status rr__parse_document(Loader *L) {
  char got[96], bad[96];
  Where at = {NULL, 1, 1};
  if (rr__check_text(L->text, L->len, &at.line, &at.column, bad, sizeof bad))
    return rr__report(L, RR_ERR_INPUT, at, "", "%s", bad);
  L->nodes = rr__count_nodes(L->text, L->len, RR_MAX_NODES, &at.line, &at.column, NULL, 0);
  if (L->nodes < 0) return rr__no_memory(L);
  if (L->nodes > RR_MAX_NODES)
    return rr__report(L, RR_ERR_INPUT, at, "",
                      "more than %d keys and values: too large for a problem file (a 1000-link "
                      "robot with every list written out has about 6000)",
                      RR_MAX_NODES);
  struct fy_parse_cfg cfg;
  memset(&cfg, 0, sizeof cfg);
  /* duplicates are let through, and anchors resolved only later, so that
   * duplicates() can report them with their key path */
  cfg.flags = (enum fy_parse_cfg_flags)(FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS);
  cfg.diag = L->diag = rr__quiet_diag();
  if (L->diag) L->parser = fy_parser_create(&cfg);
  if (!L->parser || fy_parser_set_string(L->parser, L->text, L->len) != 0) return rr__no_memory(L);
  L->doc = fy_parse_load_document(L->parser);
  struct fy_diag_error *e = rr__diag_error(L->diag, 0);
  if (e) return syntax_error(L, e);
  L->root = L->doc ? fy_document_root(L->doc) : NULL;
  Where top = {NULL, 1, 1};
  if (!L->root)
    return rr__report(L, RR_ERR_INPUT, top, "",
                  "empty problem file (expected a mapping with robot:, gait:, initial:, simulation:)");
  struct fy_document *next = fy_parse_load_document(L->parser);
  if (next) {
    Where w = rr__locate(fy_document_root(next), NULL);
    fy_parse_document_destroy(L->parser, next);
    return rr__report(L, RR_ERR_INPUT, w.line ? w : top, "",
                  "a problem file holds one YAML document, found a second");
  }
  if ((e = rr__diag_error(L->diag, 0))) return syntax_error(L, e);
  if (!fy_node_is_mapping(L->root))
    return rr__fail_at(L, L->root, NULL, "",
                   "the document must be a mapping of sections (robot:, gait:, ...), got %s",
                   rr__describe(L->root, got, sizeof got));
  rr_Status st = duplicates(L, L->root, "", 0);
  if (!st) st = duplicate_anchors(L);
  if (st) return st;
  Expansion *x = calloc(1, sizeof *x);
  if (!x) return rr__no_memory(L);
  x->doc = L->doc;
  double size = expanded_size(x, L->root, 0);
  free(x);
  if (size > MAX_EXPANDED_NODES)
    return rr__report(L, RR_ERR_INPUT, top, "",
                  "aliases expand the document to more than %d nodes", MAX_EXPANDED_NODES);
  if (size > (double)L->nodes) L->nodes = (long)size; /* what the overrides add to */
  /* aliases and merge keys (<<) */
  if (fy_document_resolve(L->doc) != 0) {
    e = rr__diag_error(L->diag, 0);
    return e ? syntax_error(L, e) : rr__report(L, RR_ERR_INPUT, top, "", "cannot resolve aliases");
  }
  L->root = fy_document_root(L->doc);
  return RR_OK;
}

/* Check every key of a mapping against the schema and remember its nodes. */
rr_Status rr__walk(Loader *L, struct fy_node *map, const char *section) {
  void *it = NULL;
  struct fy_node_pair *pr;
  char name[PATH_LEN], path[PATH_LEN], msg[400], got[96];
  while ((pr = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *kn = fy_node_pair_key(pr), *v = fy_node_pair_value(pr);
    if (!rr__scalar_text(kn, name, sizeof name))
      return rr__fail_at(L, kn, map, section, "keys must be names, got %s",
                     rr__describe(kn, got, sizeof got));
    int i = rr__join_path(path, sizeof path, section, name) && !strchr(name, '.') ? rr__find_key(path) : -1;
    if (i < 0) {
      rr__unknown_key_text(section, name, msg, sizeof msg);
      return rr__fail_at(L, kn, map, path, "%s", msg);
    }
    L->value[i] = v;
    L->keyn[i] = kn;
    if (SCHEMA[i].kind != K_SECTION || rr__is_null(v)) continue; /* an empty section is fine */
    if (!fy_node_is_mapping(v))
      return rr__fail_at(L, v, kn, path, "expected a mapping, got %s", rr__describe(v, got, sizeof got));
    rr_Status st = rr__walk(L, v, path);
    if (st) return st;
  }
  return RR_OK;
}

