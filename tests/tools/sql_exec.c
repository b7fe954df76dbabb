/* sql_exec.c: `sql_exec DB SQL`: run SQL on a SQLite database, for tests
 * that tamper with a library behind rootless's back (no sqlite3 shell is
 * needed). Exit 0, or 1 with SQLite's message. */
#include <stdio.h>

#include <sqlite3.h>

int main(int argc, char **argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: sql_exec DB SQL\n");
    return 2;
  }
  sqlite3 *db = NULL;
  char *msg = NULL;
  int rc = sqlite3_open_v2(argv[1], &db, SQLITE_OPEN_READWRITE, NULL);
  if (rc == SQLITE_OK) rc = sqlite3_exec(db, argv[2], NULL, NULL, &msg);
  if (rc != SQLITE_OK) fprintf(stderr, "sql_exec: %s: %s\n", argv[1], msg ? msg : sqlite3_errmsg(db));
  sqlite3_free(msg);
  sqlite3_close(db);
  return rc == SQLITE_OK ? 0 : 1;
}
