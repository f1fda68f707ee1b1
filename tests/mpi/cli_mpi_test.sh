#!/bin/sh
# cli_mpi_test.sh RUN_MPI MPIEXEC LFD
# `lfd train --mpi` as 2 ranks: rank 0 writes the policy and its checkpoint,
# rank 1 only its checkpoint (FILE.rank1); the resumed job runs from both
# (and fails without rank 1's);
# and with liblfd_mpi missing, --mpi is a clear error.
set -u
run_mpi=$1 mpiexec=$2 lfd=$3
dir=$(mktemp -d /tmp/lfd_cli_mpi_XXXXXX)
trap 'rm -rf "$dir"' EXIT
fail() { echo "cli_mpi_test: $*"; exit 1; }
cfg="--config num_envs=2 --config steps_per_rollout=64 --config hidden=16,16"
"$run_mpi" "$mpiexec" 2 ok 120 "$lfd" train --algo ppo --env builtin:point_reach --steps 512 \
  $cfg --eval-episodes 2 --mpi -o "$dir/p.lfdp" --checkpoint "$dir/c.lfdc" > "$dir/out.txt" 2>&1 \
  || { cat "$dir/out.txt"; fail "the 2-rank training failed"; }
cat "$dir/out.txt"
[ -f "$dir/p.lfdp" ] || fail "rank 0 wrote no policy"
[ -f "$dir/c.lfdc" ] && [ -f "$dir/c.lfdc.rank1" ] || fail "a rank wrote no checkpoint"
[ -e "$dir/p.lfdp.rank1" ] && fail "rank 1 wrote a policy"
[ "$(grep -c '^saved .*p.lfdp' "$dir/out.txt")" = 1 ] || fail "not only rank 0 printed"
grep -q "2 ranks (MPI)" "$dir/out.txt" || fail "no rank count printed"
# Each rank resumes from its own file (rank 1 from c.lfdc.rank1: rank 0's
# file would be refused, it is another replica's); without it the job fails.
"$run_mpi" "$mpiexec" 2 ok 120 "$lfd" train --resume "$dir/c.lfdc" --env builtin:point_reach \
  --eval-episodes 0 --mpi -o "$dir/q.lfdp" > "$dir/resume.txt" 2>&1 \
  || { cat "$dir/resume.txt"; fail "the 2-rank resume failed"; }
grep -q "512 steps in total" "$dir/resume.txt" || { cat "$dir/resume.txt"; fail "resume: steps"; }
mv "$dir/c.lfdc.rank1" "$dir/moved.lfdc"
"$run_mpi" "$mpiexec" 2 fails 120 "$lfd" train --resume "$dir/c.lfdc" --env builtin:point_reach \
  --eval-episodes 0 --mpi -o "$dir/s.lfdp" > "$dir/missing.txt" 2>&1 \
  || { cat "$dir/missing.txt"; fail "a resume without rank 1's checkpoint did not fail"; }
grep -q "c.lfdc.rank1" "$dir/missing.txt" || { cat "$dir/missing.txt"; fail "missing: message"; }
LFD_MPI_LIBRARY="$dir/none/liblfd_mpi.so.1" "$lfd" train --algo ppo --env builtin:point_reach \
  --steps 128 --mpi -o "$dir/r.lfdp" > "$dir/absent.txt" 2>&1 && fail "--mpi without liblfd_mpi ran"
grep -q "needs liblfd_mpi.so.1" "$dir/absent.txt" || { cat "$dir/absent.txt"; fail "absent: message"; }
echo "cli_mpi_test: ok"
