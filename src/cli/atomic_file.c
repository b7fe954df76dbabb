/* atomic_file.c: output files written under a temporary name and renamed
 * into place, so a reader never sees half a file and a failed or
 * interrupted run leaves nothing behind. Devices and pipes (/dev/stdout,
 * /dev/null) cannot be renamed over and are written in place.
 *
 * Where temporaries live. On Linux the temporary is an unnamed file in the
 * output's directory (O_TMPFILE): until the commit links it as
 * PATH.tmp.XXXXXX and renames that over PATH (microseconds), it has no name,
 * so a process killed in any way (SIGKILL, the OOM killer, a second Ctrl-C)
 * leaves nothing. Where the file system has no O_TMPFILE the temporary is
 * PATH.tmp.XXXXXX from mkstemp. Either way the temporary is flock()ed while
 * its writer lives, and a second signal unlinks a named one (interrupt.c).
 *
 * The sweep. Opening PATH first removes leftovers of our own naming beside
 * it (from a machine that crashed, or a rootless before this one): names
 * PATH.tmp.XXXXXX (six letters or digits), regular files owned by this
 * user, not modified for a minute, and not locked, that is with no living
 * writer. Nothing else is ever removed.
 *
 * Permissions. A replaced file keeps its permission bits (a 0600 file stays
 * 0600); a new one gets 0666 less the umask, as any created file. */
#define _GNU_SOURCE /* O_TMPFILE, linkat's AT_EMPTY_PATH, realpath */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"

#define STALE_SECONDS 60
#define SUFFIX ".tmp.XXXXXX"

static char *dup_n(const char *s, size_t n) {
  char *d = malloc(n + 1);
  if (d) {
    memcpy(d, s, n);
    d[n] = '\0';
  }
  return d;
}

static int is_suffix_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

/* remove PATH.tmp.XXXXXX files beside path that no writer holds (see top) */
static void sweep(const char *dir, const char *base) {
  DIR *d = opendir(dir);
  if (!d) return;
  size_t blen = strlen(base);
  time_t now = time(NULL);
  struct dirent *de;
  while ((de = readdir(d)) != NULL) {
    const char *n = de->d_name;
    if (strlen(n) != blen + sizeof SUFFIX - 1 || strncmp(n, base, blen) != 0 ||
        strncmp(n + blen, ".tmp.", 5) != 0)
      continue;
    int ok = 1;
    for (const char *c = n + blen + 5; *c; c++) ok &= is_suffix_char(*c);
    struct stat sb, fb;
    if (!ok || fstatat(dirfd(d), n, &sb, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(sb.st_mode) ||
        sb.st_uid != geteuid() || now - sb.st_mtime < STALE_SECONDS)
      continue;
    int fd = openat(dirfd(d), n, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    /* the lock dies with its holder: taken here, the writer is gone */
    if (fstat(fd, &fb) == 0 && fb.st_ino == sb.st_ino && fb.st_dev == sb.st_dev &&
        flock(fd, LOCK_EX | LOCK_NB) == 0)
      unlinkat(dirfd(d), n, 0);
    close(fd);
  }
  closedir(d);
}

/* six letters or digits over the X's of name (for a link name of our own) */
static void fill_suffix(char *name) {
  static const char set[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  static uint64_t state;
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  state ^= (uint64_t)ts.tv_nsec * 0x9E3779B97F4A7C15ull ^ (uint64_t)getpid() << 32 ^ (uint64_t)ts.tv_sec;
  char *x = name + strlen(name) - 6;
  for (int i = 0; i < 6; i++) {
    state ^= state << 13, state ^= state >> 7, state ^= state << 17; /* xorshift64 */
    x[i] = set[state % (sizeof set - 1)];
  }
}

/* a device or a pipe (/dev/stdout, /dev/null): written in place, since
 * renaming over it would replace the device node (as root) */
static int open_in_place(rr_AtomicFile *af, const char *path, char *err, int errlen) {
  af->path = dup_n(path, strlen(path));
  errno = 0;
  af->f = af->path ? fopen(path, "w") : NULL;
  if (!af->f) {
    int e = errno;
    if (e == EINTR) snprintf(err, (size_t)errlen, "interrupted while opening '%s'", path);
    else snprintf(err, (size_t)errlen, "cannot write '%s': %s", path, af->path ? strerror(e) : "out of memory");
    rr_atomic_abort(af);
    return -1;
  }
  return 0;
}

static int open_temporary(rr_AtomicFile *af, char *err, int errlen) {
  int fd = -1;
#ifdef O_TMPFILE
  /* read-write, as mkstemp's: plot reads back what gnuplot wrote */
  fd = open(af->dir, O_TMPFILE | O_RDWR | O_CLOEXEC, 0666);
  if (fd >= 0) af->unnamed = 1;
  else if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL) {
    snprintf(err, (size_t)errlen, "cannot write '%s': %s", af->path, strerror(errno));
    return -1;
  }
#endif
  if (fd < 0) {
    fd = mkstemp(af->tmp);
    if (fd < 0) {
      snprintf(err, (size_t)errlen, "cannot write '%s': %s", af->path, strerror(errno));
      return -1;
    }
    af->named = 1;
    af->slot = rr_cli_temp_register(af->tmp);
    /* mkstemp makes the file 0600; outputs are ordinary files */
    mode_t mask = umask(0);
    umask(mask);
    if (!af->keep_mode && fchmod(fd, 0666 & ~mask) != 0) {
      /* the file stays 0600: stricter than asked, not worth failing for */
    }
  }
  if (af->keep_mode && fchmod(fd, (mode_t)af->mode) != 0) {
    snprintf(err, (size_t)errlen, "cannot give '%s' the mode of the file it replaces: %s", af->path,
             strerror(errno));
    close(fd);
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    /* only a sweeper could hold it, and it will find us fresh: harmless */
  }
  af->f = fdopen(fd, "w");
  if (!af->f) {
    snprintf(err, (size_t)errlen, "cannot write '%s': %s", af->path, strerror(errno));
    close(fd);
    return -1;
  }
  return 0;
}

int rr_atomic_open(rr_AtomicFile *af, const char *path, char *err, int errlen) {
  memset(af, 0, sizeof *af);
  af->slot = -1;
  struct stat sb;
  if (!path[0]) {
    snprintf(err, (size_t)errlen, "empty output path");
    return -1;
  }
  int exists = stat(path, &sb) == 0;
  if (exists && S_ISDIR(sb.st_mode)) {
    snprintf(err, (size_t)errlen, "cannot write '%s': it is a directory", path);
    return -1;
  }
  if (exists && !S_ISREG(sb.st_mode)) return open_in_place(af, path, err, errlen);
  if (exists) {
    af->keep_mode = 1;
    af->mode = (unsigned)(sb.st_mode & 0777);
  }
  /* a symbolic link to a file: the file is replaced, the link stays */
  char *real = NULL;
  struct stat lb;
  if (exists && lstat(path, &lb) == 0 && S_ISLNK(lb.st_mode) && (real = realpath(path, NULL)))
    path = real;
  size_t len = strlen(path);
  af->path = dup_n(path, len);
  free(real);
  const char *slash = af->path ? strrchr(af->path, '/') : NULL;
  af->tmp = malloc(len + sizeof SUFFIX);
  af->dir = !slash ? dup_n(".", 1) : dup_n(af->path, slash == af->path ? 1 : (size_t)(slash - af->path));
  if (!af->path || !af->tmp || !af->dir) {
    snprintf(err, (size_t)errlen, "out of memory");
    rr_atomic_abort(af);
    return -1;
  }
  snprintf(af->tmp, len + sizeof SUFFIX, "%s" SUFFIX, af->path);
  sweep(af->dir, slash ? slash + 1 : af->path);
  if (open_temporary(af, err, errlen) != 0) {
    rr_atomic_abort(af);
    return -1;
  }
  return 0;
}

/* give the unnamed temporary the name af->tmp; 0 or errno */
static int link_unnamed(rr_AtomicFile *af) {
  char proc[64];
  snprintf(proc, sizeof proc, "/proc/self/fd/%d", fileno(af->f));
  for (int tries = 0; tries < 100; tries++) {
    fill_suffix(af->tmp);
    af->slot = rr_cli_temp_register(af->tmp);
    int rc = linkat(AT_FDCWD, proc, AT_FDCWD, af->tmp, AT_SYMLINK_FOLLOW);
#ifdef AT_EMPTY_PATH
    if (rc != 0 && errno == ENOENT) /* no /proc: the privileged way */
      rc = linkat(fileno(af->f), "", AT_FDCWD, af->tmp, AT_EMPTY_PATH);
#endif
    if (rc == 0) {
      af->unnamed = 0;
      af->named = 1;
      return 0;
    }
    int e = errno;
    rr_cli_temp_forget(af->slot);
    af->slot = -1;
    if (e != EEXIST) return e;
  }
  return EEXIST;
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
  errno = 0;
  int ok = af->f && fflush(af->f) == 0 && !ferror(af->f) && fsync(fileno(af->f)) == 0;
  int saved = errno ? errno : EIO;
  if (ok && af->unnamed && (saved = link_unnamed(af)) != 0) {
    snprintf(err, (size_t)errlen, "cannot name the temporary for '%s': %s", af->path, strerror(saved));
    rr_atomic_abort(af);
    return -1;
  }
  if (af->f && fclose(af->f) != 0 && ok) ok = 0, saved = errno;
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
  af->named = 0;
  rr_atomic_abort(af); /* forgets the slot, frees the names */
  return 0;
}

void rr_atomic_abort(rr_AtomicFile *af) {
  if (af->f) fclose(af->f); /* an unnamed temporary vanishes here */
  af->f = NULL;
  if (af->named && af->tmp) unlink(af->tmp);
  rr_cli_temp_forget(af->slot);
  af->slot = -1;
  free(af->tmp);
  free(af->path);
  free(af->dir);
  af->tmp = af->path = af->dir = NULL;
  af->unnamed = af->named = 0;
}
