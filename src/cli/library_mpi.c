/* library_mpi.c: `rootless library build` under mpirun.
 *
 * Rank 0 is the only writer. It opens the database (refusing one of another
 * spec before any rank starts work), sends every rank the resolved spec, so
 * the other ranks need neither the spec file nor the database, and then
 * hands out grid indices (two in flight per rank for motion, one for
 * targets), the next one sent as each
 * reply (an rr_Reply, as raw bytes: every rank runs the same binary) comes
 * back and is committed. Why not let every rank write: SQLite's WAL needs
 * all its connections on one host (a shared-memory index), and file locks
 * over network file systems are not to be trusted; a single writer also
 * keeps "one transaction per entry, never twice" trivially true.
 *
 * A rank that dies takes its tasks in flight with it; OpenMPI then ends the
 * job. Every entry committed before that is kept, and the next run
 * (with or without mpirun) computes the rest.
 *
 * Without ROOTLESS_HAVE_MPI (CMake found no MPI, or ROOTLESS_MPI=OFF) the
 * functions below are stubs and the build runs on one process. */
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/library_build.h"

#ifdef ROOTLESS_HAVE_MPI
#include <mpi.h>

/* Every call goes to the PMPI_ entry points: Debian's sequential MUMPS (which
 * Ipopt links) defines its own dummy MPI_Init, MPI_Comm_rank, MPI_Finalize
 * and MPI_Wtime, and being earlier in the link they bind first, so that
 * MPI_Comm_rank says 0 on every rank. The profiling names are libmpi's alone. */

enum { TAG_TASK = 1, TAG_REPLY = 2 };

static int active;

int rr_mpi_available(void) { return 1; }

int rr_mpi_start(int *argc, char ***argv, int *rank, int *size) {
  *rank = 0;
  *size = 1;
  if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMIX_RANK") && !getenv("PMI_SIZE")) return 0;
  int provided = 0;
  if (PMPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) return -1;
  active = 1;
  PMPI_Comm_rank(MPI_COMM_WORLD, rank);
  PMPI_Comm_size(MPI_COMM_WORLD, size);
  return 0;
}

int rr_mpi_share_spec(int rank, int *code, char **yaml, size_t *len) {
  long head[2] = {*code, (long)*len};
  if (PMPI_Bcast(head, 2, MPI_LONG, 0, MPI_COMM_WORLD) != MPI_SUCCESS) return -1;
  if (rank != 0) {
    *code = (int)head[0];
    *len = (size_t)head[1];
    *yaml = NULL;
    if (*code != 0) return 0;
    *yaml = malloc(*len + 1);
    if (!*yaml) return -1;
    (*yaml)[*len] = '\0';
  }
  if (head[0] != 0) return 0;
  return PMPI_Bcast(*yaml, (int)head[1], MPI_CHAR, 0, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
}

int rr_mpi_send_task(int r, long idx) {
  return PMPI_Send(&idx, 1, MPI_LONG, r, TAG_TASK, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
}

int rr_mpi_poll_reply(rr_Reply *reply, int *from) {
  int flag = 0;
  MPI_Status s;
  if (PMPI_Iprobe(MPI_ANY_SOURCE, TAG_REPLY, MPI_COMM_WORLD, &flag, &s) != MPI_SUCCESS) return -1;
  if (!flag) return 0;
  if (PMPI_Recv(reply, (int)sizeof *reply, MPI_BYTE, s.MPI_SOURCE, TAG_REPLY, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE) != MPI_SUCCESS)
    return -1;
  *from = s.MPI_SOURCE;
  return 1;
}

int rr_mpi_serve(const rr_Problem *spec) {
  char err[512] = "";
  rr_LibraryWorker *w = rr_library_worker_create(spec, err, (int)sizeof err);
  rr_Reply *r = calloc(1, sizeof *r); /* every byte defined: it goes through a pipe or MPI whole */
  int code = RR_EXIT_OK;
  long idx;
  while (r && PMPI_Recv(&idx, 1, MPI_LONG, 0, TAG_TASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE) == MPI_SUCCESS &&
         idx >= 0) {
    rr_library_reply(w, err, idx, r);
    if (PMPI_Send(r, (int)sizeof *r, MPI_BYTE, 0, TAG_REPLY, MPI_COMM_WORLD) != MPI_SUCCESS) {
      code = RR_EXIT_INTERNAL;
      break;
    }
  }
  if (!r) code = RR_EXIT_INTERNAL;
  free(r);
  rr_library_worker_destroy(w);
  return code;
}

void rr_mpi_finish(int code) {
  if (!active) return;
  active = 0;
  if (code == 0 || code == RR_EXIT_INPUT) PMPI_Finalize();
  else PMPI_Abort(MPI_COMM_WORLD, code);
}

#else /* no MPI in this build */

int rr_mpi_available(void) { return 0; }
int rr_mpi_start(int *argc, char ***argv, int *rank, int *size) {
  (void)argc;
  (void)argv;
  *rank = 0;
  *size = 1;
  const char *n = getenv("OMPI_COMM_WORLD_SIZE");
  if (n && atoi(n) > 1) {
    rr_cli_error("library build",
                 "started by mpirun, but this rootless was built without MPI (install "
                 "libopenmpi-dev and configure with -DROOTLESS_MPI=ON)");
    return -1;
  }
  return 0;
}
int rr_mpi_share_spec(int rank, int *code, char **yaml, size_t *len) {
  (void)rank, (void)code, (void)yaml, (void)len;
  return -1;
}
int rr_mpi_send_task(int r, long idx) {
  (void)r, (void)idx;
  return -1;
}
int rr_mpi_poll_reply(rr_Reply *reply, int *from) {
  (void)reply, (void)from;
  return -1;
}
int rr_mpi_serve(const rr_Problem *spec) {
  (void)spec;
  return RR_EXIT_INTERNAL;
}
void rr_mpi_finish(int code) { (void)code; }

#endif
