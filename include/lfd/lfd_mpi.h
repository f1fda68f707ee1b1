/* lfd_mpi.h -- liblfd_mpi: lfd's collective operations over MPI.
 *
 * liblfd_mpi.so is an optional library, built beside liblfd.so when an MPI
 * (Open MPI from Debian) is found. liblfd itself never links MPI: MPI_Comm
 * differs between MPI implementations, so it cannot cross lfd's stable ABI;
 * a host hands a learner an lfd_collective instead (lfd.h, experimental),
 * and this library fills one from MPI_COMM_WORLD. docs/scaleout.md has the
 * whole picture.
 *
 *   lfd_collective c = LFD_COLLECTIVE_INIT;
 *   if (lfd_mpi_collective_world(&c) != LFD_OK) ... lfd_last_error() ...
 *   lfd_learner_set_collective(learner, &c);   (on every rank)
 *   ... train; rank 0 saves ...
 *   lfd_mpi_finalize();
 *
 * Define LFD_EXPERIMENTAL_API before including this header (lfd_collective
 * is experimental). The C++ face of MPI is not used; hosts may be C. */
#ifndef LFD_LFD_MPI_H_
#define LFD_LFD_MPI_H_

#ifndef LFD_EXPERIMENTAL_API
#error "define LFD_EXPERIMENTAL_API before including lfd/lfd_mpi.h (lfd_collective is experimental)"
#endif

#include "lfd/lfd.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Fills *out (struct_size must be at least sizeof(lfd_collective) as of
 *  lfd 1.3) with this process's rank and size in MPI_COMM_WORLD and the
 *  four operations over a duplicate of it. Calls MPI_Init_thread (funneled)
 *  when MPI is not initialized yet (lfd_mpi_finalize then finalizes it),
 *  and sets the error handler MPI_ERRORS_RETURN on both communicators, so
 *  an MPI failure is a status (LFD_E_CALLBACK from the training call, with
 *  MPI's error string), never an abort. The sums are a reduce to rank 0
 *  followed by a broadcast, so every rank gets the same bits. The
 *  operations must be called from the thread that called this.
 *  Thread-compatible; calling it again gives the same communicator.
 *  Errors: LFD_E_INVALID_ARGUMENT (out NULL or struct_size too small),
 *  LFD_E_STATE (MPI already finalized), LFD_E_CALLBACK (an MPI call failed,
 *  with MPI's error string). */
LFD_API lfd_status lfd_mpi_collective_world(lfd_collective* out);

/** Ends what lfd_mpi_collective_world began: frees its communicator and
 *  calls MPI_Finalize when it initialized MPI. Every rank must call it (it
 *  synchronizes); a rank that failed may exit without it (mpirun then ends
 *  the job). No-op without an earlier lfd_mpi_collective_world.
 *  Errors: LFD_E_CALLBACK (MPI failed). */
LFD_API lfd_status lfd_mpi_finalize(void);

/* Signatures, for hosts that dlopen liblfd_mpi.so.1 (the lfd CLI does). */
typedef lfd_status (*lfd_mpi_collective_world_fn)(lfd_collective* out);
typedef lfd_status (*lfd_mpi_finalize_fn)(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LFD_LFD_MPI_H_ */
