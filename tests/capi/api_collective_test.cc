// lfd_learner_set_collective: refusals of bad structs, and data-parallel
// ppo, trpo and bc driven by a host's own collective (threads of this process,
// tests/mpi/thread_collective.h). The same jobs under mpirun are
// tests/mpi/mpi_host.cc.
#define LFD_EXPERIMENTAL_API
#include <thread>

#include "capi/capi_test_util.h"
#include "mpi/replica_job.h"
#include "mpi/thread_collective.h"

namespace {

using lfd_test::ReplicaOptions;
using lfd_test::ReplicaResult;
using lfd_test::ThreadCollective;

lfd_status never(void*) { return LFD_OK; }
lfd_status never_f32(float*, size_t, void*) { return LFD_OK; }
lfd_status never_f64(double*, size_t, void*) { return LFD_OK; }
lfd_status never_bcast(void*, size_t, uint32_t, void*) { return LFD_OK; }

lfd_collective ok_struct(uint32_t rank, uint32_t size) {
  lfd_collective c = LFD_COLLECTIVE_INIT;
  c.rank = rank;
  c.size = size;
  c.allreduce_sum_f32 = never_f32;
  c.allreduce_sum_f64 = never_f64;
  c.broadcast = never_bcast;
  c.barrier = never;
  return c;
}

lfd_learner* make(const char* algo) {
  lfd_learner* l = nullptr;
  EXPECT_EQ(lfd_learner_create(algo, nullptr, &l), LFD_OK) << lfd_last_error();
  return l;
}

// Runs `opts[r]` as rank r of a job of opts.size() threads.
std::vector<ReplicaResult> run_threads(const std::vector<ReplicaOptions>& opts) {
  ThreadCollective group(static_cast<uint32_t>(opts.size()), 60.0);
  std::vector<ReplicaResult> res(opts.size());
  std::vector<lfd_collective> cs;
  for (uint32_t r = 0; r < opts.size(); ++r) cs.push_back(group.collective(r));
  std::vector<std::thread> threads;
  for (size_t r = 0; r < opts.size(); ++r)
    threads.emplace_back([&, r] { lfd_test::run_replica(opts[r], &cs[r], &res[r]); });
  for (auto& t : threads) t.join();
  return res;
}

TEST(Collective, BadStructsAreRefusedNamingTheField) {
  lfd_learner* ppo = make("ppo");
  lfd_collective c = ok_struct(0, 2);
  EXPECT_LFD_ERR(lfd_learner_set_collective(nullptr, &c), LFD_E_INVALID_HANDLE, "learner");
  c.struct_size = 8;
  EXPECT_LFD_ERR(lfd_learner_set_collective(ppo, &c), LFD_E_INVALID_ARGUMENT, "struct_size");
  c = ok_struct(0, 0);
  EXPECT_LFD_ERR(lfd_learner_set_collective(ppo, &c), LFD_E_INVALID_ARGUMENT, "size is 0");
  c = ok_struct(0, LFD_COLLECTIVE_MAX_SIZE + 1);
  EXPECT_LFD_ERR(lfd_learner_set_collective(ppo, &c), LFD_E_INVALID_ARGUMENT, "expected 1..");
  c = ok_struct(2, 2);
  EXPECT_LFD_ERR(lfd_learner_set_collective(ppo, &c), LFD_E_INVALID_ARGUMENT, "rank is 2");
  c = ok_struct(0, 2);
  c.reserved = 1;
  EXPECT_LFD_ERR(lfd_learner_set_collective(ppo, &c), LFD_E_INVALID_ARGUMENT, "reserved");
  const char* names[] = {"allreduce_sum_f32", "allreduce_sum_f64", "broadcast", "barrier"};
  for (int i = 0; i < 4; ++i) {
    c = ok_struct(1, 2);
    if (i == 0) c.allreduce_sum_f32 = nullptr;
    if (i == 1) c.allreduce_sum_f64 = nullptr;
    if (i == 2) c.broadcast = nullptr;
    if (i == 3) c.barrier = nullptr;
    EXPECT_LFD_ERR(lfd_learner_set_collective(ppo, &c), LFD_E_INVALID_ARGUMENT, names[i]);
  }
  // Size 1 needs no callbacks; NULL is one process again.
  c = LFD_COLLECTIVE_INIT;
  EXPECT_LFD_OK(lfd_learner_set_collective(ppo, &c));
  EXPECT_LFD_OK(lfd_learner_set_collective(ppo, nullptr));
  c = ok_struct(1, 2);
  EXPECT_LFD_OK(lfd_learner_set_collective(ppo, &c));
  lfd_learner_destroy(ppo);
  // Learners that cannot be replicated say which can.
  for (const char* algo : {"irpo", "softguide", "vins"}) {
    lfd_learner* other = make(algo);
    c = ok_struct(1, 2);
    EXPECT_LFD_ERR(lfd_learner_set_collective(other, &c), LFD_E_UNSUPPORTED, "ppo, trpo and bc");
    c = LFD_COLLECTIVE_INIT;
    EXPECT_LFD_OK(lfd_learner_set_collective(other, &c));
    lfd_learner_destroy(other);
  }
}

TEST(Collective, AStartedLearnerKeepsItsRankAndSize) {
  lfd_learner* ppo = make("ppo");
  lfd_config* cfg = nullptr;
  lfd_config_create(&cfg);
  lfd_config_parse(cfg, lfd_test::replica_config("ppo"));
  lfd_learner_destroy(ppo);
  ASSERT_LFD_OK(lfd_learner_create("ppo", cfg, &ppo));
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &env));
  ASSERT_LFD_OK(lfd_learner_set_env(ppo, env));
  lfd_train_report rep;
  std::memset(&rep, 0, sizeof rep);
  rep.struct_size = sizeof rep;
  ASSERT_LFD_OK(lfd_learner_iterate(ppo, &rep));
  lfd_collective c = ok_struct(0, 2);
  EXPECT_LFD_ERR(lfd_learner_set_collective(ppo, &c), LFD_E_STATE, "rank 0 of 1");
  EXPECT_LFD_OK(lfd_learner_set_collective(ppo, nullptr));
  lfd_learner_destroy(ppo);
  lfd_env_destroy(env);
  lfd_config_destroy(cfg);
}

// A failing collective callback fails the training call, naming the
// operation and quoting the callback's message; nothing waits.
lfd_status failing_bcast(void*, size_t, uint32_t, void*) {
  lfd_set_error(LFD_E_CALLBACK, "the network is down");
  return LFD_E_IO;
}

TEST(Collective, ACallbackFailureNamesTheOperation) {
  for (const char* algo : {"ppo", "trpo", "bc"}) {
    lfd_collective c = ok_struct(1, 2);
    c.broadcast = failing_bcast;
    ReplicaOptions o;
    o.algo = algo;
    ReplicaResult r;
    EXPECT_EQ(lfd_test::run_replica(o, &c, &r), LFD_E_CALLBACK) << algo << ": " << r.error;
    EXPECT_NE(r.error.find("collective callback 'broadcast'"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("the network is down"), std::string::npos) << r.error;
  }
}

// Size 1 is the single process, bit for bit, and calls nothing.
TEST(Collective, OneRankIsTheSingleProcess) {
  for (const char* algo : {"ppo", "trpo", "bc"}) {
    ReplicaOptions o;
    o.algo = algo;
    ReplicaResult alone, one;
    ASSERT_LFD_OK(lfd_test::run_replica(o, nullptr, &alone)) << alone.error;
    ThreadCollective group(1);
    lfd_collective c = group.collective(0);
    ASSERT_LFD_OK(lfd_test::run_replica(o, &c, &one)) << one.error;
    EXPECT_EQ(alone.actions, one.actions) << algo;
    EXPECT_EQ(alone.steps, one.steps);
    EXPECT_EQ(group.calls(), 0u);
  }
}

// Two replicas end with the same parameters; they learned from both ranks'
// data (not the single process's result), and ppo's steps count the job's.
TEST(Collective, TwoThreadReplicasEndIdentical) {
  for (const char* algo : {"ppo", "trpo", "bc"}) {
    ReplicaOptions o;
    o.algo = algo;
    const auto res = run_threads({o, o});
    ASSERT_EQ(res[0].status, LFD_OK) << res[0].error;
    ASSERT_EQ(res[1].status, LFD_OK) << res[1].error;
    EXPECT_EQ(res[0].actions, res[1].actions) << algo;
    ReplicaResult alone;
    ASSERT_LFD_OK(lfd_test::run_replica(o, nullptr, &alone)) << alone.error;
    EXPECT_NE(res[0].actions, alone.actions) << algo;
    EXPECT_EQ(res[0].steps, alone.steps) << algo;  // ppo: 768 job steps either way
  }
}

// A rank whose env fails makes the other fail too, naming it, at once.
TEST(Collective, AFailingRankStopsTheOthers) {
  ReplicaOptions ok, bad;
  bad.fail_at_step = 100;  // inside the second rollout
  const auto res = run_threads({ok, bad});
  EXPECT_EQ(res[1].status, LFD_E_CALLBACK) << res[1].error;
  EXPECT_NE(res[1].error.find("fails here on purpose"), std::string::npos) << res[1].error;
  EXPECT_EQ(res[0].status, LFD_E_CALLBACK) << res[0].error;
  EXPECT_NE(res[0].error.find("rank 1 of 2 failed during rollout 1"), std::string::npos)
      << res[0].error;
}

// Replicas given different configs are refused at their first iteration
// (they would not even call the same collectives), on both ranks.
TEST(Collective, ReplicasWithOtherConfigsFailLoudly) {
  for (const char* algo : {"ppo", "trpo", "bc"}) {
    ReplicaOptions a, b;
    a.algo = b.algo = algo;
    b.extra_config = std::string(algo) == "trpo" ? "max_kl=0.05" : "lr=0.01";
    const auto res = run_threads({a, b});
    for (int r = 0; r < 2; ++r) {
      EXPECT_EQ(res[r].status, LFD_E_STATE) << algo << " " << r << ": " << res[r].error;
      EXPECT_NE(res[r].error.find("replicas diverged: the learner's algorithm and config"),
                std::string::npos)
          << res[r].error;
    }
  }
}

// bc replicas need the same demonstrations (each samples its own shard).
TEST(Collective, BcReplicasWithOtherDemonstrationsFailLoudly) {
  ReplicaOptions a, b;
  a.algo = b.algo = "bc";
  b.demo_seed = 100;
  const auto res = run_threads({a, b});
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(res[r].status, LFD_E_STATE) << r << ": " << res[r].error;
    EXPECT_NE(res[r].error.find("replicas diverged: the demonstrations"), std::string::npos)
        << res[r].error;
  }
}

// Each rank checkpoints its own state; the job resumed from them with the
// same ranks ends bit for bit where the uninterrupted job ends.
TEST(Collective, TwoRankResumeIsBitExact) {
  lfd_test::TempDir dir;
  for (const char* algo : {"ppo", "trpo", "bc"}) {
    ReplicaOptions whole;
    whole.algo = algo;
    const auto a = run_threads({whole, whole});
    ASSERT_EQ(a[0].status, LFD_OK) << a[0].error;
    std::vector<ReplicaOptions> split(2, whole);
    for (int r = 0; r < 2; ++r) {
      split[r].checkpoint = dir.file(std::string(algo) + ".rank" + std::to_string(r) + ".lfdc");
      split[r].first_budget = std::string(algo) == "bc" ? 25 : 256;
    }
    const auto b = run_threads(split);
    ASSERT_EQ(b[0].status, LFD_OK) << b[0].error;
    ASSERT_EQ(b[1].status, LFD_OK) << b[1].error;
    EXPECT_EQ(a[0].actions, b[0].actions) << algo;
    EXPECT_EQ(a[1].actions, b[1].actions) << algo;
  }
}

}  // namespace
