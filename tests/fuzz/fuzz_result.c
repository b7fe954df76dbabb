/* fuzz_result.c: libFuzzer target for the plan-result reader
 * (rr_result_parse_json in src/result_json.c), which `rootless plan
 * --warm-start` and `rootless plot --plan` feed with files from anywhere.
 *
 * The input is the JSON text. The reader must return a status with a message
 * and never crash or leak. A result it accepts must describe a usable gait
 * (rr_gait_check passes) and survive the round trip: written back with
 * rr_result_write_json and read again, it gives the same gait and the same
 * solver history. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rootless/result.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int same_bits(const void *a, const void *b, size_t n) { return memcmp(a, b, n) == 0; }

static void round_trip(const rr_PlanResult *r) {
  char *buf = NULL;
  size_t n = 0;
  FILE *f = open_memstream(&buf, &n);
  if (!f) abort();
  if (rr_result_write_json(r, NULL, 0, f) != RR_OK) abort();
  if (fclose(f) != 0) abort();
  rr_PlanResult q;
  char err[512] = "";
  if (rr_result_parse_json(buf, "round trip", &q, err, sizeof err) != RR_OK) {
    fprintf(stderr, "fuzz_result: a written result does not read back: %s\n%s\n", err, buf);
    abort();
  }
  int same = q.nnodes == r->nnodes && q.horizon == r->horizon && q.phase0 == r->phase0 &&
             same_bits(q.params, r->params, (size_t)r->nnodes * sizeof *r->params);
  for (int i = 0; same && r->nnodes > 1 && i < r->nnodes; i++)
    same = q.times[i] == r->times[i] && q.phases[i] == r->phases[i];
  same = same && q.nhistory == r->nhistory;
  for (int i = 0; same && i < r->nhistory; i++) {
    const rr_PlanIterate *a = &q.history[i], *b = &r->history[i];
    same = a->start == b->start && a->phase == b->phase && a->iteration == b->iteration &&
           a->objective == b->objective && a->infeasibility == b->infeasibility;
  }
  if (!same) {
    fprintf(stderr, "fuzz_result: the round trip changed the gait or the history\n%s\n", buf);
    abort();
  }
  rr_plan_result_free(&q);
  free(buf);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) abort();
  memcpy(text, data, size);
  text[size] = '\0';
  rr_PlanResult r;
  char err[512] = "";
  rr_Status st = rr_result_parse_json(text, "fuzz", &r, err, sizeof err);
  if (st != RR_OK) {
    if (!err[0] || r.params || r.times || r.phases || r.history) abort();
  } else {
    rr_Gait g = rr_plan_result_gait(&r);
    char gerr[256];
    if (rr_gait_check(&g, gerr, sizeof gerr) != RR_OK) {
      fprintf(stderr, "fuzz_result: an accepted result holds a bad gait: %s\n", gerr);
      abort();
    }
    round_trip(&r);
    rr_plan_result_free(&r);
  }
  free(text);
  return 0;
}
