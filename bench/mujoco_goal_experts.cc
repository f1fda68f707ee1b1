// Success rates of the scripted controllers of the MuJoCo goal tasks
// (mujoco:reach, mujoco:push, mujoco:pick_and_place) under Gaussian action
// noise, printed as a markdown table (docs/envs/mujoco_goal.md quotes it).
//
//   build/<dir>/bench/mujoco_goal_experts [episodes=100] [first_seed=0]
//
// Episode i is reset with seed first_seed + i. The noise is added to the
// expert's action (std as a fraction of half the action range, which is 1
// here, as lfd_record defines it) and the sum clipped to [-1, 1]; the noise
// of episode i comes from its own generator seeded with i, so every cell is
// reproducible. The last column is a uniform random policy.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "adapter_entry.h"
#include "adapter_env.h"
#include "adapter_error.h"
#include "adapter_options.h"
#include "adapter_rng.h"
#include "goal_tasks.h"

namespace {

struct Cell {
  int wins = 0;
  int episodes = 0;
  double final_distance = 0;  // mean over episodes
  double mean_return = 0;     // sparse reward summed over the episode, mean
};

// noise < 0: uniform random actions instead of the expert.
Cell run(lfd_adapter::AdapterEnv& env, double noise, int episodes, uint64_t first_seed) {
  const auto& shape = env.shape();
  uint32_t desired = 0, achieved = 0;
  for (const auto& f : shape.fields) {
    if (f.name == "desired_goal") desired = f.offset;
    if (f.name == "achieved_goal") achieved = f.offset;
  }
  std::vector<float> obs(shape.obs_dim), act(shape.act_dim);
  Cell c;
  for (int e = 0; e < episodes; ++e) {
    lfd_adapter::Rng rng(static_cast<uint64_t>(e) + 77);
    env.reset(first_seed + static_cast<uint64_t>(e), obs.data());
    uint32_t flags = 0;
    while (flags == 0) {
      if (noise < 0) {
        for (float& a : act) a = static_cast<float>(rng.uniform(-1.0, 1.0));
      } else {
        env.expert_act(obs.data(), act.data());
        for (float& a : act) {
          a += static_cast<float>(noise * rng.normal());
          a = std::fmax(-1.0f, std::fmin(1.0f, a));
        }
      }
      float r = 0;
      env.step(act.data(), obs.data(), &r, &flags);
      c.mean_return += static_cast<double>(r) / episodes;
    }
    c.wins += (flags & LFD_END_SUCCESS) != 0;
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = static_cast<double>(obs[achieved + k]) - obs[desired + k];
      d2 += d * d;
    }
    c.final_distance += std::sqrt(d2) / episodes;
    ++c.episodes;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const int episodes = argc > 1 ? std::atoi(argv[1]) : 100;
  const uint64_t first_seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 0;
  if (episodes < 1) {
    std::fprintf(stderr, "usage: %s [episodes>=1] [first_seed]\n", argv[0]);
    return 2;
  }
  const double noises[] = {0.0, 0.1, 0.2, 0.5, -1.0};
  std::printf(
      "Scripted controllers, %d episodes per cell (seeds %llu..%llu), 50-step horizon,\n"
      "success = final object (reach: gripper) within 5 cm of the goal.\n"
      "Cells: success rate (mean final distance in cm).\n\n",
      episodes, static_cast<unsigned long long>(first_seed),
      static_cast<unsigned long long>(first_seed + episodes - 1));
  std::printf("| task | noise 0 | noise 0.1 | noise 0.2 | noise 0.5 | random policy |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const auto start = std::chrono::steady_clock::now();
  long steps = 0;
  std::vector<std::string> return_rows;
  try {
    for (const auto& task : lfd_mujoco::goal_tasks()) {
      lfd_adapter::Options opts;
      auto env = lfd_adapter::create_task(lfd_mujoco::goal_tasks(), "mujoco", task.name, opts);
      std::printf("| mujoco:%s |", task.name.c_str());
      std::string returns = "| mujoco:" + task.name + " |";
      for (double noise : noises) {
        const Cell c = run(*env, noise, episodes, first_seed);
        std::printf(" %.0f%% (%.1f) |", 100.0 * c.wins / c.episodes, 100.0 * c.final_distance);
        std::fflush(stdout);
        char cell[32];
        std::snprintf(cell, sizeof(cell), " %.1f |", c.mean_return);
        returns += cell;
        steps += static_cast<long>(c.episodes) * env->shape().horizon;
      }
      std::printf("\n");
      return_rows.push_back(returns);
    }
  } catch (const lfd_adapter::AdapterError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::printf("\nMean return (sparse reward, 50 steps: -50 .. 0):\n\n");
  std::printf("| task | noise 0 | noise 0.1 | noise 0.2 | noise 0.5 | random policy |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const std::string& row : return_rows) std::printf("%s\n", row.c_str());
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\n%ld env steps in %.1f s (%.0f steps/s, 20 MuJoCo substeps each).\n", steps, secs,
              steps / secs);
  return 0;
}
