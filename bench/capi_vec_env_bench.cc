// Vector env scaling: env steps per second of lfd_vec_env_step with 1 and 2
// threads on the same task and number of envs, through the C ABI. Prints a
// markdown table (bench/run_env_bench.sh puts it in docs/results/envs.md).
//
//   capi_vec_env_bench [--envs N] [--seconds S] [--rounds R] SPEC...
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

// Env steps per second (env steps = vector steps x envs) over `seconds`.
double rate(const char* spec, uint32_t n, uint32_t threads, double seconds) {
  lfd_vec_env* v = nullptr;
  check(lfd_vec_env_create(spec, nullptr, n, threads, &v), spec);
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  check(lfd_vec_env_info(v, &info, nullptr), "info");
  std::vector<float> obs(size_t{n} * info.obs_dim), act(size_t{n} * info.act_dim), rew(n);
  std::vector<uint32_t> flags(n);
  std::vector<float> low(info.act_dim, -1.0f), high(info.act_dim, 1.0f);
  check(lfd_vec_env_reset(v, 1, obs.data()), "reset");
  uint32_t x = 99;
  auto next = [&] {
    x = x * 1664525u + 1013904223u;
    return static_cast<float>(x >> 8) / static_cast<float>(1u << 24);
  };
  // Warm up, then time whole batches of 64 vector steps.
  for (int i = 0; i < 50; ++i) {
    for (float& a : act) a = 2.0f * next() - 1.0f;
    check(lfd_vec_env_step(v, act.data(), obs.data(), rew.data(), flags.data(), nullptr), "step");
  }
  uint64_t steps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int i = 0; i < 64; ++i) {
      for (float& a : act) a = 2.0f * next() - 1.0f;
      check(lfd_vec_env_step(v, act.data(), obs.data(), rew.data(), flags.data(), nullptr),
            "step");
    }
    steps += 64ull * n;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  lfd_vec_env_destroy(v);
  return static_cast<double>(steps) / elapsed;
}

}  // namespace

int bench_main(int argc, char** argv) {
  uint32_t n = 8;
  double seconds = 3.0;
  int rounds = 3;
  std::vector<std::string> specs;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--envs") == 0 && i + 1 < argc) {
      n = static_cast<uint32_t>(std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--rounds") == 0 && i + 1 < argc) {
      rounds = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else {
      specs.push_back(argv[i]);
    }
  }
  if (specs.empty()) specs = {"builtin:pendulum"};
  std::printf("| task | envs | 1 thread (env steps/s) | 2 threads (env steps/s) | speed-up |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const std::string& spec : specs) {
    // Interleave to share the machine's state fairly: 1, 2, 1, 2, ...; best
    // of `rounds` each.
    double r1 = 0, r2 = 0;
    for (int round = 0; round < rounds; ++round) {
      const double a = rate(spec.c_str(), n, 1, seconds);
      const double b = rate(spec.c_str(), n, 2, seconds);
      r1 = a > r1 ? a : r1;
      r2 = b > r2 ? b : r2;
    }
    std::printf("| `%s` | %u | %.0f | %.0f | %.2fx |\n", spec.c_str(), n, r1, r2, r2 / r1);
    std::fflush(stdout);
  }
  return 0;
}
