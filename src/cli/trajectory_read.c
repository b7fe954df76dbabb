/* trajectory_read.c: trajectory CSVs (of `rootless simulate` and
 * `rootless plan --trajectory`) read back for plots and animations, or
 * collected in memory from observations; and the robot comment the CSV
 * carries, written and read here so the two never drift. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

static char *dup_str(const char *s, size_t n) {
  char *d = malloc(n + 1);
  if (!d) return NULL;
  memcpy(d, s, n);
  d[n] = '\0';
  return d;
}

void rr_trajectory_free(rr_Trajectory *tr) {
  if (tr->names)
    for (int i = 0; i < tr->ncols; i++) free(tr->names[i]);
  free(tr->names);
  free(tr->v);
  free(tr->source);
  free(tr->length);
  memset(tr, 0, sizeof *tr);
}

int rr_trajectory_col(const rr_Trajectory *tr, const char *name) {
  for (int i = 0; i < tr->ncols; i++)
    if (!strcmp(tr->names[i], name)) return i;
  return -1;
}

int rr_trajectory_require(const rr_Trajectory *tr, const char *const *names, char *err, int errlen) {
  for (int i = 0; names[i]; i++)
    if (rr_trajectory_col(tr, names[i]) < 0) {
      snprintf(err, (size_t)errlen, "%s: no column '%s' (is this a rootless trajectory CSV?)",
               tr->source, names[i]);
      return RR_EXIT_INPUT;
    }
  return 0;
}

/* grow the row storage to hold one more row */
static int reserve_row(rr_Trajectory *tr) {
  if (tr->nrows < tr->cap) return 0;
  long cap = tr->cap ? 2 * tr->cap : 256;
  double *v = realloc(tr->v, (size_t)cap * (size_t)tr->ncols * sizeof *v);
  if (!v) return -1;
  tr->v = v;
  tr->cap = cap;
  return 0;
}

/* split a header line into column names */
static int parse_header(rr_Trajectory *tr, char *line) {
  int n = 1;
  for (char *c = line; *c; c++) n += *c == ',';
  tr->names = calloc((size_t)n, sizeof *tr->names);
  if (!tr->names) return -1;
  char *s = line;
  for (int i = 0; i < n; i++) {
    char *e = strchr(s, ',');
    size_t len = e ? (size_t)(e - s) : strlen(s);
    while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\r')) len--;
    while (len > 0 && *s == ' ') s++, len--;
    if (!(tr->names[i] = dup_str(s, len))) return -1;
    tr->ncols = i + 1;
    s = e ? e + 1 : s + len;
  }
  return 0;
}

/* the number of joints: the longest run q1, q2, ... of columns */
static int count_joints(const rr_Trajectory *tr) {
  char name[32];
  int nj = 0;
  for (;;) {
    snprintf(name, sizeof name, "q%d", nj + 1);
    if (rr_trajectory_col(tr, name) < 0) return nj;
    nj++;
  }
}

/* the t, x, y, phi, q1..q{nj} columns every reader needs */
static int check_columns(rr_Trajectory *tr, char *err, int errlen) {
  static const char *const base[] = {"t", "x", "y", "phi", "q1", NULL};
  int code = rr_trajectory_require(tr, base, err, errlen);
  if (code) return code;
  for (int i = 0; i < tr->ncols; i++)
    for (int j = 0; j < i; j++)
      if (!strcmp(tr->names[i], tr->names[j])) {
        snprintf(err, (size_t)errlen, "%s:1: column '%s' appears twice", tr->source, tr->names[i]);
        return RR_EXIT_INPUT;
      }
  tr->nj = count_joints(tr);
  /* readers take the joint angles as one run of columns, as the writer puts them */
  int q1 = rr_trajectory_col(tr, "q1");
  for (int j = 2; j <= tr->nj; j++) {
    char name[32];
    snprintf(name, sizeof name, "q%d", j);
    if (rr_trajectory_col(tr, name) != q1 + j - 1) {
      snprintf(err, (size_t)errlen, "%s:1: columns q1..q%d are not adjacent", tr->source, tr->nj);
      return RR_EXIT_INPUT;
    }
  }
  return 0;
}

/* the RPR columns may be empty: undefined at the base point (README) */
static int undefinable(const char *name) {
  static const char *rpr[] = {"th1", "d2", "th3", "dth1", "dd2", "dth3", "ddth1", "ddd2", "ddth3"};
  for (size_t i = 0; i < sizeof rpr / sizeof rpr[0]; i++)
    if (strcmp(name, rpr[i]) == 0) return 1;
  return 0;
}

/* parse one data row into the next slot */
static int parse_row(rr_Trajectory *tr, char *line, long lineno, char *err, int errlen) {
  double *row = tr->v + (size_t)tr->nrows * (size_t)tr->ncols;
  char *s = line;
  int k = 0;
  for (;;) {
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    while (*end == ' ' || *end == '\r') end++;
    if (end == s && (*s == ',' || *s == '\0' || *s == '\r') && k < tr->ncols && undefinable(tr->names[k])) {
      /* an RPR coordinate left empty where the head sits on the base point */
      row[k] = NAN;
      k++;
      if (*end == '\0' || *end == '\r') break;
      s = end + 1;
      continue;
    }
    if (end == s || (*end != ',' && *end != '\0')) {
      char *e = strchr(s, ',');
      int len = e ? (int)(e - s) : (int)strlen(s);
      snprintf(err, (size_t)errlen, "%s:%ld: column %d ('%s'): '%.*s' is not a number", tr->source,
               lineno, k + 1, k < tr->ncols ? tr->names[k] : "?", len > 40 ? 40 : len, s);
      return RR_EXIT_INPUT;
    }
    if (k < tr->ncols) {
      if (!isfinite(v) || errno == ERANGE) {
        snprintf(err, (size_t)errlen, "%s:%ld: column '%s': non-finite value", tr->source, lineno,
                 tr->names[k]);
        return RR_EXIT_INPUT;
      }
      row[k] = v;
    }
    k++;
    if (*end == '\0') break;
    s = end + 1;
  }
  if (k != tr->ncols) {
    snprintf(err, (size_t)errlen, "%s:%ld: %d values, but the header has %d columns", tr->source,
             lineno, k, tr->ncols);
    return RR_EXIT_INPUT;
  }
  if (tr->nrows > 0 && !(row[0] > row[-tr->ncols])) {
    snprintf(err, (size_t)errlen, "%s:%ld: time %.15g does not increase (previous row %.15g)",
             tr->source, lineno, row[0], row[-tr->ncols]);
    return RR_EXIT_INPUT;
  }
  tr->nrows++;
  return 0;
}

void rr_csv_robot(FILE *f, const rr_Problem *p) {
  fprintf(f, "# robot.links: %d\n# robot.length: ", p->links);
  for (int i = 0; i < p->links; i++) {
    /* the shortest of %.15g and %.17g that reads back exactly */
    char buf[32];
    snprintf(buf, sizeof buf, "%.15g", p->length[i]);
    if (strtod(buf, NULL) != p->length[i]) snprintf(buf, sizeof buf, "%.17g", p->length[i]);
    fprintf(f, "%s%s", i ? "," : "", buf);
  }
  fprintf(f, "\n# nominal.type: %s\n", rr_nominal_name(p->model.nominal));
}

/* a robot comment of rr_csv_robot before the header row: its link lengths
 * and nominal type. 0, or RR_EXIT_INPUT for a robot line that is wrong (any
 * other comment is skipped) */
static int robot_comment(rr_Trajectory *tr, const char *line, long lineno, char *err, int errlen) {
  static const char len_key[] = "# robot.length: ", nom_key[] = "# nominal.type: ";
  if (!strncmp(line, nom_key, sizeof nom_key - 1)) {
    const char *v = line + sizeof nom_key - 1;
    if (strcmp(v, "RPR") != 0 && strcmp(v, "PPR") != 0) {
      snprintf(err, (size_t)errlen, "%s:%ld: nominal.type '%.20s': expected RPR or PPR", tr->source,
               lineno, v);
      return RR_EXIT_INPUT;
    }
    snprintf(tr->nominal, sizeof tr->nominal, "%s", v);
    return 0;
  }
  if (strncmp(line, len_key, sizeof len_key - 1) != 0 || tr->length) return 0;
  const char *v = line + sizeof len_key - 1;
  int n = 1;
  for (const char *c = v; *c; c++) n += *c == ',';
  if (n > 100000) {
    snprintf(err, (size_t)errlen, "%s:%ld: robot.length: more than 100000 links", tr->source, lineno);
    return RR_EXIT_INPUT;
  }
  if (!(tr->length = malloc((size_t)n * sizeof *tr->length))) return RR_EXIT_INTERNAL;
  for (int i = 0; i < n; i++) {
    char *end;
    errno = 0;
    tr->length[i] = strtod(v, &end);
    if (end == v || (*end != ',' && *end != '\0') || errno == ERANGE || !(tr->length[i] > 0) ||
        !isfinite(tr->length[i])) {
      snprintf(err, (size_t)errlen, "%s:%ld: robot.length: link %d is not a positive length",
               tr->source, lineno, i + 1);
      return RR_EXIT_INPUT;
    }
    v = end + (*end == ',');
  }
  tr->nlinks = n;
  return 0;
}

/* Reads are bounded (issue 12.6): `plot /dev/zero` must not grow without
 * end. A trajectory CSV of 10^6 rows of a 9-link robot is about 0.9 GB. */
#define MAX_BYTES (1LL << 30) /* 1 GiB */
#define MAX_LINE (1 << 20)    /* 1 MiB, some 1000 times a 100-link row */
enum { LINE_END = -1, LINE_LONG = -2, LINE_NUL = -3, LINE_BIG = -4, LINE_STOP = -5 };

/* the next line of f (its newline dropped) into line (MAX_LINE + 1 bytes):
 * its length, or LINE_END at the end of the file, LINE_LONG, LINE_NUL (a
 * binary file), LINE_BIG (past MAX_BYTES) or LINE_STOP (a signal) */
static long read_line(FILE *f, char *line, long long *total) {
  long n = 0;
  int c;
  while ((c = getc_unlocked(f)) != EOF && c != '\n') {
    if (c == '\0') return LINE_NUL;
    if (n == MAX_LINE) return LINE_LONG;
    if (++*total > MAX_BYTES) return LINE_BIG;
    if ((*total & 0xffff) == 0 && rr_cli_interrupted) return LINE_STOP;
    line[n++] = (char)c;
  }
  if (c == EOF && n == 0) return LINE_END;
  ++*total;
  line[n] = '\0';
  return n;
}

/* the message for a line read_line refused */
static int refused(const char *path, long lineno, long why, char *err, int errlen) {
  if (why == LINE_STOP) {
    snprintf(err, (size_t)errlen, "%s: interrupted while reading it", path);
    return RR_EXIT_INTERRUPTED;
  }
  if (why == LINE_NUL)
    snprintf(err, (size_t)errlen, "%s:%ld: a NUL byte: a binary file, not a trajectory CSV", path,
             lineno);
  else if (why == LINE_LONG)
    snprintf(err, (size_t)errlen, "%s:%ld: a line longer than %d MiB: not a trajectory CSV", path,
             lineno, MAX_LINE >> 20);
  else
    snprintf(err, (size_t)errlen, "%s:%ld: the file is larger than the %lld MiB a trajectory CSV may be",
             path, lineno, MAX_BYTES >> 20);
  return RR_EXIT_INPUT;
}

int rr_trajectory_read(const char *path, rr_Trajectory *tr, char *err, int errlen) {
  memset(tr, 0, sizeof *tr);
  if (!(tr->source = dup_str(path, strlen(path)))) return RR_EXIT_INTERNAL;
  /* a signal before a FIFO's open would not interrupt it: look first (a
   * second signal ends the process in the window left) */
  if (rr_cli_interrupted) {
    snprintf(err, (size_t)errlen, "%s: interrupted before reading it", path);
    rr_trajectory_free(tr);
    return RR_EXIT_INTERRUPTED;
  }
  FILE *f = fopen(path, "r");
  if (!f) {
    /* a FIFO nobody writes blocks the open: a signal then is an interrupt */
    int stopped = errno == EINTR && rr_cli_interrupted;
    snprintf(err, (size_t)errlen, "cannot read '%s': %s", path, strerror(errno));
    rr_trajectory_free(tr);
    return stopped ? RR_EXIT_INTERRUPTED : RR_EXIT_INPUT;
  }
  char *line = malloc(MAX_LINE + 1);
  long len;
  long lineno = 0;
  long long total = 0;
  int code = line ? 0 : RR_EXIT_INTERNAL;
  while (!code && (len = read_line(f, line, &total)) != LINE_END) {
    lineno++;
    if (len < 0) {
      code = refused(path, lineno, len, err, errlen);
      break;
    }
    while (len > 0 && line[len - 1] == '\r') line[--len] = '\0';
    if (len == 0) continue;
    if (line[0] == '#') { /* comments; before the header, the robot's */
      if (!tr->names) code = robot_comment(tr, line, lineno, err, errlen);
      continue;
    }
    if (!tr->names) {
      if (parse_header(tr, line) != 0) code = RR_EXIT_INTERNAL;
      else code = check_columns(tr, err, errlen);
    } else if (reserve_row(tr) != 0) {
      code = RR_EXIT_INTERNAL;
    } else {
      code = parse_row(tr, line, lineno, err, errlen);
    }
  }
  if (!code && ferror(f)) {
    snprintf(err, (size_t)errlen, "reading '%s' failed: %s", path, strerror(errno));
    code = RR_EXIT_INPUT;
  }
  free(line);
  fclose(f);
  if (!code && !tr->names) {
    snprintf(err, (size_t)errlen, "%s: empty file (no header row)", path);
    code = RR_EXIT_INPUT;
  } else if (!code && tr->nrows == 0) {
    snprintf(err, (size_t)errlen, "%s: a header but no rows", path);
    code = RR_EXIT_INPUT;
  }
  if (!code && tr->nlinks && tr->nlinks != tr->nj + 1) {
    snprintf(err, (size_t)errlen, "%s: its robot.length comment has %d links, its columns %d joints",
             path, tr->nlinks, tr->nj);
    code = RR_EXIT_INPUT;
  }
  if (code == RR_EXIT_INTERNAL) snprintf(err, (size_t)errlen, "out of memory reading '%s'", path);
  if (code) rr_trajectory_free(tr);
  return code;
}

int rr_trajectory_init(rr_Trajectory *tr, const char *label, int nj) {
  memset(tr, 0, sizeof *tr);
  /* the column names come from the writer itself, so the two never drift */
  char *buf = NULL;
  size_t size = 0;
  FILE *m = open_memstream(&buf, &size);
  if (!m) return RR_EXIT_INTERNAL;
  rr_csv_header(m, nj);
  if (fclose(m) != 0) {
    free(buf);
    return RR_EXIT_INTERNAL;
  }
  if (size > 0 && buf[size - 1] == '\n') buf[size - 1] = '\0';
  int bad = !(tr->source = dup_str(label, strlen(label))) || parse_header(tr, buf) != 0;
  free(buf);
  if (bad) {
    rr_trajectory_free(tr);
    return RR_EXIT_INTERNAL;
  }
  tr->nj = nj;
  return 0;
}

int rr_trajectory_append(rr_Trajectory *tr, const rr_Observation *o) {
  if (reserve_row(tr) != 0) return RR_EXIT_INTERNAL;
  /* format the row exactly as the CSV writer does and read it back */
  char *buf = NULL;
  size_t size = 0;
  if (rr_csv_check(o, tr->nj, NULL, 0)) return RR_EXIT_NUMERIC;
  FILE *m = open_memstream(&buf, &size);
  if (!m) return RR_EXIT_INTERNAL;
  rr_csv_row(m, o, tr->nj, NULL, 0);
  if (fclose(m) != 0) {
    free(buf);
    return RR_EXIT_INTERNAL;
  }
  if (size > 0 && buf[size - 1] == '\n') buf[size - 1] = '\0';
  char err[256];
  int code = parse_row(tr, buf, tr->nrows + 2, err, sizeof err);
  free(buf);
  return code;
}
