#!/bin/sh
# run_mpi.sh MPIEXEC NP EXPECT BOUND COMMAND [ARG...]
# Runs COMMAND as NP ranks: MPIEXEC -np NP --oversubscribe (and
# --allow-run-as-root when run as root), within BOUND seconds (timeout(1)).
# EXPECT "ok": passes when the job exits 0. EXPECT "fails": passes when it
# exits non-zero before the bound (a rank that fails must end the job, never
# hang it; ctest's TIMEOUT is the last resort should mpirun ignore SIGTERM).
# A missing MPIEXEC fails the test.
mpiexec=$1 np=$2 expect=$3 bound=$4
shift 4
if ! command -v "$mpiexec" >/dev/null 2>&1; then
  echo "run_mpi: '$mpiexec' not found; install openmpi-bin (scripts/bootstrap.sh)"
  exit 1
fi
root=""
[ "$(id -u)" = 0 ] && root="--allow-run-as-root"
# Containers often forbid the cross-memory attach of Open MPI's shared-memory
# transport; copying through the shared segment works everywhere.
OMPI_MCA_btl_vader_single_copy_mechanism=${OMPI_MCA_btl_vader_single_copy_mechanism:-none}
export OMPI_MCA_btl_vader_single_copy_mechanism
# Ranks waiting in a collective yield the CPU (CI machines are shared).
OMPI_MCA_mpi_yield_when_idle=${OMPI_MCA_mpi_yield_when_idle:-1}
export OMPI_MCA_mpi_yield_when_idle
timeout "$bound" "$mpiexec" -np "$np" --oversubscribe $root "$@"
rc=$?
if [ "$rc" -eq 124 ]; then
  echo "run_mpi: the job did not end within $bound s (exit $rc): a hang"
  exit 1
fi
case "$expect" in
  ok)
    [ "$rc" -eq 0 ] && exit 0
    echo "run_mpi: the job exited with $rc, expected 0"
    exit 1 ;;
  fails)
    [ "$rc" -ne 0 ] && { echo "run_mpi: the job failed (exit $rc) as expected"; exit 0; }
    echo "run_mpi: the job exited 0, expected a failure"
    exit 1 ;;
esac
echo "run_mpi: EXPECT is ok or fails, not '$expect'"
exit 2
