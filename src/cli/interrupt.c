/* interrupt.c: the CLI's signals. A leaf module: every command polls
 * rr_cli_interrupted, and the temporary files of outputs being written are
 * registered here so that a second signal, which ends the process at once,
 * still removes them.
 *
 * SIGINT, SIGTERM and SIGHUP (a closed terminal) are one request: the first
 * asks the work to stop cleanly (temporary files removed, partial results
 * marked); a second one, for work that does not notice, unlinks every
 * registered temporary and ends the process with 130. Forked workers (plan
 * starts, library builds, bench) only stop cleanly: after a Ctrl-C to the
 * group their parent's forwarded SIGTERM is their second signal, and they
 * must still send their results. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"

volatile sig_atomic_t rr_cli_interrupted = 0;

/* Temporaries to unlink on a hard exit: a slot holds a pointer to a complete
 * NUL-terminated name while the name exists on disk. Writes are ordered by
 * the volatile accesses; the handler only reads and calls unlink(2), which
 * is async-signal-safe. */
#define NSLOTS 16
static const char *volatile slots[NSLOTS];
static pid_t main_pid;

static void on_signal(int sig) {
  (void)sig;
  if (rr_cli_interrupted && getpid() == main_pid) {
    for (int i = 0; i < NSLOTS; i++) {
      const char *p = slots[i];
      if (p) unlink(p);
    }
    _exit(RR_EXIT_INTERRUPTED);
  }
  rr_cli_interrupted = 1;
}

void rr_cli_signals_install(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  main_pid = getpid();
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  /* no SA_RESTART: a blocking open or read (a FIFO) returns EINTR */
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGHUP, &sa, NULL);
}

int rr_cli_temp_register(const char *path) {
  for (int i = 0; i < NSLOTS; i++)
    if (!slots[i]) {
      slots[i] = path;
      return i;
    }
  return -1; /* more than NSLOTS outputs at once: the sweep of the next run removes it */
}

void rr_cli_temp_forget(int slot) {
  if (slot >= 0 && slot < NSLOTS) slots[slot] = NULL;
}
