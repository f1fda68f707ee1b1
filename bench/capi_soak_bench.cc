// Soak: resident memory stays flat under long use of the C API (issue 18).
//   capi_soak_bench [--acts N] [--cycles N]
// Runs N lfd_policy_act calls on one BC policy (default 10^6), then N
// create/destroy cycles of every handle kind (default 10^4: config, dataset
// with an episode, env, vector env, learner, policy loaded from memory),
// sampling the process's resident set (VmRSS) ten times in each phase after a
// warm-up, and prints a markdown table: RSS at the first and last sample and
// the growth between them. bench/run_reliability.sh puts it in
// docs/results/reliability.md.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_main.h"
#include "lfd/lfd.h"

namespace {

using lfd::cpp::check;

long rss_kib() {
  FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  long kib = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, "VmRSS:", 6) == 0) kib = std::strtol(line + 6, nullptr, 10);
  std::fclose(f);
  return kib;
}

struct Phase {
  std::string name;
  uint64_t iterations = 0;
  std::vector<long> samples;
};

// Runs body(i) n times; samples RSS after a warm-up of n/10, then at every
// further tenth.
template <typename F>
Phase soak(const std::string& name, uint64_t n, F&& body) {
  Phase p;
  p.name = name;
  p.iterations = n;
  const uint64_t tenth = n / 10 ? n / 10 : 1;
  for (uint64_t i = 0; i < n; ++i) {
    body(i);
    if ((i + 1) % tenth == 0) p.samples.push_back(rss_kib());
  }
  return p;
}

lfd_policy* train_policy(std::vector<unsigned char>* bytes) {
  lfd_env* env = nullptr;
  check(lfd_env_create("builtin:point_reach", nullptr, &env), "env");
  lfd_dataset* ds = nullptr;
  check(lfd_dataset_create_for_env(env, &ds), "dataset");
  lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
  o.episodes = 5;
  check(lfd_record(env, nullptr, &o, ds, nullptr, nullptr), "record");
  lfd_config* cfg = nullptr;
  check(lfd_config_create(&cfg), "config");
  check(lfd_config_parse(cfg, "hidden=64,64;steps=200"), "config");
  lfd_learner* l = nullptr;
  check(lfd_learner_create("bc", cfg, &l), "learner");
  check(lfd_learner_add_demonstrations(l, ds), "demos");
  check(lfd_learner_train(l, 0, nullptr, nullptr), "train");
  lfd_policy* p = nullptr;
  check(lfd_learner_export_policy(l, &p), "export");
  size_t size = 0;
  check(lfd_policy_serialize(p, nullptr, 0, &size), "size");
  bytes->resize(size);
  check(lfd_policy_serialize(p, bytes->data(), bytes->size(), &size), "serialize");
  lfd_learner_destroy(l);
  lfd_config_destroy(cfg);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
  return p;
}

}  // namespace

int bench_main(int argc, char** argv) {
  uint64_t acts = 1000000, cycles = 10000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--acts")) acts = std::strtoull(argv[i + 1], nullptr, 10);
    if (!std::strcmp(argv[i], "--cycles")) cycles = std::strtoull(argv[i + 1], nullptr, 10);
  }
  std::vector<unsigned char> bytes;
  lfd_policy* policy = train_policy(&bytes);
  std::vector<Phase> phases;
  float obs[6] = {0.1f, -0.2f, 0.3f, 0.0f, 0.5f, -0.5f}, act[2];
  phases.push_back(soak("lfd_policy_act (one BC policy, 64x64)", acts, [&](uint64_t i) {
    obs[0] = static_cast<float>(i % 100) * 0.01f;
    check(lfd_policy_act(policy, obs, act), "act");
  }));
  phases.push_back(soak("create + destroy of a config, dataset (one episode), env, vector env "
                        "(2 envs), learner and policy (from memory)",
                        cycles, [&](uint64_t) {
                          lfd_config* c = nullptr;
                          check(lfd_config_create(&c), "config");
                          check(lfd_config_set(c, "hidden", "16"), "set");
                          lfd_env* e = nullptr;
                          check(lfd_env_create("builtin:point_reach", nullptr, &e), "env");
                          lfd_dataset* d = nullptr;
                          check(lfd_dataset_create_for_env(e, &d), "dataset");
                          float o[6], a[2] = {0.1f, 0.1f}, r;
                          uint32_t flags;
                          check(lfd_env_reset(e, 1, o), "reset");
                          check(lfd_dataset_begin_episode(d, 0), "begin");
                          check(lfd_dataset_add_step(d, o, a, 0.0f), "add");
                          check(lfd_env_step(e, a, o, &r, &flags), "step");
                          check(lfd_dataset_end_episode(d, o, LFD_END_TRUNCATED), "end");
                          lfd_vec_env* v = nullptr;
                          check(lfd_vec_env_create("builtin:point_reach", nullptr, 2, 2, &v),
                                "vec env");
                          lfd_learner* l = nullptr;
                          check(lfd_learner_create("bc", c, &l), "learner");
                          lfd_policy* p = nullptr;
                          check(lfd_policy_load_memory(bytes.data(), bytes.size(), &p), "load");
                          lfd_policy_destroy(p);
                          lfd_learner_destroy(l);
                          lfd_vec_env_destroy(v);
                          lfd_dataset_destroy(d);
                          lfd_env_destroy(e);
                          lfd_config_destroy(c);
                        }));
  lfd_policy_destroy(policy);

  std::printf("| loop | iterations | RSS after warm-up (KiB) | RSS at the end (KiB) | growth "
              "(KiB) | growth per 10^4 iterations (KiB) |\n|---|---|---|---|---|---|\n");
  for (const Phase& p : phases) {
    const long first = p.samples.front(), last = p.samples.back();
    const double per = 1e4 * static_cast<double>(last - first) /
                       static_cast<double>(p.iterations - p.iterations / 10);
    std::printf("| %s | %llu | %ld | %ld | %ld | %.2f |\n", p.name.c_str(),
                static_cast<unsigned long long>(p.iterations), first, last, last - first, per);
  }
  return 0;
}
