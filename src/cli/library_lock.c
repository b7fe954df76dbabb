/* library_lock.c: one build at a time on a database.
 *
 * The lock is on the database file itself, so it is keyed on the file's
 * device and inode, not on the name it was given: a build through a
 * symbolic link, a hard link or another spelling of the path finds the lock
 * of the build already writing it. It is an open-file-description lock
 * (Linux's F_OFD_SETLK) on one byte far past SQLite's own lock bytes
 * (0x40000000 .. 0x400001ff), so it never meets SQLite's locks, and,
 * unlike a classic fcntl lock, it is not dropped when SQLite closes its own
 * descriptor of the same file. It dies with the process (kill -9 included).
 * The holder also locks the byte at LOCK_BYTE + 1 + its pid: OFD locks do
 * not report their owner, so that byte is how a refused build names it.
 * Where there are no OFD locks, flock(2) on the file does the job, without
 * the pid. */
#define _GNU_SOURCE /* F_OFD_SETLK */
#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"
#include "cli/library_build.h"

#define LOCK_BYTE 0x50000000L
#define PID_SPAN 0x400000L /* pid_max's ceiling on Linux (2^22) */

#ifdef F_OFD_SETLK
static int ofd(int fd, int cmd, short type, off_t start, off_t len, struct flock *out) {
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = type;
  fl.l_whence = SEEK_SET;
  fl.l_start = start;
  fl.l_len = len;
  int rc = fcntl(fd, cmd, &fl);
  if (out) *out = fl;
  return rc;
}
#endif

int rr_library_lock(const char *db, int *fd_out, int *created) {
  *fd_out = -1;
  struct stat sb;
  int fd = open(db, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  *created = fd >= 0;
  if (fd < 0 && errno == EEXIST) fd = open(db, O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    rr_cli_error("library build", "%s: cannot open the database: %s", db, strerror(errno));
    return RR_EXIT_INPUT;
  }
  if (fstat(fd, &sb) == 0 && !S_ISREG(sb.st_mode)) {
    rr_cli_error("library build", "%s: not a regular file", db);
    close(fd);
    return RR_EXIT_INPUT;
  }
  long pid = -1;
  int busy = 0, e = 0;
#ifdef F_OFD_SETLK
  if (ofd(fd, F_OFD_SETLK, F_WRLCK, LOCK_BYTE, 1, NULL) != 0) {
    e = errno;
    busy = e == EAGAIN || e == EACCES;
    struct flock who;
    if (busy && ofd(fd, F_OFD_GETLK, F_WRLCK, LOCK_BYTE + 1, PID_SPAN, &who) == 0 && who.l_type != F_UNLCK)
      pid = (long)(who.l_start - LOCK_BYTE - 1);
  } else if (ofd(fd, F_OFD_SETLK, F_WRLCK, LOCK_BYTE + 1 + getpid(), 1, NULL) != 0) {
    /* only the name in a refusal depends on it */
  }
#else
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) e = errno, busy = e == EWOULDBLOCK;
#endif
  if (busy || e) {
    if (busy && pid > 0)
      rr_cli_error("library build", "%s: another build (pid %ld) is writing this database", db, pid);
    else if (busy)
      rr_cli_error("library build", "%s: another build is writing this database", db);
    else
      rr_cli_error("library build", "%s: cannot lock: %s", db, strerror(e));
    close(fd); /* an empty file this build made stays: the other build may be on it */
    return RR_EXIT_INPUT;
  }
  *fd_out = fd;
  return 0;
}

void rr_library_unlock(const char *db, int fd, int created) {
  if (fd < 0) return;
  struct stat sb;
  /* a database this build made and left empty (it failed before the schema) */
  if (created && fstat(fd, &sb) == 0 && sb.st_size == 0) unlink(db);
  close(fd);
}
