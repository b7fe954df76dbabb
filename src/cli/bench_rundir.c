/* bench_rundir.c: the bench's run directory written whole or not at all.
 *
 * A run is OUT/bench.csv, OUT/summary.md and OUT/runs/. It is built in a
 * temporary directory inside OUT (OUT/.bench.PID.XXXXXX, so on the same file
 * system) and moved into place only once every run has ended and both
 * reports are written: OUT/runs is exchanged with the new runs/ in one
 * renameat2(RENAME_EXCHANGE) (two renames where the file system cannot),
 * then bench.csv and summary.md are renamed over the old ones, and the old
 * runs/ is removed with the temporary directory. An interrupted, killed or
 * failed bench leaves the earlier run as it was; other files in OUT (a
 * README.md) are never touched. What a kill -9 leaves (the temporary
 * directory; its workers die with the bench) is removed by the next bench
 * into OUT, once the pid in its name is gone. */
#define _GNU_SOURCE

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/bench.h"

#define TMP_PREFIX ".bench."

static int make_dir(const char *path) {
  char buf[4096];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *c = buf + 1; *c; c++) {
    if (*c != '/') continue;
    *c = '\0';
    if (mkdir(buf, 0755) != 0 && errno != EEXIST) return -1;
    *c = '/';
  }
  return mkdir(buf, 0755) != 0 && errno != EEXIST ? -1 : 0;
}

static int remove_one(const char *path, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb, (void)flag, (void)ftw;
  remove(path);
  return 0;
}

static void remove_tree(const char *path) {
  nftw(path, remove_one, 16, FTW_DEPTH | FTW_PHYS);
}

/* the temporary directories of benches that are gone (kill -9, power loss) */
static void sweep(const char *out) {
  DIR *d = opendir(out);
  if (!d) return;
  size_t k = strlen(TMP_PREFIX);
  for (struct dirent *e = readdir(d); e; e = readdir(d)) {
    if (strncmp(e->d_name, TMP_PREFIX, k) != 0) continue;
    char *end = NULL;
    long pid = strtol(e->d_name + k, &end, 10);
    if (pid <= 0 || !end || *end != '.' || strlen(end) != 7) continue; /* not ours */
    if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;         /* still running */
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", out, e->d_name);
    remove_tree(path);
  }
  closedir(d);
}

int rr_bench_rundir_begin(rr_Bench *b) {
  if (make_dir(b->out) != 0) {
    rr_cli_error("bench", "--out: cannot make %s: %s", b->out, strerror(errno));
    return -1;
  }
  sweep(b->out);
  char runs[4400];
  snprintf(b->work, sizeof b->work, "%s/" TMP_PREFIX "%ld.XXXXXX", b->out, (long)getpid());
  if (!mkdtemp(b->work)) {
    rr_cli_error("bench", "--out: cannot make a directory in %s: %s", b->out, strerror(errno));
    b->work[0] = '\0';
    return -1;
  }
  chmod(b->work, 0755);
  snprintf(runs, sizeof runs, "%s/runs", b->work);
  if (mkdir(runs, 0755) != 0) {
    rr_cli_error("bench", "--out: cannot make %s: %s", runs, strerror(errno));
    return -1;
  }
  return 0;
}

static int move(const char *from, const char *to, char *err, int errlen) {
  if (rename(from, to) == 0) return 0;
  snprintf(err, (size_t)errlen, "cannot move %s to %s: %s", from, to, strerror(errno));
  return -1;
}

int rr_bench_rundir_commit(rr_Bench *b, char *err, int errlen) {
  char nruns[4400], oruns[4400], from[4400], to[4400];
  snprintf(nruns, sizeof nruns, "%s/runs", b->work);
  snprintf(oruns, sizeof oruns, "%s/runs", b->out);
  if (renameat2(AT_FDCWD, nruns, AT_FDCWD, oruns, RENAME_EXCHANGE) != 0) {
    if (errno == ENOENT) { /* no earlier run */
      if (move(nruns, oruns, err, errlen) != 0) return -1;
    } else if (errno == EINVAL || errno == ENOSYS) { /* no exchange here: two renames */
      snprintf(from, sizeof from, "%s/runs.old", b->work);
      if (move(oruns, from, err, errlen) != 0 || move(nruns, oruns, err, errlen) != 0) return -1;
    } else {
      snprintf(err, (size_t)errlen, "cannot move %s to %s: %s", nruns, oruns, strerror(errno));
      return -1;
    }
  }
  static const char *const files[] = {"bench.csv", "summary.md"};
  for (int i = 0; i < 2; i++) {
    snprintf(from, sizeof from, "%s/%s", b->work, files[i]);
    snprintf(to, sizeof to, "%s/%s", b->out, files[i]);
    if (move(from, to, err, errlen) != 0) return -1;
  }
  rr_bench_rundir_discard(b); /* the old runs/ with it */
  return 0;
}

void rr_bench_rundir_discard(rr_Bench *b) {
  if (!b->work[0]) return;
  remove_tree(b->work);
  b->work[0] = '\0';
}
