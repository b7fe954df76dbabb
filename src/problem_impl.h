/* problem_impl.h: what the problem-file loader's files share (internal).
 *
 *   problem_schema.c    the table of keys (type, range, default, checks, hash
 *                       parts) and look-ups in it
 *   problem_grid.c      a library spec's grid and its checks (rows' .check)
 *   problem_doc.c       the libfyaml document: parsing, limits, duplicate
 *                       keys, aliases, positions and messages, the key walk
 *   problem_override.c  --set KEY=VALUE applied to the document
 *   problem_read.c      typed readers, every key into rr_Problem, loading
 *   problem_write.c     the resolved problem as YAML, JSON, hash and diff
 *
 * The loader goes: bounded read -> problem_doc (parse, limits, duplicates,
 * aliases) -> problem_override -> problem_doc (walk) -> problem_read (keys,
 * checks) -> rr_Problem. Nothing here depends on the library's files. */
#ifndef ROOTLESS_PROBLEM_IMPL_H
#define ROOTLESS_PROBLEM_IMPL_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include <libfyaml.h>

#include "rootless/library.h"
#include "rootless/problem.h"

#if defined(__GNUC__)
#define RR_PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define RR_PRINTF_LIKE(f, a)
#endif

/* ---- the schema (problem_schema.c) ---------------------------------------- */

typedef enum Kind {
  K_SECTION, /* a mapping of further keys */
  K_INT,     /* int */
  K_LONG,    /* long */
  K_REAL,    /* double */
  K_REALS,   /* doubles: .count inline (double[count]) or owned (double *) per link/joint */
  K_ENUM,    /* an int-sized enum spelled as one of .names */
  K_STRING,  /* char *, owned, never NULL after loading */
  K_BOOL,    /* int, true | false */
  K_OPTIONS  /* rr_SolverOptions: a free-form mapping of scalars (solver options), owned */
} Kind;

/* Key.flags. REQ: required; BCAST: a scalar is broadcast to the list; LIB:
 * written only in a library spec (library.kind not none). The parts of a
 * spec the key's written line enters (rr__problem_hash, rr__problem_diff):
 * IN_ROBOT the physical robot, IN_MOTION what a motion library's entries
 * depend on, IN_TARGETS what a targets library's entries depend on. */
enum {
  REQ = 1u << 0,
  BCAST = 1u << 1,
  LIB = 1u << 2,
  IN_ROBOT = 1u << 3,
  IN_MOTION = 1u << 4,
  IN_TARGETS = 1u << 5
};
enum { ANGLE_ALL = 1, ANGLE_THIRD = 2 }; /* Key.angle: every entry, or [x, y, phi]'s phi */
enum { PER_LINK = -1, PER_JOINT = -2 }; /* Key.count of owned arrays: N, N-1 */
typedef enum Bound { B_NONE = 0, B_OPEN, B_CLOSED } Bound;

typedef struct Name {
  const char *name;
  int value;
} Name;

typedef struct Key { /* 8-byte fields first, then the 4-byte ones: no padding */
  const char *path;       /* dotted key */
  size_t off;             /* offsetof(rr_Problem, field) */
  double lo, hi;          /* range of every number (lo_kind, hi_kind) */
  const Name *names;      /* K_ENUM: the spellings, {NULL, 0} terminated */
  const char *word;       /* a word accepted in place of a number ... */
  double word_value;      /* ... and the value it stands for */
  double (*fill)(void);   /* owned lists: the entry value when the key is absent */
  int (*check)(const rr_Problem *p, char *msg, size_t len); /* nonzero: wrong */
  Kind kind;
  unsigned flags;         /* REQ, BCAST, LIB, IN_* */
  int count;              /* K_REALS: entries (> 0) or PER_LINK, PER_JOINT */
  Bound lo_kind, hi_kind; /* the bounds' kinds; B_NONE: unbounded */
  int angle;              /* ANGLE_ALL, ANGLE_THIRD: an angle (rad), warned about beyond
                             2 pi (rr_problem_warnings); 0: not an angle */
} Key;

extern const Key rr__schema[];
extern const size_t rr__nkeys;
#define SCHEMA rr__schema
#define NKEYS rr__nkeys
#define PATH_LEN 256 /* longest dotted key path, with an index */
#define TEXT_LEN 128 /* longest scalar read as a number or a name */

void rr__problem_defaults(rr_Problem *p);
/* the index of the row of a dotted path, or -1 */
int rr__find_key(const char *path);
/* length of the parent section's path ("robot" in "robot.links"; 0 at the top) */
size_t rr__parent_len(const char *path);
const char *rr__last_name(const char *path);
int rr__depth(const char *path);
/* an owned per-link / per-joint list? */
int rr__per_n(const Key *k);
void *rr__field(rr_Problem *p, const Key *k);
const void *rr__cfield(const rr_Problem *p, const Key *k);
/* entries of a list key for a robot of p->links links */
int rr__list_count(const Key *k, const rr_Problem *p);
/* out = section.name; 0 if it does not fit (then no key has that path) */
int rr__join_path(char *out, size_t len, const char *section, const char *name);
/* "unknown key 'lenght' (did you mean 'length'?)", or the keys allowed there */
void rr__unknown_key_text(const char *section, const char *name, char *msg, size_t len);
/* a library axis's from and to, an absent one standing for the problem's value */
void rr__axis_resolved(const rr_Problem *p, int a, double *from, double *to);
const char *rr__enum_name(const Key *k, int v);

/* ---- the loader and its diagnostics (problem_doc.c) ----------------------- */

typedef struct Origin {
  const char *text; /* an override, as given after --set */
} Origin;

typedef struct Loader {
  const char *path;             /* the file, for messages */
  rr_ProblemError *err;         /* may be NULL */
  char *text;                   /* (len + 1) the file's contents */
  size_t len;
  struct fy_diag *diag;         /* collects libfyaml's errors */
  struct fy_parser *parser;
  struct fy_document *doc;
  struct fy_node *root;
  struct fy_node **value;       /* (NKEYS) value node of each key in the document */
  struct fy_node **keyn;        /* (NKEYS) its key node; NULL: the key is absent */
  Origin *origin;               /* (noverrides); node meta points here */
  rr_Problem *p;
  long nodes;                   /* in the file and the overrides applied so far */
} Loader;

/* The most nodes (keys and values) of a problem file with its overrides: a
 * 1000-link robot with every list written out has about 6000. */
#define RR_MAX_NODES 100000

/* what a message is about: an override, or a place in the file (line 0: none) */
typedef struct Where {
  const Origin *origin;
  int line, column;
} Where;

extern const Where rr__nowhere;

/* Fill the error message (if asked for one) and return st. */
RR_PRINTF_LIKE(5, 6)
rr_Status rr__report(Loader *L, rr_Status st, Where w, const char *key, const char *fmt, ...);
/* An input error at node n (or, if n has no position, at fb). */
RR_PRINTF_LIKE(5, 6)
rr_Status rr__fail_at(Loader *L, struct fy_node *n, struct fy_node *fb, const char *key,
                      const char *fmt, ...);
rr_Status rr__no_memory(Loader *L);
/* "FILE:LINE:COL" or "--set KEY=VALUE" of w, into buf */
void rr__where_text(const Loader *L, Where w, char *buf, size_t size);
/* where node n is (fallback: where fb is, e.g. the key of an empty value) */
Where rr__locate(struct fy_node *n, struct fy_node *fb);
/* where key i is, or the nearest enclosing mapping that is there */
Where rr__locate_key(const Loader *L, size_t i);
/* a diagnostic object that collects errors and prints nothing */
struct fy_diag *rr__quiet_diag(void);
/* the index-th collected error (0: the first), or NULL; and their number */
struct fy_diag_error *rr__diag_error(struct fy_diag *d, int index);
int rr__diag_count(struct fy_diag *d);
/* A YAML stream is printable Unicode in UTF-8: 0, or 1 with the 1-based
 * place of the first bad character and a reason. */
int rr__check_text(const char *text, size_t len, int *line, int *col, char *msg, size_t size);
/* Nodes in YAML text (libfyaml's events, no node built), counted up to
 * budget + 1, with the place of the one past the budget; -1: no memory.
 * With bad (size > 0): the message of a syntax error in the text, or "". */
long rr__count_nodes(const char *text, size_t len, long budget, int *line, int *column, char *bad,
                     size_t size);
/* Parse L->text's one document (a mapping), within the node limit, without
 * duplicate keys, aliases resolved. */
rr_Status rr__parse_document(Loader *L);
/* Check every key under map against the schema and remember its nodes. */
rr_Status rr__walk(Loader *L, struct fy_node *map, const char *section);

/* ---- scalars (problem_read.c) --------------------------------------------- */

char *rr__dup_text(const char *s, size_t n);
int rr__is_plain(struct fy_node *n);
/* YAML 1.2 core schema null: no value, ~, null (untagged, or !!null) */
int rr__is_null(struct fy_node *n);
/* The text of a non-null scalar, NUL-terminated into buf; 0 if n is not one
 * or does not fit. */
int rr__scalar_text(struct fy_node *n, char *buf, size_t size);
/* "null", "a list", "a mapping", 2.5, 'abc', the string "5" */
const char *rr__describe(struct fy_node *n, char *buf, size_t size);

/* ---- overrides (problem_override.c) --------------------------------------- */

/* Apply n overrides "dotted.key=value" to L's document, in order. */
rr_Status rr__apply_overrides(Loader *L, const char *const *ov, int n);

/* ---- writing (problem_write.c) --------------------------------------------- */

/* The value of key k as rr_problem_write_yaml writes it after "key: " ("" for a
 * section, or for a mapping of solver options that is not empty). */
void rr__value_text(const rr_Problem *p, const Key *k, char *buf, size_t size);

#endif
