// Steps per second of lfd_env_step on bullet:cartpole and bullet:push
// (through liblfd's public API and the adapter loader) against a raw loop
// over the same task's world: the same action applied before each of the
// same number of stepSimulation calls of the same length, and a reset at
// the same steps. Prints a markdown table.
//
//   bullet_step_bench [--steps N] [--rounds R] [--task cartpole|push]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "adapter_options.h"
#include "adapter_rng.h"
#include "bench_main.h"
#include "lfd/lfd.h"
#include "bt_tasks.h"

namespace {

using lfd::cpp::check;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Result {
  double lfd_sps = 0, raw_sps = 0;  // best round of each
  double median_ratio = 0;          // of the rounds' lfd/raw ratios
  int substeps = 0;
  double timestep = 0;
};

Result run(const std::string& task, int steps, int rounds) {
  lfd_env* env = nullptr;
  check(lfd_env_create(("bullet:" + task).c_str(), nullptr, &env), "lfd_env_create");
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  check(lfd_env_info(env, &info), "lfd_env_info");
  const uint32_t na = info.act_dim;
  std::vector<float> actions(static_cast<size_t>(steps) * na);
  lfd_adapter::Rng rng(7);
  for (float& a : actions) a = static_cast<float>(rng.uniform(-1, 1));
  std::vector<float> obs(info.obs_dim);

  lfd_adapter::Options opts;
  std::unique_ptr<lfd_bullet::BtTask> raw = lfd_bullet::make_task(task, opts);
  Result res;
  res.substeps = raw->substeps();
  res.timestep = raw->timestep();
  const btScalar dt = static_cast<btScalar>(raw->timestep());

  // Where the lfd episodes end, so the raw loop resets at the same steps.
  std::vector<char> ends(steps, 0);
  float reward;
  uint32_t flags;
  auto run_lfd = [&](bool record) {
    uint64_t seed = 1;
    check(lfd_env_reset(env, seed, obs.data()), "reset");
    const double t0 = now();
    for (int i = 0; i < steps; ++i) {
      check(lfd_env_step(env, &actions[static_cast<size_t>(i) * na], obs.data(), &reward, &flags),
            "step");
      if (flags != 0) {
        if (record) ends[i] = 1;
        check(lfd_env_reset(env, ++seed, obs.data()), "reset");
      }
    }
    return now() - t0;
  };
  auto run_raw = [&] {
    uint64_t seed = 1;
    raw->reset(seed, obs.data());
    const double t0 = now();
    for (int i = 0; i < steps; ++i) {
      const float* a = &actions[static_cast<size_t>(i) * na];
      btDiscreteDynamicsWorld* world = raw->world();
      for (int k = 0; k < res.substeps; ++k) {
        raw->drive(a);
        world->stepSimulation(dt, 0, dt);
      }
      if (ends[i]) raw->reset(++seed, obs.data());
    }
    return now() - t0;
  };
  // An untimed pass finds where the lfd episodes end, so the raw loop
  // resets at the same steps; then the rounds alternate which goes first.
  run_lfd(true);
  double best_lfd = 1e30, best_raw = 1e30;
  std::vector<double> ratios;
  for (int r = 0; r < rounds; ++r) {
    double lfd_time, raw_time;
    if (r % 2 == 0) {
      lfd_time = run_lfd(false);
      raw_time = run_raw();
    } else {
      raw_time = run_raw();
      lfd_time = run_lfd(false);
    }
    best_lfd = std::min(best_lfd, lfd_time);
    best_raw = std::min(best_raw, raw_time);
    ratios.push_back(raw_time / lfd_time);
  }
  std::sort(ratios.begin(), ratios.end());
  res.median_ratio = ratios[ratios.size() / 2];
  check(lfd_env_destroy(env), "destroy");
  res.lfd_sps = steps / best_lfd;
  res.raw_sps = steps / best_raw;
  return res;
}

}  // namespace

int bench_main(int argc, char** argv) {
  // Short rounds, many of them, lfd and raw alternating: on a shared
  // machine the median of the per-round ratios is the steadier number.
  int steps = 5000, rounds = 21;
  std::vector<std::string> tasks = {"cartpole", "push"};
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--steps") == 0)
      steps = std::atoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--rounds") == 0)
      rounds = std::atoi(argv[i + 1]);
  }
  std::printf(
      "| task | stepSimulation calls x dt per step | lfd_env_step steps/s | raw loop steps/s | "
      "ratio (best rounds) | ratio (median round) |\n|---|---|---|---|---|---|\n");
  for (const std::string& task : tasks) {
    const Result r = run(task, steps, rounds);
    std::printf("| bullet:%s | %d x %g s | %.0f | %.0f | %.3f | %.3f |\n", task.c_str(), r.substeps,
                r.timestep, r.lfd_sps, r.raw_sps, r.lfd_sps / r.raw_sps, r.median_ratio);
  }
  return 0;
}
