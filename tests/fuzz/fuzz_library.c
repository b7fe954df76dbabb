/* fuzz_library.c: libFuzzer target for the gait-library reader
 * (rr_library_validate and rr_library_open in src/library_db.c), which
 * `rootless library query/info/export` and `plan --library` feed with any
 * file a user names.
 *
 * The input is the database file's bytes, written to a temporary file (and
 * its WAL and shared-memory files removed). Whatever they are, the reader
 * must answer with a status and a message and never crash or leak. A file
 * that validates must also open, and an opened library must answer every
 * read: counts, entries, nearest-neighbour queries, the CSV export and its
 * stored spec. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rootless/library.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char db_path[64], side[80];

static const char *temp_db(const uint8_t *data, size_t size) {
  if (!db_path[0]) {
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(db_path, sizeof db_path, "%s/rr_fuzz_library_XXXXXX", dir);
    int fd = mkstemp(db_path);
    if (fd < 0) abort();
    close(fd);
  }
  static const char *const ext[] = {"-wal", "-shm", "-journal"};
  for (int i = 0; i < 3; i++) {
    snprintf(side, sizeof side, "%s%s", db_path, ext[i]);
    unlink(side);
  }
  FILE *f = fopen(db_path, "wb");
  if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f) != 0) abort();
  return db_path;
}

/* every read an opened library offers */
static void read_everything(rr_Library *lib) {
  const rr_Problem *spec = rr_library_spec(lib);
  if (!spec) abort();
  long n = 0, by[4];
  (void)rr_library_count(lib, &n, by);
  long size = rr_library_size(spec);
  if (size > 0 && size <= 1000000) {
    unsigned char *done = calloc((size_t)size, 1);
    if (!done) abort();
    (void)rr_library_done(lib, done);
    free(done);
  }
  rr_LibraryEntry *e = malloc(sizeof *e);
  rr_LibraryHit *hits = malloc(4 * sizeof *hits);
  if (!e || !hits) abort();
  for (long idx = 0; idx < 8 && idx < size; idx++) (void)rr_library_get(lib, idx, e);
  int nh = 0;
  const double pose[3] = {0.2, 0.0, NAN}, motion[3] = {0.01, 0.0, 0.0};
  if (rr_library_kind(lib) == RR_LIBRARY_TARGETS) {
    (void)rr_library_nearest_target(lib, pose, 0, 0, 4, hits, &nh);
    (void)rr_library_nearest_target(lib, pose, 0.1, 1, 4, hits, &nh);
  } else {
    (void)rr_library_nearest_motion(lib, motion, 0, 4, hits, &nh);
  }
  if (nh < 0 || nh > 4) abort();
  free(e);
  free(hits);
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) abort();
  (void)rr_library_export_csv(lib, f);
  (void)rr_library_write_spec(lib, f);
  fclose(f);
  free(buf);
  free(rr_library_meta(lib, "kind"));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = temp_db(data, size);
  char err[512] = "";
  rr_Status valid = rr_library_validate(path, err, sizeof err);
  if (valid != RR_OK && !err[0]) abort(); /* a refusal says why */
  rr_Library *lib = NULL;
  err[0] = '\0';
  rr_Status st = rr_library_open(path, &lib, err, sizeof err);
  if (valid == RR_OK && st != RR_OK) {
    fprintf(stderr, "fuzz_library: a library that validates does not open: %s\n", err);
    abort();
  }
  if (st != RR_OK) {
    if (lib || !err[0]) abort();
    return 0;
  }
  read_everything(lib);
  rr_library_close(lib);
  return 0;
}
