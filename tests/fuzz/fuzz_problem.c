/* fuzz_problem.c: libFuzzer target for the problem-file loader with --set
 * overrides (src/problem_yaml.c).
 *
 * The input is the file's text up to the first NUL byte, then the overrides,
 * one per NUL-separated piece ("robot.links=5"). The text is written to a
 * temporary file (rr_problem_load reads a path) and loaded with the overrides.
 * Whatever the input, the loader must return a status with a message and
 * never crash, leak or read out of bounds (the sanitizers check that). When
 * it succeeds, the documented round trip must hold: the problem written by
 * rr_problem_write_yaml loads again, to a problem that writes the same text.
 * A broken round trip aborts, which libFuzzer reports as a crash. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rootless/problem.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAX_OVERRIDES = 16 };

/* one temporary file per process, rewritten for every input */
static char tmp_path[64];

static const char *temp_file(void) {
  if (!tmp_path[0]) {
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(tmp_path, sizeof tmp_path, "%s/rr_fuzz_problem_XXXXXX", dir);
    int fd = mkstemp(tmp_path);
    if (fd < 0) abort();
    close(fd);
  }
  return tmp_path;
}

static void write_file(const char *path, const void *text, size_t len) {
  FILE *f = fopen(path, "wb");
  if (!f || fwrite(text, 1, len, f) != len || fclose(f) != 0) abort();
}

/* the problem as rr_problem_write_yaml writes it (malloc'd) */
static char *as_yaml(const rr_Problem *p, size_t *len) {
  char *buf = NULL;
  size_t n = 0;
  FILE *f = open_memstream(&buf, &n);
  if (!f) abort();
  if (rr_problem_write_yaml(p, f) != RR_OK) abort();
  if (fclose(f) != 0) abort();
  *len = n;
  return buf;
}

static void round_trip(const rr_Problem *p, const char *path) {
  size_t n1 = 0, n2 = 0;
  char *y1 = as_yaml(p, &n1);
  write_file(path, y1, n1);
  rr_Problem *q = NULL;
  rr_ProblemError err;
  if (rr_problem_load(path, NULL, 0, &q, &err) != RR_OK) {
    fprintf(stderr, "fuzz_problem: the written problem does not load: %s\n--\n%s--\n",
            err.message, y1);
    abort();
  }
  char *y2 = as_yaml(q, &n2);
  if (n1 != n2 || memcmp(y1, y2, n1) != 0) {
    fprintf(stderr, "fuzz_problem: the round trip changed the problem\n--\n%s--\n%s--\n", y1, y2);
    abort();
  }
  char *json = rr_problem_to_json(q);
  if (!json) abort();
  free(json);
  free(y1);
  free(y2);
  rr_problem_free(q);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *text = (const char *)data;
  size_t len = strnlen(text, size);
  /* the overrides: NUL-terminated copies of the pieces after the text */
  char *rest = NULL;
  const char *sets[MAX_OVERRIDES];
  int nsets = 0;
  if (len < size) {
    size_t rlen = size - len - 1;
    rest = malloc(rlen + 1);
    if (!rest) abort();
    memcpy(rest, text + len + 1, rlen);
    rest[rlen] = '\0';
    for (size_t at = 0; at <= rlen && nsets < MAX_OVERRIDES;) {
      sets[nsets++] = rest + at;
      at += strlen(rest + at) + 1;
    }
  }
  const char *path = temp_file();
  write_file(path, text, len);
  rr_Problem *p = NULL;
  rr_ProblemError err;
  rr_Status st = rr_problem_load(path, sets, nsets, &p, &err);
  if (st != RR_OK) {
    /* a failure says what is wrong, and yields nothing */
    if (p || !err.message[0]) abort();
  } else {
    if (!p) abort();
    round_trip(p, path);
    rr_problem_free(p);
  }
  free(rest);
  return 0;
}
