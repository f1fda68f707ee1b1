// The SPRINQL update (critic + actor + targets) at the paper's sizes, for
// bench/run_sprinql_perf.sh: hidden 256,256 (actor and both Q-networks), 3
// quality levels x 256 transitions per step, 25 uniform and 25 policy actions
// per state for CQL, observations of 11 and actions of 3 values (Hopper's).
// The data are random transitions (the cost does not depend on them). Prints
// one JSON line per case: updates per second by wall clock and by this
// thread's CPU time, the best of `--reps` runs of at least `--seconds` each.
//   sprinql_update_bench [--seconds S] [--reps N] [--cql N]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>

#include "core/rng.h"
#include "learners/learner_registry.h"
#include "nn/kernels.h"

namespace {

double thread_cpu() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

lfd::Dataset random_ranked(uint32_t obs, uint32_t act, uint64_t seed) {
  lfd::Rng rng(seed);
  std::vector<float> lo(act, -1.0f), hi(act, 1.0f);
  lfd::Dataset ds(obs, lfd::ActionSpace::box(act, lo, hi));
  for (int level = 0; level < 3; ++level)
    for (int e = 0; e < 20; ++e) {
      lfd::Episode ep;
      ep.quality_level = level;
      for (int t = 0; t <= 100; ++t)
        for (uint32_t i = 0; i < obs; ++i) ep.obs.push_back(static_cast<float>(rng.normal()));
      for (int t = 0; t < 100; ++t) {
        for (uint32_t i = 0; i < act; ++i) ep.act.push_back(static_cast<float>(rng.uniform(-1, 1)));
        ep.rew.push_back(0);
      }
      ep.end_flags = LFD_END_TRUNCATED;
      ds.add_episode(ep);
    }
  return ds;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 3;
  int reps = 3;
  std::string cql = "25";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--seconds") seconds = std::strtod(v.c_str(), nullptr);
    else if (k == "--reps") reps = std::atoi(v.c_str());
    else if (k == "--cql") cql = v;
    else { std::fprintf(stderr, "sprinql_update_bench: unknown option %s\n", k.c_str()); return 2; }
  }
  const lfd::Dataset ds = random_ranked(11, 3, 1);
  lfd::Config cfg = {{"hidden", "256,256"}, {"batch_size", "256"}, {"cql_samples", cql},
                     {"cql_coef", cql == "0" ? "0" : "1"}, {"reward_steps", "0"},
                     {"steps", "100000000"}, {"seed", "1"}};
  if (cql == "0") cfg["cql_samples"] = "1";
  std::unique_ptr<lfd::Learner> l = lfd::make_learner("sprinql", cfg);
  l->add_demonstrations(ds);
  l->train(3, nullptr, nullptr);  // prepare and warm up
  double best_wall = 0, best_cpu = 0;
  for (int r = 0; r < reps; ++r) {
    uint64_t n = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu();
    double el = 0;
    while (el < seconds) {
      l->train(5, nullptr, nullptr);
      n += 5;
      el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    best_wall = std::max(best_wall, static_cast<double>(n) / el);
    best_cpu = std::max(best_cpu, static_cast<double>(n) / (thread_cpu() - c0));
  }
  std::printf("{\"impl\": \"lfd\", \"isa\": \"%s\", \"cql_samples\": %s, \"updates_per_s\": %.3f, "
              "\"updates_per_cpu_s\": %.3f}\n",
              lfd::nn::internal::kernels().isa, cql.c_str(), best_wall, best_cpu);
  return 0;
}
