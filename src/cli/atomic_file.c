/* atomic_file.c: output files written under a temporary name and renamed
 * into place, so a reader never sees half a file and a failed or
 * interrupted run leaves nothing behind. Devices and pipes (/dev/stdout,
 * /dev/null) cannot be renamed over and are written in place. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"

int rr_atomic_open(rr_AtomicFile *af, const char *path, char *err, int errlen) {
  memset(af, 0, sizeof *af);
  size_t len = strlen(path);
  struct stat sb;
  if (len == 0) {
    snprintf(err, (size_t)errlen, "empty output path");
    return -1;
  }
  int exists = stat(path, &sb) == 0;
  if (exists && S_ISDIR(sb.st_mode)) {
    snprintf(err, (size_t)errlen, "cannot write '%s': it is a directory", path);
    return -1;
  }
  if (exists && !S_ISREG(sb.st_mode)) {
    /* a device or a pipe (/dev/stdout, /dev/null): written in place, since
     * renaming over it would replace the device node (as root) */
    af->path = malloc(len + 1);
    af->f = af->path ? fopen(path, "w") : NULL;
    if (!af->f) {
      snprintf(err, (size_t)errlen, "cannot write '%s': %s", path,
               af->path ? strerror(errno) : "out of memory");
      rr_atomic_abort(af);
      return -1;
    }
    memcpy(af->path, path, len + 1);
    return 0;
  }
  /* a symbolic link to a file: the file is replaced, the link stays */
  char *real = NULL;
  if (exists && lstat(path, &sb) == 0 && S_ISLNK(sb.st_mode) && (real = realpath(path, NULL))) {
    path = real;
    len = strlen(path);
  }
  af->path = malloc(len + 1);
  af->tmp = malloc(len + 16);
  if (!af->path || !af->tmp) {
    snprintf(err, (size_t)errlen, "out of memory");
    free(real);
    rr_atomic_abort(af);
    return -1;
  }
  memcpy(af->path, path, len + 1);
  snprintf(af->tmp, len + 16, "%s.tmp.XXXXXX", path);
  free(real);
  path = af->path;
  int fd = mkstemp(af->tmp);
  if (fd < 0) {
    snprintf(err, (size_t)errlen, "cannot write '%s': %s", path, strerror(errno));
    free(af->tmp);
    af->tmp = NULL;
    rr_atomic_abort(af);
    return -1;
  }
  /* mkstemp makes the file 0600; outputs are ordinary files */
  mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  af->f = fdopen(fd, "w");
  if (!af->f) {
    snprintf(err, (size_t)errlen, "cannot write '%s': %s", path, strerror(errno));
    close(fd);
    rr_atomic_abort(af);
    return -1;
  }
  return 0;
}

int rr_atomic_commit(rr_AtomicFile *af, char *err, int errlen) {
  if (!af->tmp) { /* written in place */
    errno = 0;
    int ok = af->f && fflush(af->f) == 0 && !ferror(af->f);
    int saved = errno ? errno : EIO;
    if (af->f && fclose(af->f) != 0 && ok) ok = 0, saved = errno;
    af->f = NULL;
    if (!ok) snprintf(err, (size_t)errlen, "writing '%s' failed: %s", af->path, strerror(saved));
    free(af->path);
    af->path = NULL;
    return ok ? 0 : -1;
  }
  int ok = af->f && fflush(af->f) == 0 && !ferror(af->f) && fsync(fileno(af->f)) == 0;
  int saved = errno;
  if (af->f && fclose(af->f) != 0) ok = 0;
  af->f = NULL;
  if (!ok) {
    snprintf(err, (size_t)errlen, "writing '%s' failed: %s", af->path, strerror(saved));
    rr_atomic_abort(af);
    return -1;
  }
  if (rename(af->tmp, af->path) != 0) {
    snprintf(err, (size_t)errlen, "cannot rename into '%s': %s", af->path, strerror(errno));
    rr_atomic_abort(af);
    return -1;
  }
  free(af->tmp);
  af->tmp = NULL;
  free(af->path);
  af->path = NULL;
  return 0;
}

void rr_atomic_abort(rr_AtomicFile *af) {
  if (af->f) fclose(af->f);
  af->f = NULL;
  if (af->tmp) unlink(af->tmp);
  free(af->tmp);
  free(af->path);
  af->tmp = af->path = NULL;
}
