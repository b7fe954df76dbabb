/* progress.c: a one-line progress display with elapsed time and ETA on a
 * terminal; silent when stderr is a file or pipe. */
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"

void rr_progress_start(rr_Progress *p, const char *label, int quiet) {
  memset(p, 0, sizeof *p);
  p->label = label;
  p->start = p->last = rr_cli_now();
  p->tty = isatty(fileno(stderr));
  p->quiet = quiet;
}

void rr_progress_update(rr_Progress *p, double fraction, const char *detail) {
  if (p->quiet || !p->tty) return;
  double now = rr_cli_now();
  if (now - p->start < 1.0 || now - p->last < 0.2) return;
  p->last = now;
  double el = now - p->start;
  double eta = fraction > 1e-9 ? el * (1.0 - fraction) / fraction : 0.0;
  fprintf(stderr, "\r%s %5.1f%%  %s  elapsed %.1f s  ETA %.1f s\033[K", p->label,
          100.0 * fraction, detail ? detail : "", el, eta);
  p->shown = 1;
}

void rr_progress_end(rr_Progress *p) {
  if (p->shown) fprintf(stderr, "\r\033[K");
  p->shown = 0;
}
