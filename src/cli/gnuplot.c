/* gnuplot.c: figures are drawn by gnuplot, run as a child process on a
 * complete script (data inline as datablocks). Its standard output comes back
 * through a pipe and is copied by us into the caller's (temporary, atomically
 * renamed) output file, so a write that fails (a full disk, a file size
 * limit) fails with our errno and message, and what gnuplot wrote is checked
 * to be a whole figure before anything is kept. A signal to us ends gnuplot;
 * so does our death (PR_SET_PDEATHSIG). */
#define _GNU_SOURCE /* prctl's PR_SET_PDEATHSIG */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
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

/* what gnuplot wrote: its first bytes and its last, for the check */
#define HEAD 8
#define TAIL 4096
typedef struct Copy {
  unsigned char head[HEAD], tail[TAIL];
  size_t nhead, ntail;
  long long total;
} Copy;

static void keep(Copy *c, const unsigned char *b, size_t n) {
  for (size_t i = 0; i < n && c->nhead < HEAD; i++) c->head[c->nhead++] = b[i];
  if (n >= TAIL) {
    memcpy(c->tail, b + n - TAIL, TAIL);
    c->ntail = TAIL;
  } else {
    size_t drop = c->ntail + n > TAIL ? c->ntail + n - TAIL : 0;
    memmove(c->tail, c->tail + drop, c->ntail - drop);
    memcpy(c->tail + c->ntail - drop, b, n);
    c->ntail += n - drop;
  }
  c->total += (long long)n;
}

/* the tail holds text after which only whitespace follows */
static int ends_with_text(const Copy *c, const char *text) {
  size_t n = c->ntail, k = strlen(text);
  while (n > 0 && (c->tail[n - 1] == '\n' || c->tail[n - 1] == '\r' || c->tail[n - 1] == ' '))
    n--;
  return n >= k && !memcmp(c->tail + n - k, text, k);
}

/* NULL when what gnuplot wrote is a whole figure of the format, else what it is */
static const char *incomplete(const Copy *c, rr_FigureFormat fmt) {
  static const unsigned char png_sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char png_iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  if (c->total == 0) return "no figure (an empty file)";
  switch (fmt) {
    case RR_FIGURE_PNG:
      if (c->nhead < 8 || memcmp(c->head, png_sig, 8) != 0) return "no PNG (no PNG signature)";
      if (c->ntail < 12 || memcmp(c->tail + c->ntail - 12, png_iend, 12) != 0)
        return "an incomplete PNG (no IEND chunk at its end)";
      return NULL;
    case RR_FIGURE_PDF:
      if (c->nhead < 5 || memcmp(c->head, "%PDF-", 5) != 0) return "no PDF (no %PDF- header)";
      return ends_with_text(c, "%%EOF") ? NULL : "an incomplete PDF (no %%EOF at its end)";
    default: return ends_with_text(c, "</svg>") ? NULL : "an incomplete SVG (no </svg>)";
  }
}

/* the child: script on standard input, the pipe as output, errors to errf */
static void child(const char *prog, int script_fd, int out_fd, int err_fd, int fail_fd, pid_t parent) {
  /* gnuplot dies with us, even by SIGKILL; the signals we handle, it takes
   * by default (an ignored SIGINT of a background job would be inherited) */
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);
  signal(SIGINT, SIG_DFL);
  signal(SIGHUP, SIG_DFL);
  signal(SIGPIPE, SIG_DFL);
  if (dup2(script_fd, 0) >= 0 && dup2(out_fd, 1) >= 0 && dup2(err_fd, 2) >= 0)
    execlp(prog, prog, (char *)NULL);
  int e = errno;
  if (write(fail_fd, &e, sizeof e) < 0) _exit(127);
  _exit(127);
}

/* copy the pipe into out until gnuplot closes it, or a signal, or a write
 * fails: 0, RR_EXIT_INTERRUPTED, or RR_EXIT_INPUT with errno kept in *werr */
static int copy_output(int fd, FILE *out, Copy *c, int *werr) {
  unsigned char buf[1 << 15];
  for (;;) {
    if (rr_cli_interrupted) return RR_EXIT_INTERRUPTED;
    struct pollfd pfd = {.fd = fd, .events = POLLIN};
    int r = poll(&pfd, 1, 100); /* wakes to check the flag: a signal may beat the poll */
    if (r < 0 && errno != EINTR) return *werr = errno, RR_EXIT_INTERNAL;
    if (r <= 0) continue;
    ssize_t n = read(fd, buf, sizeof buf);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) return 0; /* gnuplot is done (or a read error: the check tells) */
    keep(c, buf, (size_t)n);
    if (!*werr) {
      errno = 0;
      if (fwrite(buf, 1, (size_t)n, out) != (size_t)n || fflush(out) != 0)
        *werr = errno ? errno : EIO; /* go on reading, so gnuplot is not stuck on the pipe */
    }
  }
}

int rr_gnuplot_run(FILE *script, FILE *out, const char *out_name, rr_FigureFormat fmt, char *err,
                   int errlen) {
  const char *prog = getenv("ROOTLESS_GNUPLOT");
  if (!prog || !*prog) prog = "gnuplot";
  if (fflush(script) != 0 || ferror(script)) {
    snprintf(err, (size_t)errlen, "cannot write the gnuplot script: %s", strerror(errno));
    return RR_EXIT_INTERNAL;
  }
  rewind(script);
  FILE *errf = tmpfile();
  int fail[2] = {-1, -1}, data[2] = {-1, -1}; /* a failed exec; gnuplot's output */
  if (!errf || pipe2(fail, O_CLOEXEC) != 0 || pipe2(data, O_CLOEXEC) != 0) {
    snprintf(err, (size_t)errlen, "cannot start gnuplot: %s", strerror(errno));
    if (errf) fclose(errf);
    for (int i = 0; i < 2; i++) {
      if (fail[i] >= 0) close(fail[i]);
      if (data[i] >= 0) close(data[i]);
    }
    return RR_EXIT_INTERNAL;
  }
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid == 0) child(prog, fileno(script), data[1], fileno(errf), fail[1], parent);
  close(fail[1]);
  close(data[1]);
  if (pid < 0) {
    snprintf(err, (size_t)errlen, "cannot start gnuplot: %s", strerror(errno));
    close(fail[0]);
    close(data[0]);
    fclose(errf);
    return RR_EXIT_INTERNAL;
  }
  int child_errno = 0;
  ssize_t got;
  while ((got = read(fail[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
  }
  close(fail[0]);
  Copy c = {0};
  int werr = 0;
  int code = got == (ssize_t)sizeof child_errno ? 0 : copy_output(data[0], out, &c, &werr);
  close(data[0]);
  if (code == RR_EXIT_INTERRUPTED) kill(pid, SIGTERM);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    /* a second signal while it ends: gnuplot is asked again */
    if (rr_cli_interrupted) kill(pid, SIGKILL);
  }
  if (!code && rr_cli_interrupted) code = RR_EXIT_INTERRUPTED;
  const char *what = NULL;
  if (code == RR_EXIT_INTERRUPTED) {
    snprintf(err, (size_t)errlen, "interrupted: gnuplot stopped, no figure written");
  } else if (got == (ssize_t)sizeof child_errno) {
    snprintf(err, (size_t)errlen,
             "cannot run '%s': %s. Figures need gnuplot: install the Debian package gnuplot-nox "
             "(scripts/install-deps.sh), or point ROOTLESS_GNUPLOT at a gnuplot binary",
             prog, strerror(child_errno));
    code = RR_EXIT_INTERNAL;
  } else if (code) {
    snprintf(err, (size_t)errlen, "reading gnuplot's output failed: %s", strerror(werr));
  } else if (werr) {
    /* an unusable output (README: exit 2), whatever gnuplot made of it */
    snprintf(err, (size_t)errlen, "writing '%s' failed: %s", out_name, strerror(werr));
    code = RR_EXIT_INPUT;
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    char text[600];
    error_text(errf, text, sizeof text);
    if (WIFSIGNALED(status))
      snprintf(err, (size_t)errlen, "gnuplot was killed by signal %d", WTERMSIG(status));
    else
      snprintf(err, (size_t)errlen, "gnuplot failed (exit %d): %s", WEXITSTATUS(status), text);
    code = RR_EXIT_INTERNAL;
  } else if ((what = incomplete(&c, fmt)) != NULL) {
    snprintf(err, (size_t)errlen,
             "gnuplot exited 0 but wrote %s; no file written (--script FILE.gp keeps the script "
             "to run by hand)",
             what);
    code = RR_EXIT_INTERNAL;
  }
  fclose(errf);
  return code;
}
