// lfd_policy_act / lfd_policy_act_batch through the C ABI (handle check,
// normalizer and output mapping included), and the memory a loaded policy
// takes. Prints one JSON object per line; bench/run_nn_bench.sh reads them.
//
//   capi_policy_bench [--seconds S]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_main.h"
#include "lfd/lfd.h"

namespace {

using lfd::cpp::check;

// A 11 -> 64 -> 64 -> 3 tanh policy with a normalizer, made through the API.
lfd_policy* make_policy(uint32_t obs_dim, uint32_t act_dim, const char* hidden) {
  lfd_dataset* ds;
  check(lfd_dataset_create(obs_dim, act_dim, &ds), "dataset");
  std::vector<float> obs(obs_dim), act(act_dim);
  uint64_t x = 12345;
  auto next = [&x] {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>((x >> 40) & 0xFFFF) / 65536.0f - 0.5f;
  };
  for (int e = 0; e < 4; ++e) {
    check(lfd_dataset_begin_episode(ds, 0), "begin");
    for (int t = 0; t < 64; ++t) {
      for (auto& v : obs) v = next();
      for (auto& v : act) v = next();
      check(lfd_dataset_add_step(ds, obs.data(), act.data(), 0.0f), "step");
    }
    check(lfd_dataset_end_episode(ds, obs.data(), LFD_END_TRUNCATED), "end");
  }
  lfd_config* cfg;
  check(lfd_config_create(&cfg), "config");
  check(lfd_config_set(cfg, "hidden", hidden), "config");
  check(lfd_config_set(cfg, "activation", "tanh"), "config");
  lfd_learner* l;
  check(lfd_learner_create("bc", cfg, &l), "learner");
  check(lfd_learner_add_demonstrations(l, ds), "demos");
  check(lfd_learner_train(l, 10, nullptr, nullptr), "train");
  lfd_policy* p;
  check(lfd_learner_export_policy(l, &p), "export");
  lfd_learner_destroy(l);
  lfd_config_destroy(cfg);
  lfd_dataset_destroy(ds);
  return p;
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

long rss_kib() {
  FILE* f = std::fopen("/proc/self/statm", "r");
  long pages = 0, resident = 0;
  if (f) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * 4;
}

}  // namespace

int bench_main(int argc, char** argv) {
  double seconds = 1.0;
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
  const uint32_t obs_dim = 11, act_dim = 3;
  lfd_policy* p = make_policy(obs_dim, act_dim, "64,64");
  std::vector<float> obs(obs_dim, 0.1f), act(act_dim);

  // Batch 1: best of 5 repetitions of timed loops.
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    uint64_t n = 0;
    const double t0 = now();
    double t1 = t0;
    while (t1 - t0 < seconds / 5) {
      for (int k = 0; k < 1000; ++k) {
        obs[k % obs_dim] += 1e-6f;
        lfd_policy_act(p, obs.data(), act.data());
      }
      n += 1000;
      t1 = now();
    }
    best = std::min(best, (t1 - t0) / static_cast<double>(n));
  }
  std::printf("{\"case\": \"policy_act_b1\", \"net\": \"11-64-64-3 tanh\", \"seconds_per_call\": %.6e}\n",
              best);

  const uint32_t batch = 1024;
  std::vector<float> many(static_cast<size_t>(batch) * obs_dim, 0.1f), acts(batch * act_dim);
  for (size_t i = 0; i < many.size(); ++i) many[i] = static_cast<float>(i % 97) / 97.0f - 0.5f;
  best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    uint64_t n = 0;
    const double t0 = now();
    double t1 = t0;
    while (t1 - t0 < seconds / 5) {
      check(lfd_policy_act_batch(p, batch, many.data(), acts.data()), "act_batch");
      ++n;
      t1 = now();
    }
    best = std::min(best, (t1 - t0) / static_cast<double>(n));
  }
  std::printf("{\"case\": \"policy_act_batch_1024\", \"net\": \"11-64-64-3 tanh\", "
              "\"seconds_per_call\": %.6e, \"seconds_per_sample\": %.6e}\n",
              best, best / batch);

  // Memory of loaded policies: serialize once, load 200 copies, divide.
  size_t size = 0;
  lfd_policy_save_memory(p, nullptr, 0, &size);
  std::vector<char> image(size);
  check(lfd_policy_save_memory(p, image.data(), size, &size), "save_memory");
  const int copies = 200;
  std::vector<lfd_policy*> loaded(copies);
  const long before = rss_kib();
  for (int i = 0; i < copies; ++i)
    check(lfd_policy_load_memory(image.data(), size, &loaded[i]), "load_memory");
  const long after = rss_kib();
  struct lfd_policy_info info = LFD_POLICY_INFO_INIT;
  lfd_policy_info(p, &info);
  std::printf("{\"case\": \"policy_memory\", \"net\": \"11-64-64-3 tanh\", \"file_bytes\": %zu, "
              "\"parameters\": %llu, \"rss_bytes_per_loaded_policy\": %.0f}\n",
              size, static_cast<unsigned long long>(info.num_parameters),
              (after - before) * 1024.0 / copies);
  for (auto* q : loaded) lfd_policy_destroy(q);
  lfd_policy_destroy(p);
  return 0;
}
