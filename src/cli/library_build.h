/* library_build.h: what `rootless library build` shares between its local
 * executor (library_build.c) and its MPI transport (library_mpi.c). */
#ifndef ROOTLESS_CLI_LIBRARY_BUILD_H
#define ROOTLESS_CLI_LIBRARY_BUILD_H

#include <stddef.h>

#include "rootless/library.h"

/* What a worker (thread, process or MPI rank) sends back for one task. */
typedef enum rr_ReplyCode {
  RR_REPLY_ENTRY = 0,       /* e holds a computed entry */
  RR_REPLY_INTERRUPTED = 1, /* stopped by a signal before it finished */
  RR_REPLY_ERROR = 2        /* an error that stops the build (err says what) */
} rr_ReplyCode;

typedef struct rr_Reply {
  int code;                 /* rr_ReplyCode */
  int status;               /* rr_Status of rr_library_compute */
  long idx;                 /* the task */
  char err[512];
  rr_LibraryEntry e;
} rr_Reply;

/* Compute one task into a reply (a worker's whole job); with no worker w
 * (its creation failed, werr saying why) the reply is that error. */
void rr_library_reply(rr_LibraryWorker *w, const char *werr, long idx, rr_Reply *r);

/* Build on this process (rank 0 under MPI): the local workers and, with
 * nranks > 1, the remote ranks. Returns the exit code. */
int rr_library_build_main(int argc, char **argv, int rank, int nranks);

/* Lock the database db (created empty if missing) against other builds,
 * keyed on its device and inode (library_lock.c). 0 with *fd held and
 * *created saying whether this call made the file, or the exit code after
 * saying which build holds it. */
int rr_library_lock(const char *db, int *fd, int *created);
/* Release it; a database this build created and left empty is removed. */
void rr_library_unlock(const char *db, int fd, int created);

/* --- MPI (library_mpi.c; stubs without ROOTLESS_HAVE_MPI) ------------------------ */

/* 1 when built with MPI. */
int rr_mpi_available(void);
/* Under mpirun (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE set), initialize
 * MPI and give this rank and the size; otherwise rank 0 of 1, no MPI. */
int rr_mpi_start(int *argc, char ***argv, int *rank, int *size);
/* Rank 0: send the go-ahead (code 0, and the resolved spec) or a refusal
 * (code != 0: every rank exits with it). Other ranks: receive it; *yaml
 * malloc'd. */
int rr_mpi_share_spec(int rank, int *code, char **yaml, size_t *len);
/* Rank 0: hand task idx (-1: stop) to rank r. 0 on success. */
int rr_mpi_send_task(int r, long idx);
/* Rank 0: a reply if one has arrived (1, with its rank in *from), else 0;
 * -1 on an MPI error. */
int rr_mpi_poll_reply(rr_Reply *reply, int *from);
/* Ranks > 0: take tasks from rank 0 until told to stop. Returns the exit code. */
int rr_mpi_serve(const rr_Problem *spec);
/* Finish (code 0) or abort every rank with code. */
void rr_mpi_finish(int code);

#endif
