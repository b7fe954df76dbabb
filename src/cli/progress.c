/* progress.c: the CLI's one progress display: a line with the fraction done
 * (and a bar), a detail, elapsed time and ETA, redrawn in place on a
 * terminal; on a file or pipe silent, or a plain line every log_every s. */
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

void rr_progress_report(rr_Progress *p, double fraction, double eta, const char *detail) {
  if (p->quiet || (!p->tty && p->log_every <= 0)) return;
  double now = rr_cli_now();
  if (p->tty && (now - p->start < 1.0 || now - p->last < 0.2)) return;
  if (!p->tty && now - p->last < p->log_every) return;
  p->last = now;
  double el = now - p->start;
  char eta_s[32];
  if (eta >= 0) snprintf(eta_s, sizeof eta_s, "%.1f s", eta);
  else snprintf(eta_s, sizeof eta_s, "?");
  if (!p->tty) {
    fprintf(stderr, "%s %.1f%%  %s  elapsed %.1f s  ETA %s\n", p->label, 100.0 * fraction,
            detail ? detail : "", el, eta_s);
    return;
  }
  char bar[34] = "";
  if (p->bar) {
    int fill = (int)(fraction * 30.0);
    bar[0] = '[';
    for (int i = 0; i < 30; i++) bar[1 + i] = i < fill ? '#' : '.';
    bar[31] = ']';
    bar[32] = ' ';
    bar[33] = '\0';
  }
  fprintf(stderr, "\r%s %s%5.1f%%  %s  elapsed %.1f s  ETA %s\033[K", p->label, bar,
          100.0 * fraction, detail ? detail : "", el, eta_s);
  p->shown = 1;
}

void rr_progress_update(rr_Progress *p, double fraction, const char *detail) {
  double el = rr_cli_now() - p->start;
  rr_progress_report(p, fraction, fraction > 1e-9 ? el * (1.0 - fraction) / fraction : 0.0, detail);
}

void rr_progress_end(rr_Progress *p) {
  if (p->shown) fprintf(stderr, "\r\033[K");
  p->shown = 0;
}
