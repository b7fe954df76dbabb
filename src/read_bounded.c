/* read_bounded.c: a whole input file into memory, at most a cap, polling a
 * stop flag (read_bounded.h). Plain C11 stdio: a read that a signal
 * interrupts fails with EINTR (the CLI's handlers are installed without
 * SA_RESTART), and is resumed unless the flag says stop. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "read_bounded.h"

static rr_Status fail(rr_Status st, char *err, size_t errlen, const char *what, int e) {
  if (err && errlen > 0) {
    if (e)
      snprintf(err, errlen, "%s: %s", what, strerror(e));
    else
      snprintf(err, errlen, "%s", what);
  }
  return st;
}

static int stopped(const volatile sig_atomic_t *stop) { return stop && *stop; }

rr_Status rr__read_bounded(const char *path, size_t cap, const volatile sig_atomic_t *stop,
                           char **text, size_t *len, char *err, size_t errlen) {
  char msg[96];
  *text = NULL;
  *len = 0;
  if (stopped(stop)) return fail(RR_ERR_INTERRUPTED, err, errlen, "interrupted", 0);
  errno = 0;
  FILE *f = fopen(path, "rb");
  if (!f) {
    int e = errno;
    if (e == EINTR && stopped(stop)) return fail(RR_ERR_INTERRUPTED, err, errlen, "interrupted", 0);
    return fail(RR_ERR_IO, err, errlen, "cannot open", e ? e : EIO);
  }
  size_t room = 4096, size = 0; /* room: bytes allocated, one kept for the NUL */
  char *buf = malloc(room);
  rr_Status st = buf ? RR_OK : RR_ERR_MEMORY;
  while (st == RR_OK) {
    if (stopped(stop)) {
      st = fail(RR_ERR_INTERRUPTED, err, errlen, "interrupted", 0);
      break;
    }
    if (size + 1 == room) {
      /* grow, to at most cap + 1 bytes of text: one past the cap tells */
      size_t next = room - 1 > cap / 2 ? cap + 2 : 2 * room;
      char *b = next > room ? realloc(buf, next) : NULL;
      if (!b) {
        st = next > room ? RR_ERR_MEMORY : RR_ERR_INPUT;
        break;
      }
      buf = b;
      room = next;
    }
    size_t want = room - 1 - size;
    errno = 0;
    size_t n = fread(buf + size, 1, want, f);
    size += n;
    if (size > cap) {
      st = RR_ERR_INPUT;
      break;
    }
    if (n == want) continue;
    if (feof(f)) break;
    int e = errno;
    if (e == EINTR) {
      clearerr(f); /* polled at the top of the loop */
      continue;
    }
    st = fail(RR_ERR_IO, err, errlen, "cannot read", e ? e : EIO);
  }
  fclose(f);
  if (st == RR_ERR_INPUT) {
    snprintf(msg, sizeof msg, "larger than %zu MiB, the cap on an input file", cap >> 20);
    if (cap < ((size_t)1 << 20)) snprintf(msg, sizeof msg, "larger than %zu bytes, the cap on an input file", cap);
    fail(st, err, errlen, msg, 0);
  }
  if (st == RR_ERR_MEMORY) fail(st, err, errlen, "out of memory", 0);
  if (st != RR_OK) {
    free(buf);
    return st;
  }
  buf[size] = '\0';
  *text = buf;
  *len = size;
  return RR_OK;
}
