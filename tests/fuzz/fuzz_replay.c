/* fuzz_replay.c: runs a fuzz target's LLVMFuzzerTestOneInput on files, so
 * the regression inputs in tests/fuzz/regressions/ and the seed corpora are
 * replayed by ctest in every build (under the sanitizers in the ASan one)
 * without libFuzzer. Arguments are files or directories (every regular file
 * in them). Exits 0 when every input ran; a crash or abort is the failure. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int run_file(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    perror(path);
    return -1;
  }
  size_t cap = 4096, len = 0, n;
  uint8_t *buf = malloc(cap);
  while (buf && (n = fread(buf + len, 1, cap - len, f)) > 0) {
    len += n;
    if (len == cap) {
      uint8_t *b = realloc(buf, cap *= 2);
      if (!b) free(buf);
      buf = b;
    }
  }
  fclose(f);
  if (!buf) return -1;
  fprintf(stderr, "replay %s (%zu bytes)\n", path, len);
  LLVMFuzzerTestOneInput(buf, len);
  free(buf);
  return 0;
}

static int cmp(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* every regular file in dir, in name order */
static int run_dir(const char *dir, int *count) {
  DIR *d = opendir(dir);
  if (!d) {
    perror(dir);
    return -1;
  }
  char **names = NULL;
  size_t nn = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    if (e->d_name[0] == '.') continue;
    char **t = realloc(names, (nn + 1) * sizeof *names);
    if (!t) break;
    names = t;
    size_t len = strlen(dir) + strlen(e->d_name) + 2;
    if (!(names[nn] = malloc(len))) break;
    snprintf(names[nn++], len, "%s/%s", dir, e->d_name);
  }
  closedir(d);
  if (nn) qsort(names, nn, sizeof *names, cmp);
  int bad = 0;
  for (size_t i = 0; i < nn; i++) {
    struct stat sb;
    if (stat(names[i], &sb) == 0 && S_ISREG(sb.st_mode)) {
      bad |= run_file(names[i]);
      ++*count;
    }
    free(names[i]);
  }
  free(names);
  return bad;
}

int main(int argc, char **argv) {
  int bad = 0, count = 0;
  for (int i = 1; i < argc; i++) {
    struct stat sb;
    if (stat(argv[i], &sb) != 0) {
      perror(argv[i]);
      bad = 1;
    } else if (S_ISDIR(sb.st_mode)) {
      bad |= run_dir(argv[i], &count) != 0;
    } else {
      bad |= run_file(argv[i]) != 0;
      count++;
    }
  }
  fprintf(stderr, "%d inputs replayed%s\n", count, bad ? ", some unreadable" : "");
  return bad || count == 0;
}
