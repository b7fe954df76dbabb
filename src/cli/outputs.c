/* outputs.c: no command writes a file it reads, or one file twice.
 *
 * Every command names its inputs and outputs to rr_cli_distinct_files
 * before it opens any of them. Files are compared as the kernel sees them:
 * the device and inode of what the path leads to, so a symbolic link, a hard
 * link, "./x" or "../dir/x" are all the file they name. An output that does
 * not exist yet has no inode; it is identified by its directory's device and
 * inode and its last name (a dangling symbolic link is followed to the name
 * it points at), which is enough to catch `--out X --trajectory X`. */
#define _XOPEN_SOURCE 700 /* readlink */
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"

typedef struct Ident {
  int known;                 /* 0: no identity (not given, "-", a device) */
  dev_t dev;
  ino_t ino;
  char name[NAME_MAX + 1];   /* "" for an existing file; else its last name */
} Ident;

/* dir and last name of path into dir (of size n) and *base */
static void split(const char *path, char *dir, size_t n, const char **base) {
  const char *slash = strrchr(path, '/');
  if (!slash) {
    snprintf(dir, n, ".");
    *base = path;
  } else {
    size_t len = slash == path ? 1 : (size_t)(slash - path);
    snprintf(dir, n, "%.*s", (int)len, path);
    *base = slash + 1;
  }
}

static void identify(const char *path, Ident *id) {
  memset(id, 0, sizeof *id);
  if (!path || !strcmp(path, "-")) return;
  struct stat sb;
  if (stat(path, &sb) == 0) {
    if (S_ISCHR(sb.st_mode)) return; /* /dev/null, /dev/stdout on a terminal */
    id->known = 1;
    id->dev = sb.st_dev;
    id->ino = sb.st_ino;
    return;
  }
  /* not there (yet): follow a dangling link to the name it would create */
  char cur[PATH_MAX], next[PATH_MAX], dir[PATH_MAX];
  snprintf(cur, sizeof cur, "%s", path);
  for (int hops = 0; hops < 40; hops++) {
    ssize_t k = readlink(cur, next, sizeof next - 1);
    if (k < 0) break;
    next[k] = '\0';
    if (next[0] != '/') { /* relative to the link's directory */
      const char *b;
      split(cur, dir, sizeof dir, &b);
      if (snprintf(cur, sizeof cur, "%s/%s", dir, next) >= (int)sizeof cur) return;
    } else {
      snprintf(cur, sizeof cur, "%s", next);
    }
  }
  const char *base;
  split(cur, dir, sizeof dir, &base);
  if (!*base || strlen(base) > NAME_MAX || stat(dir, &sb) != 0) return;
  id->known = 1;
  id->dev = sb.st_dev;
  id->ino = sb.st_ino;
  snprintf(id->name, sizeof id->name, "%s", base);
}

static int same(const Ident *a, const Ident *b) {
  return a->known && b->known && a->dev == b->dev && a->ino == b->ino && !strcmp(a->name, b->name);
}

static void describe(char *buf, size_t n, const rr_CliFile *f) {
  if (f->option && f->option[0]) snprintf(buf, n, "%s %s", f->option, f->path);
  else snprintf(buf, n, "the input %s", f->path);
}

int rr_cli_distinct_files(const char *cmd, const rr_CliFile *files, int n) {
  Ident *ids = calloc(n > 0 ? (size_t)n : 1, sizeof *ids);
  if (!ids) {
    rr_cli_error(cmd, "out of memory");
    return RR_EXIT_INTERNAL;
  }
  for (int i = 0; i < n; i++) identify(files[i].path, &ids[i]);
  int code = 0;
  /* each output against every file before it and every input after it */
  for (int i = 0; i < n && !code; i++)
    for (int j = 0; j < n && !code; j++) {
      if (i == j || !files[i].output || (files[j].output && j > i)) continue;
      if (!same(&ids[i], &ids[j])) continue;
      char a[700], b[700];
      describe(a, sizeof a, &files[i]);
      describe(b, sizeof b, &files[j]);
      rr_cli_error(cmd, "%s is the same file as %s (%s); nothing written", a, b,
                   files[j].output ? "two outputs in one file" : "an output would replace an input");
      code = RR_EXIT_INPUT;
    }
  free(ids);
  return code;
}
