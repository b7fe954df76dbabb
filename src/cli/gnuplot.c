/* gnuplot.c: figures are drawn by gnuplot, run as a child process on a
 * complete script (data inline as datablocks) with its output going straight
 * into the caller's (temporary, atomically renamed) output file. */
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/cli.h"

/* the tail of gnuplot's standard error, for a message */
static void error_text(FILE *errf, char *buf, int len) {
  buf[0] = '\0';
  if (fseek(errf, 0, SEEK_END) != 0) return;
  long size = ftell(errf);
  long from = size > len - 1 ? size - (len - 1) : 0;
  if (fseek(errf, from, SEEK_SET) != 0) return;
  size_t n = fread(buf, 1, (size_t)len - 1, errf);
  buf[n] = '\0';
  /* one line: gnuplot echoes the offending command, then a caret and the reason */
  for (char *c = buf; *c; c++)
    if (*c == '\n') *c = ' ';
}

int rr_gnuplot_run(FILE *script, int out_fd, char *err, int errlen) {
  const char *prog = getenv("ROOTLESS_GNUPLOT");
  if (!prog || !*prog) prog = "gnuplot";
  if (fflush(script) != 0 || ferror(script)) {
    snprintf(err, (size_t)errlen, "cannot write the gnuplot script: %s", strerror(errno));
    return RR_EXIT_INTERNAL;
  }
  rewind(script);
  FILE *errf = tmpfile();
  int fail[2]; /* the child reports a failed exec through this pipe */
  if (!errf || pipe(fail) != 0) {
    snprintf(err, (size_t)errlen, "cannot start gnuplot: %s", strerror(errno));
    if (errf) fclose(errf);
    return RR_EXIT_INTERNAL;
  }
  fcntl(fail[0], F_SETFD, FD_CLOEXEC);
  fcntl(fail[1], F_SETFD, FD_CLOEXEC);
  pid_t pid = fork();
  if (pid == 0) {
    if (dup2(fileno(script), 0) >= 0 && dup2(out_fd, 1) >= 0 && dup2(fileno(errf), 2) >= 0)
      execlp(prog, prog, (char *)NULL);
    int e = errno;
    if (write(fail[1], &e, sizeof e) < 0) _exit(127);
    _exit(127);
  }
  close(fail[1]);
  if (pid < 0) {
    snprintf(err, (size_t)errlen, "cannot start gnuplot: %s", strerror(errno));
    close(fail[0]);
    fclose(errf);
    return RR_EXIT_INTERNAL;
  }
  int child_errno = 0;
  ssize_t got;
  while ((got = read(fail[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
  }
  close(fail[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  int code = 0;
  if (got == (ssize_t)sizeof child_errno) {
    snprintf(err, (size_t)errlen,
             "cannot run '%s': %s. Figures need gnuplot: install the Debian package gnuplot-nox "
             "(scripts/install-deps.sh), or point ROOTLESS_GNUPLOT at a gnuplot binary",
             prog, strerror(child_errno));
    code = RR_EXIT_INTERNAL;
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    char text[600];
    error_text(errf, text, sizeof text);
    if (WIFSIGNALED(status))
      snprintf(err, (size_t)errlen, "gnuplot was killed by signal %d", WTERMSIG(status));
    else
      snprintf(err, (size_t)errlen, "gnuplot failed (exit %d): %s", WEXITSTATUS(status), text);
    code = rr_cli_interrupted ? RR_EXIT_INTERRUPTED : RR_EXIT_INTERNAL;
  }
  fclose(errf);
  return code;
}
