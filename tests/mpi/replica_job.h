// One replica of the small data-parallel jobs the scale-out tests run
// (tests/capi/api_collective_test.cc with threads, tests/mpi/mpi_host.cc under
// mpirun): the same learner, config, env and demonstrations on every rank,
// so that the results of the two kinds of collective can be compared.
#ifndef LFD_TESTS_MPI_REPLICA_JOB_H_
#define LFD_TESTS_MPI_REPLICA_JOB_H_

#ifndef LFD_EXPERIMENTAL_API
#define LFD_EXPERIMENTAL_API
#endif
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "lfd/lfd.h"

namespace lfd_test {

struct ReplicaOptions {
  std::string algo = "ppo";     // "ppo", "trpo" (builtin:point_reach) or "bc" (its demos)
  std::string extra_config;     // appended to the job's config ("lr=0.01;seed=4")
  uint32_t fail_at_step = 0;    // > 0: this replica's env fails at that env step
  bool die_instead = false;     // ... or the process kills itself there (SIGKILL)
  uint64_t demo_seed = 0;       // bc: the seed of its recorded demonstrations
  std::string checkpoint;       // non-empty: train `first_budget`, save here, load, finish
  uint64_t first_budget = 0;
};

struct ReplicaResult {
  lfd_status status = LFD_OK;
  std::string error;            // lfd_last_error() of the failed call
  std::vector<float> actions;   // the policy's actions on 16 fixed observations
  uint64_t steps = 0;           // train_steps of the policy
};

namespace internal {

// builtin:point_reach behind host callbacks that fail at a given step.
struct FailingEnv {
  lfd_env* inner = nullptr;
  uint32_t fail_at = 0, steps = 0;
  bool die = false;
  bool owned = false;  // a copy made by clone: freed by destroy
};
inline int32_t failing_clone(void* u, void** out) {
  FailingEnv* e = static_cast<FailingEnv*>(u);
  FailingEnv* copy = new FailingEnv;
  copy->fail_at = e->fail_at;
  copy->die = e->die;
  copy->owned = true;
  if (lfd_env_create("builtin:point_reach", nullptr, &copy->inner) != LFD_OK) {
    delete copy;
    return 1;
  }
  *out = copy;
  return 0;
}
inline void failing_destroy(void* u) {
  FailingEnv* e = static_cast<FailingEnv*>(u);
  if (!e->owned) return;
  lfd_env_destroy(e->inner);
  delete e;
}
inline int32_t failing_reset(uint64_t seed, float* obs, void* u) {
  FailingEnv* e = static_cast<FailingEnv*>(u);
  return lfd_env_reset(e->inner, seed, obs);
}
inline int32_t failing_step(const float* act, float* obs, float* rew, uint32_t* flags, void* u) {
  FailingEnv* e = static_cast<FailingEnv*>(u);
  if (++e->steps == e->fail_at) {
    if (e->die) raise(SIGKILL);
    lfd_set_error(LFD_E_CALLBACK, "the test env fails here on purpose");
    return 1;
  }
  return lfd_env_step(e->inner, act, obs, rew, flags);
}

inline lfd_status fail_with(ReplicaResult* r, lfd_status st) {
  r->status = st;
  r->error = lfd_last_error();
  return st;
}

}  // namespace internal

inline const char* replica_config(const std::string& algo) {
  // ppo, trpo: 2 envs x 64 steps per rank and rollout; 768 job steps = 3
  // iterations with 2 ranks. bc: 60 gradient steps of 32 per rank.
  if (algo == "ppo")
    return "num_envs=2;steps_per_rollout=64;steps=768;epochs=2;minibatch_size=32;"
           "hidden=16,16;seed=3";
  if (algo == "trpo") return "num_envs=2;steps_per_rollout=64;steps=768;hidden=16,16;seed=3";
  return "steps=60;batch_size=32;hidden=16,16;seed=3;validation_fraction=0.2;patience=1000";
}

// Trains one replica over `c` (NULL: alone) and fills *out.
inline lfd_status run_replica(const ReplicaOptions& o, const lfd_collective* c,
                              ReplicaResult* out) {
  using internal::fail_with;
  lfd_status st;
  lfd_env* point = nullptr;
  if ((st = lfd_env_create("builtin:point_reach", nullptr, &point)) != LFD_OK)
    return fail_with(out, st);
  internal::FailingEnv fe;
  fe.inner = point;
  fe.fail_at = o.fail_at_step;
  fe.die = o.die_instead;
  struct lfd_env_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  lfd_env_info(point, &info);
  lfd_env_callbacks cb;
  std::memset(&cb, 0, sizeof cb);
  cb.struct_size = sizeof cb;
  cb.obs_dim = info.obs_dim;
  cb.act_dim = info.act_dim;
  cb.action_kind = LFD_SPACE_BOX;
  cb.horizon = info.horizon;
  std::vector<float> low(info.act_dim, -1.0f), high(info.act_dim, 1.0f);
  cb.action_low = low.data();
  cb.action_high = high.data();
  cb.name = "failing_point_reach";
  cb.reset = internal::failing_reset;
  cb.step = internal::failing_step;
  cb.clone = internal::failing_clone;
  cb.destroy = internal::failing_destroy;
  lfd_env* env = nullptr;
  if ((st = lfd_env_create_callbacks(&cb, &fe, &env)) != LFD_OK) return fail_with(out, st);

  lfd_dataset* demos = nullptr;
  if (o.algo == "bc") {
    lfd_dataset_create(info.obs_dim, info.act_dim, &demos);
    lfd_record_options ro = LFD_RECORD_OPTIONS_INIT;
    ro.episodes = 8;
    ro.noise = 0.1f;
    ro.seed = o.demo_seed;
    if ((st = lfd_record(point, nullptr, &ro, demos, nullptr, nullptr)) != LFD_OK)
      return fail_with(out, st);
  }
  lfd_config* cfg = nullptr;
  lfd_config_create(&cfg);
  const std::string text = std::string(replica_config(o.algo)) + ";" + o.extra_config;
  lfd_learner* l = nullptr;
  auto make = [&]() -> lfd_status {
    lfd_status s;
    if ((s = lfd_config_parse(cfg, text.c_str())) != LFD_OK) return s;
    if ((s = lfd_learner_create(o.algo.c_str(), cfg, &l)) != LFD_OK) return s;
    if (demos && (s = lfd_learner_add_demonstrations(l, demos)) != LFD_OK) return s;
    return LFD_OK;
  };
  auto bind = [&]() -> lfd_status {
    lfd_status s;
    if (o.algo != "bc" && (s = lfd_learner_set_env(l, env)) != LFD_OK) return s;
    return lfd_learner_set_collective(l, c);
  };
  if ((st = make()) != LFD_OK || (st = bind()) != LFD_OK) return fail_with(out, st);
  if (!o.checkpoint.empty()) {
    if ((st = lfd_learner_train(l, o.first_budget, nullptr, nullptr)) != LFD_OK ||
        (st = lfd_learner_save_checkpoint(l, o.checkpoint.c_str())) != LFD_OK)
      return fail_with(out, st);
    lfd_learner_destroy(l);
    l = nullptr;
    if ((st = lfd_learner_load_checkpoint(o.checkpoint.c_str(), &l)) != LFD_OK ||
        (st = bind()) != LFD_OK)
      return fail_with(out, st);
  }
  if ((st = lfd_learner_train(l, 0, nullptr, nullptr)) != LFD_OK) return fail_with(out, st);
  lfd_policy* p = nullptr;
  if ((st = lfd_learner_export_policy(l, &p)) != LFD_OK) return fail_with(out, st);
  std::vector<float> obs(16 * info.obs_dim);
  for (size_t i = 0; i < obs.size(); ++i) obs[i] = static_cast<float>((i * 37) % 19) / 9.0f - 1.0f;
  out->actions.assign(16 * info.act_dim, 0.0f);
  if ((st = lfd_policy_act_batch(p, 16, obs.data(), out->actions.data())) != LFD_OK)
    return fail_with(out, st);
  char buf[64] = {0};
  size_t len = 0;
  if (lfd_policy_metadata(p, "train_steps", buf, sizeof buf - 1, &len) == LFD_OK)
    out->steps = std::strtoull(buf, nullptr, 10);
  lfd_policy_destroy(p);
  lfd_learner_destroy(l);
  lfd_config_destroy(cfg);
  lfd_dataset_destroy(demos);
  lfd_env_destroy(env);
  lfd_env_destroy(point);
  out->status = LFD_OK;
  return LFD_OK;
}

}  // namespace lfd_test

#endif  // LFD_TESTS_MPI_REPLICA_JOB_H_
