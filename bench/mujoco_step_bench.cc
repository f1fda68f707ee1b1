// Step rate of the MuJoCo adapter against raw mj_step on the same model
// with the same frame skip and the same controls (DESIGN §6: ratios in one
// run on this machine).
//
//   mujoco_step_bench [seconds_per_case=1.5] [task ...]   (default: hopper ant)
//
// For each task: (a) lfd_env_step through liblfd's public API
// (lfd_env_create("mujoco:<task>") loads liblfd_mujoco.so), with a fixed
// random action stream and resets at episode ends; (b) a plain C loop on a
// copy of the task's own mjModel: write ctrl, mj_step frame_skip times, with
// mj_resetData + (a)'s initial state + mj_forward where (a) reset, so
// both simulate the same trajectories; (c) the ratio
// (a)/(b) in env steps per second. Prints a markdown table, then how to run
// mujoco-testspeed (Debian libmujoco-samples) on the same XML, which is
// written to a temp file.
#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "adapter_error.h"
#include "adapter_options.h"
#include "embedded_models.h"
#include "lfd/lfd.h"
#include "mj_env.h"
#include "mj_tasks.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Result {
  std::string task;
  int frame_skip = 0;
  double lfd_sps = 0, raw_sps = 0;
  long steps = 0, resets = 0;
  bool same_trajectory = true;  // (b) ended each round in (a)'s state
  std::string xml_path;
};

// Fixed action stream: uniform in the bounds (or [-1, 1]).
std::vector<float> action_stream(uint32_t act_dim, const float* lo, const float* hi, size_t n) {
  std::vector<float> a(n * act_dim);
  uint64_t s = 0x9e3779b97f4a7c15ull;
  for (size_t i = 0; i < a.size(); ++i) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    const double u = static_cast<double>(s >> 11) * 0x1.0p-53;
    const uint32_t k = static_cast<uint32_t>(i % act_dim);
    a[i] = static_cast<float>(lo[k] + (hi[k] - lo[k]) * u);
  }
  return a;
}

bool run(const std::string& task, double seconds, Result* out) {
  out->task = task;
  // The task's own model and frame skip, from the adapter's classes.
  std::unique_ptr<lfd_adapter::AdapterEnv> direct;
  try {
    std::vector<lfd_adapter::TaskEntry> tasks = lfd_mujoco::locomotion_tasks();
    for (auto& t : lfd_mujoco::goal_tasks()) tasks.push_back(std::move(t));
    lfd_adapter::Options opts;
    direct = lfd_adapter::create_task(tasks, "mujoco", task, opts);
  } catch (const lfd_adapter::AdapterError& e) {
    std::fprintf(stderr, "skip %s: %s\n", task.c_str(), e.what());
    return false;
  }
  auto* mj = dynamic_cast<lfd_mujoco::MjEnv*>(direct.get());
  if (mj == nullptr) return false;
  out->frame_skip = mj->frame_skip();

  lfd_env* env = nullptr;
  if (lfd_env_create(("mujoco:" + task).c_str(), nullptr, &env) != LFD_OK) {
    std::fprintf(stderr, "skip %s: %s\n", task.c_str(), lfd_last_error());
    return false;
  }
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  lfd_env_info(env, &info);
  std::vector<float> lo(info.act_dim, -1.0f), hi(info.act_dim, 1.0f);
  if (info.has_bounds) lfd_env_action_bounds(env, lo.data(), hi.data());
  const size_t kStream = 4096;
  const std::vector<float> acts = action_stream(info.act_dim, lo.data(), hi.data(), kStream);
  std::vector<float> obs(info.obs_dim);
  float reward = 0;
  uint32_t flags = 0;

  // (a) and (b) in alternating rounds of kChunk env steps, so a change in
  // the machine's load hits both alike. (b) replays (a)'s actions and
  // resets step for step.
  mjModel* m = mj_copyModel(nullptr, mj->model());
  mjData* d = mj_makeData(m);
  const int fs = out->frame_skip;
  const int nu = m->nu < static_cast<int>(info.act_dim) ? m->nu : static_cast<int>(info.act_dim);
  const long kChunk = 1000;
  std::vector<long> reset_at;  // env steps (of this round) before which (a) reset
  reset_at.reserve(kChunk);
  // The state (a) starts each episode from (its reset noise included), so
  // (b) simulates the very same trajectories.
  std::vector<double> states;
  std::vector<double> state(info.state_dim);
  const bool same_start = info.state_dim > 0;
  auto load_state = [&](const double* s) {
    mj_resetData(m, d);
    if (same_start) {
      d->time = s[0];
      for (int j = 0; j < m->nq; ++j) d->qpos[j] = s[1 + j];
      for (int j = 0; j < m->nv; ++j) d->qvel[j] = s[1 + m->nq + j];
      for (int j = 0; j < m->na; ++j) d->act[j] = s[1 + m->nq + m->nv + j];
    }
    mj_forward(m, d);
    // mj_forward normalizes quaternions in qpos; normalizing (a)'s already
    // normalized ones again can move them by an ulp. Keep (a)'s exactly.
    if (same_start)
      for (int j = 0; j < m->nq; ++j) d->qpos[j] = s[1 + j];
  };
  lfd_env_reset(env, 1, obs.data());
  if (same_start) lfd_env_get_state(env, state.data());
  load_state(state.data());
  uint64_t seed = 1;
  long n = 0;
  double t_lfd = 0, t_raw = 0;
  while (t_lfd < seconds) {
    reset_at.clear();
    states.clear();
    auto t0 = Clock::now();
    for (long k = 0; k < kChunk; ++k) {
      const float* a = &acts[((n + k) % kStream) * info.act_dim];
      if (lfd_env_step(env, a, obs.data(), &reward, &flags) != LFD_OK) {
        std::fprintf(stderr, "%s: lfd_env_step: %s\n", task.c_str(), lfd_last_error());
        lfd_env_destroy(env);
        return false;
      }
      if (flags != 0) {
        reset_at.push_back(k + 1);
        lfd_env_reset(env, ++seed, obs.data());
        if (same_start) {
          lfd_env_get_state(env, state.data());
          states.insert(states.end(), state.begin(), state.end());
        }
      }
    }
    t_lfd += std::chrono::duration<double>(Clock::now() - t0).count();
    size_t next = 0;
    t0 = Clock::now();
    for (long k = 0; k < kChunk; ++k) {
      const float* a = &acts[((n + k) % kStream) * info.act_dim];
      for (int j = 0; j < nu; ++j) d->ctrl[j] = a[j];
      for (int j = 0; j < fs; ++j) mj_step(m, d);
      if (next < reset_at.size() && reset_at[next] == k + 1) {
        load_state(same_start ? &states[next * info.state_dim] : nullptr);
        ++next;
      }
    }
    t_raw += std::chrono::duration<double>(Clock::now() - t0).count();
    if (same_start && lfd_env_get_state(env, state.data()) == LFD_OK) {
      for (int j = 0; j < m->nq; ++j)
        if (state[1 + j] != d->qpos[j]) out->same_trajectory = false;
    }
    out->resets += static_cast<long>(reset_at.size());
    n += kChunk;
  }
  out->lfd_sps = n / t_lfd;
  out->raw_sps = n / t_raw;
  out->steps = n;
  lfd_env_destroy(env);
  mj_deleteData(d);
  mj_deleteModel(m);

  // The XML for mujoco-testspeed.
  const std::string file = task == "halfcheetah" ? "half_cheetah.xml" : task + ".xml";
  if (lfd_mujoco::find_embedded_model(file) != nullptr) {
    out->xml_path = "/tmp/lfd_bench_" + file;
    std::ofstream(out->xml_path) << lfd_mujoco::embedded_model_text(file);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = argc > 1 ? std::atof(argv[1]) : 1.5;
  if (!(seconds > 0)) seconds = 1.5;
  std::vector<std::string> tasks;
  for (int i = 2; i < argc; ++i) tasks.emplace_back(argv[i]);
  if (tasks.empty()) tasks = {"hopper", "ant"};

  std::vector<Result> results;
  for (const std::string& t : tasks) {
    Result r;
    if (run(t, seconds, &r)) results.push_back(r);
  }
  std::printf("| task | frame_skip | lfd_env_step (env steps/s) | raw mj_step loop (env steps/s) "
              "| ratio | env steps | resets | same trajectory |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Result& r : results)
    std::printf("| mujoco:%s | %d | %.0f | %.0f | %.3f | %ld | %ld | %s |\n", r.task.c_str(),
                r.frame_skip, r.lfd_sps, r.raw_sps, r.lfd_sps / r.raw_sps, r.steps, r.resets,
                r.same_trajectory ? "yes" : "no");
  std::printf("\nTarget: ratio >= 0.95. Raw mj_step/s = env steps/s x frame_skip.\n");
  std::printf("\nmujoco-testspeed (Debian package libmujoco-samples; apt-get install "
              "libmujoco-samples) on the same XML, for a third reference (it reports MuJoCo "
              "steps/s; divide by frame_skip to compare with the env steps/s above; its control "
              "noise differs from the action stream used here):\n");
  for (const Result& r : results)
    if (!r.xml_path.empty())
      std::printf("  mujoco-testspeed %s %ld 1 0.01\n", r.xml_path.c_str(),
                  r.steps * r.frame_skip);
  return results.empty() ? 1 : 0;
}
