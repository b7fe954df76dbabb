/* gnuplot_text.c: the one way a string reaches a gnuplot script.
 *
 * gnuplot (5.4) reads its script a line at a time and, before parsing a line,
 * runs every backquoted `command` in it through the shell and expands every
 * @macro, except inside single-quoted strings (the "substitution" and "quote
 * marks" sections of its manual; backquotes are run inside double quotes).
 * Single-quoted strings take no backslash escapes either: a quote is written
 * as two. A newline would end the command and start a new one, so control
 * characters are never written, and bytes that are not UTF-8 (the script says
 * `set encoding utf8`) become '?', so the SVG stays well-formed text. The
 * terminals escape <, > and & themselves. Datablock lines are data, not
 * commands, and are not substituted (tests/cli/test_hostile_plot.sh tries all
 * of this against the real gnuplot). */
#include <stdio.h>

#include "cli/cli.h"

/* the length of the valid UTF-8 sequence at s (1..4), or 0 */
static int utf8_length(const unsigned char *s) {
  int n = s[0] < 0x80 ? 1 : (s[0] & 0xe0) == 0xc0 ? 2 : (s[0] & 0xf0) == 0xe0 ? 3
                          : (s[0] & 0xf8) == 0xf0 ? 4 : 0;
  if (n == 0 || (n == 2 && s[0] < 0xc2) || (n == 4 && s[0] > 0xf4)) return 0;
  for (int k = 1; k < n; k++)
    if ((s[k] & 0xc0) != 0x80) return 0;
  /* overlong 3- and 4-byte forms, UTF-16 surrogates and code points past U+10FFFF */
  if (n == 3 && ((s[0] == 0xe0 && s[1] < 0xa0) || (s[0] == 0xed && s[1] >= 0xa0))) return 0;
  if (n == 4 && ((s[0] == 0xf0 && s[1] < 0x90) || (s[0] == 0xf4 && s[1] >= 0x90))) return 0;
  return n;
}

void rr_gp_string(FILE *f, const char *text) {
  const unsigned char *s = (const unsigned char *)(text ? text : "");
  /* gnuplot 5.4's scanner reads a doubled quote as one only when no quote
   * precedes it: right after the opening quote, or right after another
   * doubled quote, the pair ends the string (a title of one quote, or of two
   * in a row, is an error). Such a quote follows a zero-width space, which
   * draws nothing. */
  int after_quote = 1;
  fputc('\'', f);
  while (*s) {
    int n = utf8_length(s);
    if (n == 1 && *s == '\'') {
      if (after_quote) fputs("\xe2\x80\x8b", f);
      fputs("''", f);
    } else if (n == 1) {
      fputc(*s < 0x20 || *s == 0x7f ? ' ' : *s, f);
    } else if (n == 0) {
      fputc('?', f);
    } else {
      fwrite(s, 1, (size_t)n, f);
    }
    after_quote = n == 1 && *s == '\'';
    s += n ? n : 1;
  }
  fputc('\'', f);
}
