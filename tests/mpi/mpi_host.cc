// The scale-out tests under mpirun (tests/CMakeLists.txt runs each with
// `mpirun -np 2 --oversubscribe`): a host that takes its collective from
// liblfd_mpi and trains the jobs of replica_job.h.
//
//   mpi_host identical ALGO     the ranks end with the same parameters, and
//                               rank 0's equal those of the same job run by
//                               two threads with a host's own collective
//   mpi_host fail               rank 1's env fails in its second rollout:
//                               both ranks' training calls fail, rank 0's
//                               naming rank 1
//   mpi_host resume ALGO        each rank checkpoints, loads and finishes;
//                               bit for bit the uninterrupted job
//   mpi_host kill               rank 1 kills itself with SIGKILL in its
//                               second rollout (mpirun must end rank 0)
//
// Exit status 0 when every check held on this rank; messages on stderr.
#define LFD_EXPERIMENTAL_API
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "lfd/lfd_mpi.h"
#include "replica_job.h"
#include "thread_collective.h"

namespace {

int g_failures = 0;
uint32_t g_rank = 0;

void expect(bool ok, const std::string& what) {
  if (ok) return;
  std::fprintf(stderr, "mpi_host rank %u: FAILED: %s\n", g_rank, what.c_str());
  ++g_failures;
}

// The same values on every rank: rank 0's broadcast, compared here.
bool same_on_all_ranks(const lfd_collective& c, const std::vector<float>& v) {
  std::vector<float> root = v;
  if (c.broadcast(root.data(), root.size() * sizeof(float), 0, c.user) != LFD_OK) return false;
  float differs = std::memcmp(root.data(), v.data(), v.size() * sizeof(float)) != 0 ? 1.0f : 0.0f;
  if (c.allreduce_sum_f32(&differs, 1, c.user) != LFD_OK) return false;
  return differs == 0.0f;
}

std::vector<lfd_test::ReplicaResult> run_threads(const lfd_test::ReplicaOptions& o) {
  lfd_test::ThreadCollective group(2);
  std::vector<lfd_test::ReplicaResult> res(2);
  lfd_collective c0 = group.collective(0), c1 = group.collective(1);
  std::thread t([&] { lfd_test::run_replica(o, &c1, &res[1]); });
  lfd_test::run_replica(o, &c0, &res[0]);
  t.join();
  return res;
}

int identical(const lfd_collective& c, const std::string& algo) {
  lfd_test::ReplicaOptions o;
  o.algo = algo;
  lfd_test::ReplicaResult r;
  lfd_test::run_replica(o, &c, &r);
  expect(r.status == LFD_OK, algo + " training: " + r.error);
  if (r.status != LFD_OK) return 1;
  expect(same_on_all_ranks(c, r.actions), algo + ": the ranks' policies differ");
  if (c.rank == 0) {
    // A host's own collective (two threads) gives what MPI gives.
    const auto t = run_threads(o);
    expect(t[0].status == LFD_OK, "thread job: " + t[0].error);
    expect(t[0].actions == r.actions, algo + ": two threads and two MPI ranks differ");
    lfd_test::ReplicaResult alone;
    lfd_test::run_replica(o, nullptr, &alone);
    expect(alone.actions != r.actions, algo + ": the 2-rank job equals the single process");
  }
  return 0;
}

int fail(const lfd_collective& c) {
  lfd_test::ReplicaOptions o;
  if (c.rank == 1) o.fail_at_step = 100;
  lfd_test::ReplicaResult r;
  lfd_test::run_replica(o, &c, &r);
  expect(r.status == LFD_E_CALLBACK, "status " + std::to_string(r.status) + ": " + r.error);
  const char* needle = c.rank == 1 ? "fails here on purpose" : "rank 1 of 2 failed";
  expect(r.error.find(needle) != std::string::npos, "message lacks '" + std::string(needle) +
                                                        "': " + r.error);
  return 0;
}

int resume(const lfd_collective& c, const std::string& algo) {
  lfd_test::ReplicaOptions whole;
  whole.algo = algo;
  lfd_test::ReplicaResult a, b;
  lfd_test::run_replica(whole, &c, &a);
  expect(a.status == LFD_OK, "whole job: " + a.error);
  char dir[] = "/tmp/lfd_mpi_resume_XXXXXX";
  if (mkdtemp(dir) == nullptr) return 1;
  lfd_test::ReplicaOptions split = whole;
  split.checkpoint = std::string(dir) + "/rank" + std::to_string(c.rank) + ".lfdc";
  split.first_budget = algo == "bc" ? 25 : 256;
  lfd_test::run_replica(split, &c, &b);
  expect(b.status == LFD_OK, "resumed job: " + b.error);
  expect(a.actions == b.actions, algo + ": the resumed job differs from the whole one");
  std::remove(split.checkpoint.c_str());
  rmdir(dir);
  return 0;
}

int kill_rank_1(const lfd_collective& c) {
  // Rank 1 dies without a word in its second rollout; rank 0 must not
  // outlive it for long (mpirun ends the job; the test bounds the time).
  lfd_test::ReplicaOptions o;
  o.extra_config = "steps=100000000";
  if (c.rank == 1) {
    o.fail_at_step = 100;
    o.die_instead = true;
  }
  lfd_test::ReplicaResult r;
  lfd_test::run_replica(o, &c, &r);
  // Reached only when the collective reported the loss of rank 1.
  std::fprintf(stderr, "mpi_host rank %u: training ended: %s\n", c.rank, r.error.c_str());
  return r.status == LFD_OK ? 1 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: mpi_host identical|fail|resume|kill [ppo|trpo|bc]\n");
    return 2;
  }
  lfd_collective c = LFD_COLLECTIVE_INIT;
  if (lfd_mpi_collective_world(&c) != LFD_OK) {
    std::fprintf(stderr, "mpi_host: %s\n", lfd_last_error());
    return 1;
  }
  g_rank = c.rank;
  if (c.size != 2) {
    std::fprintf(stderr, "mpi_host: run with mpirun -np 2 (size is %u)\n", c.size);
    return 1;
  }
  const std::string mode = argv[1], algo = argc > 2 ? argv[2] : "ppo";
  int rc = 0;
  if (mode == "identical") rc = identical(c, algo);
  else if (mode == "fail") rc = fail(c);
  else if (mode == "resume") rc = resume(c, algo);
  else if (mode == "kill") return kill_rank_1(c);  // no finalize: a peer is gone
  else rc = 2;
  if (lfd_mpi_finalize() != LFD_OK) {
    std::fprintf(stderr, "mpi_host rank %u: %s\n", c.rank, lfd_last_error());
    return 1;
  }
  if (rc == 0 && g_failures == 0) std::fprintf(stderr, "mpi_host rank %u: ok\n", c.rank);
  return rc != 0 ? rc : (g_failures > 0 ? 1 : 0);
}
