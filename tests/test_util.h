/* test_util.h: small helpers shared by the test programs. */
#ifndef ROOTLESS_TEST_UTIL_H
#define ROOTLESS_TEST_UTIL_H

/* A deterministic uniform draw in [lo, hi) (xorshift), so failures repeat. */
static inline double tu_uniform(unsigned *seed, double lo, double hi) {
  unsigned x = *seed ? *seed : 2463534242u;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  *seed = x;
  return lo + (hi - lo) * ((double)x / 4294967296.0);
}

#endif
