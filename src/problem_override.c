/* problem_override.c: `--set KEY=VALUE` overrides, applied to the parsed
 * document before it is checked.
 *
 * Each override's key is checked against the schema first (unknown names
 * get the same suggestions as in a file), its value parsed as YAML flow
 * text by libfyaml, and the node put at its dotted place, sections made on
 * the way. Every node an override makes carries its Origin as node meta, so
 * a message about it names "--set KEY=VALUE" instead of a file position. */
#include <stdlib.h>
#include <string.h>

#include "problem_impl.h"

/* Every component of an override's key must be in the schema, and all but the
 * last must be sections. */
static rr_Status check_override_key(Loader *L, Where w, const char *key) {
  char section[PATH_LEN] = "", path[PATH_LEN], name[PATH_LEN], msg[300];
  for (const char *c = key;;) {
    const char *dot = strchr(c, '.');
    size_t n = dot ? (size_t)(dot - c) : strlen(c);
    if (n == 0) return rr__report(L, RR_ERR_INPUT, w, key, "empty name in the key");
    snprintf(name, sizeof name, "%.*s", (int)n, c);
    int i = rr__join_path(path, sizeof path, section, name) ? rr__find_key(path) : -1;
    if (i < 0) {
      rr__unknown_key_text(section, name, msg, sizeof msg);
      return rr__report(L, RR_ERR_INPUT, w, path, "%s", msg);
    }
    if (!dot) return RR_OK;
    if (SCHEMA[i].kind == K_OPTIONS && !strchr(dot + 1, '.') && dot[1])
      return RR_OK; /* a solver option: the solver judges its name */
    if (SCHEMA[i].kind != K_SECTION)
      return rr__report(L, RR_ERR_INPUT, w, key, "%s takes a value, not keys", path);
    snprintf(section, sizeof section, "%s", path);
    c = dot + 1;
  }
}

/* Mark n and everything in it as coming from override o. Keys of a mapping
 * have no parent to find the mark through, and a node of an override has no
 * place in the file (asking libfyaml for one crashes it: found by
 * fuzz_problem), so every node carries it. 0 if a mark could not be set. */
static int mark_tree(struct fy_node *n, Origin *o) {
  if (!n) return 1;
  if (fy_node_set_meta(n, o) != 0) return 0;
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    struct fy_node_pair *pr;
    while ((pr = fy_node_mapping_iterate(n, &it)))
      if (!mark_tree(fy_node_pair_key(pr), o) || !mark_tree(fy_node_pair_value(pr), o)) return 0;
  } else if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    while ((item = fy_node_sequence_iterate(n, &it)))
      if (!mark_tree(item, o)) return 0;
  }
  return 1;
}

/* n marked as coming from override o (NULL if n is NULL or cannot be marked) */
static struct fy_node *marked(struct fy_node *n, Origin *o) {
  if (n && !mark_tree(n, o)) {
    fy_node_free(n);
    n = NULL;
  }
  return n;
}

/* Append name: value to map; value is freed on failure. */
static rr_Status put_pair(Loader *L, Origin *o, struct fy_node *map, const char *name, size_t len,
                          struct fy_node *value) {
  struct fy_node *k = marked(fy_node_create_scalar_copy(L->doc, name, len), o);
  if (k && fy_node_mapping_append(map, k, value) == 0) return RR_OK;
  if (k) fy_node_free(k);
  fy_node_free(value);
  return rr__no_memory(L);
}

/* Set the value of an existing pair; value is freed on failure. */
static rr_Status set_pair(Loader *L, struct fy_node_pair *pr, struct fy_node *value) {
  if (fy_node_pair_set_value(pr, value) == 0) return RR_OK;
  fy_node_free(value);
  return rr__no_memory(L);
}

/* *map becomes the mapping of section key[start..end) inside it, made if absent. */
static rr_Status enter_section(Loader *L, Origin *o, struct fy_node **map, const char *key,
                               size_t start, size_t end) {
  char got[96], path[PATH_LEN];
  struct fy_node_pair *pr = fy_node_mapping_lookup_pair_by_string(*map, key + start, end - start);
  struct fy_node *v = pr ? fy_node_pair_value(pr) : NULL;
  if (pr && !rr__is_null(v)) {
    snprintf(path, sizeof path, "%.*s", (int)end, key);
    if (!fy_node_is_mapping(v))
      return rr__fail_at(L, v, fy_node_pair_key(pr), path, "expected a mapping, got %s",
                     rr__describe(v, got, sizeof got));
    *map = v;
    return RR_OK;
  }
  struct fy_node *sub = marked(fy_node_create_mapping(L->doc), o);
  if (!sub) return rr__no_memory(L);
  rr_Status st = pr ? set_pair(L, pr, sub) : put_pair(L, o, *map, key + start, end - start, sub);
  if (!st) *map = sub;
  return st;
}

/* Put value at the dotted key, making the sections on the way; value is
 * freed on failure. */
static rr_Status place(Loader *L, Origin *o, const char *key, struct fy_node *value) {
  struct fy_node *map = L->root;
  size_t start = 0;
  for (const char *dot; (dot = strchr(key + start, '.')); start = (size_t)(dot - key) + 1) {
    rr_Status st = enter_section(L, o, &map, key, start, (size_t)(dot - key));
    if (st) {
      fy_node_free(value);
      return st;
    }
  }
  const char *name = key + start;
  struct fy_node_pair *pr = fy_node_mapping_lookup_pair_by_string(map, name, strlen(name));
  return pr ? set_pair(L, pr, value) : put_pair(L, o, map, name, strlen(name), value);
}

static rr_Status apply_override(Loader *L, Origin *o) {
  Where w = {o, 0, 0};
  char key[PATH_LEN];
  const char *eq = strchr(o->text, '=');
  if (!eq) return rr__report(L, RR_ERR_INPUT, w, "", "expected KEY=VALUE");
  size_t klen = (size_t)(eq - o->text);
  if (klen == 0) return rr__report(L, RR_ERR_INPUT, w, "", "empty key, expected KEY=VALUE");
  if (klen >= sizeof key) return rr__report(L, RR_ERR_INPUT, w, "", "key too long");
  snprintf(key, sizeof key, "%.*s", (int)klen, o->text);
  rr_Status st = check_override_key(L, w, key);
  if (st) return st;
  const char *val = eq + 1;
  if (!*val) return rr__report(L, RR_ERR_INPUT, w, key, "empty value (write '' for an empty string)");
  char bad[96];
  int line, col;
  if (rr__check_text(val, strlen(val), &line, &col, bad, sizeof bad))
    return rr__report(L, RR_ERR_INPUT, w, key, "value is not valid YAML: %s", bad);
  /* The value's syntax is judged here, from its events, before libfyaml
   * builds a node of it: libfyaml 0.7.12's fy_node_build_from_string loses
   * the whole node it built when an error follows a complete one (a
   * directive or a stray ']' after the value: "a: b\n%YAML 1.2"; found by
   * fuzz_problem) */
  long nodes =
      rr__count_nodes(val, strlen(val), RR_MAX_NODES - L->nodes, &line, &col, bad, sizeof bad);
  if (nodes < 0) return rr__no_memory(L);
  if (nodes > RR_MAX_NODES - L->nodes)
    return rr__report(L, RR_ERR_INPUT, w, key,
                      "more than %d keys and values in the file and its overrides", RR_MAX_NODES);
  if (bad[0]) return rr__report(L, RR_ERR_INPUT, w, key, "value is not valid YAML: %s", bad);
  L->nodes += nodes;
  int before = rr__diag_count(L->diag);
  struct fy_node *n = fy_node_build_from_string(L->doc, val, strlen(val));
  if (!n) {
    struct fy_diag_error *e = rr__diag_error(L->diag, before);
    return rr__report(L, RR_ERR_INPUT, w, key, "value is not valid YAML: %s",
                  e && e->msg ? e->msg : "cannot parse it");
  }
  n = marked(n, o);
  return n ? place(L, o, key, n) : rr__no_memory(L);
}

rr_Status rr__apply_overrides(Loader *L, const char *const *ov, int n) {
  if (n == 0) return RR_OK;
  L->origin = calloc((size_t)n, sizeof *L->origin);
  if (!L->origin) return rr__no_memory(L);
  for (int i = 0; i < n; i++) {
    L->origin[i].text = ov[i] ? ov[i] : "";
    rr_Status st = apply_override(L, &L->origin[i]);
    if (st) return st;
  }
  return RR_OK;
}
