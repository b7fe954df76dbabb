/* library_lock.c: the lock file of `rootless library build` (FILE.db.lock):
 * an fcntl lock that keeps a second build off the same database. */
#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"
#include "cli/library_build.h"

/* An fcntl write lock on DB.lock, made sure to be on the file that is at
 * that path (a build that ends removes it). */
int rr_library_take_lock(const char *db, char *path, size_t n, int *fd_out) {
  snprintf(path, n, "%s.lock", db);
  for (int tries = 0; tries < 20; tries++) {
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      rr_cli_error("library", "%s: cannot create the lock file: %s", path, strerror(errno));
      return RR_EXIT_INPUT;
    }
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &fl) != 0) {
      int e = errno;
      memset(&fl, 0, sizeof fl);
      fl.l_type = F_WRLCK;
      fl.l_whence = SEEK_SET;
      long pid = fcntl(fd, F_GETLK, &fl) == 0 && fl.l_type != F_UNLCK ? (long)fl.l_pid : -1;
      close(fd);
      if (e == EACCES || e == EAGAIN) {
        rr_cli_error("library", "%s: another build (pid %ld) is writing this database", db, pid);
        return RR_EXIT_INPUT;
      }
      rr_cli_error("library", "%s: cannot lock: %s", path, strerror(e));
      return RR_EXIT_INPUT;
    }
    struct stat a, c;
    if (fstat(fd, &a) == 0 && stat(path, &c) == 0 && a.st_dev == c.st_dev && a.st_ino == c.st_ino) {
      char pid[32];
      int len = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
      /* the pid in the file is for people; the lock is what counts */
      if (ftruncate(fd, 0) == 0 && write(fd, pid, (size_t)len) != len) {
      }
      *fd_out = fd;
      return 0;
    }
    close(fd); /* removed by a build that just ended: take the new one */
  }
  rr_cli_error("library", "%s: cannot take the lock", path);
  return RR_EXIT_INTERNAL;
}

void rr_library_drop_lock(const char *path, int fd) {
  if (fd < 0) return;
  unlink(path);
  close(fd);
}

