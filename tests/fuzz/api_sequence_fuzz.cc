// libFuzzer target: random sequences of public calls (issue 18). The input is
// read as a program: each byte picks a call, the next bytes its arguments.
// Handles come from small pools per kind that also hold NULL, destroyed and
// forged handles; sizes, indices and floats (NaN and infinities included)
// come from the input. A callback env re-enters the library from its reset
// and step (stepping another env of the pool, even destroying it). Whatever
// the sequence, no call may crash, abort, leak (LeakSanitizer) or return a
// status outside the header's list; the harness checks the last.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "lfd/lfd.h"

namespace {

struct Input {
  const uint8_t* p;
  size_t n;
  uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  uint32_t small(uint32_t mod) { return mod ? byte() % mod : 0; }
  float number() {
    static const float kSpecial[] = {0.0f, 1.0f, -1.0f, 0.5f, 1e30f, -1e30f, NAN, INFINITY,
                                     -INFINITY, 1e-40f};
    const uint8_t b = byte();
    return b < 200 ? (static_cast<float>(b) - 100.0f) / 50.0f : kSpecial[b % 10];
  }
  bool done() const { return n == 0; }
};

constexpr size_t kPool = 3;
template <typename T>
struct Pool {
  T* h[kPool] = {};
  T* pick(Input& in) {
    const uint32_t k = in.small(kPool + 2);
    if (k < kPool) return h[k];
    if (k == kPool) return nullptr;
    return reinterpret_cast<T*>(uintptr_t{0x0000000300000001ull} + in.byte());  // forged
  }
  T** slot(Input& in) { return &h[in.small(kPool)]; }
};

Pool<lfd_config> g_cfg;
Pool<lfd_env> g_env;
Pool<lfd_dataset> g_ds;
Pool<lfd_learner> g_learner;
Pool<lfd_policy> g_policy;
Pool<lfd_vec_env> g_venv;

void check_status(lfd_status s) {
  if (s < 0 || s > LFD_LIST_END) std::abort();  // a status the header does not list
  if (s != LFD_OK && s != LFD_LIST_END && lfd_last_error()[0] == '\0') std::abort();
}

// The re-entrant callback env: obs_dim 2, act_dim 1 (bounded), horizon 20.
struct Host {
  Input* in = nullptr;
  float x = 0;
};
Host g_host;

int32_t host_reset(uint64_t seed, float* obs, void*) {
  g_host.x = static_cast<float>(seed % 7);
  obs[0] = g_host.x;
  obs[1] = 0;
  if (g_host.in && g_host.in->small(4) == 0) {
    lfd_env* other = g_env.pick(*g_host.in);
    float o[16];
    check_status(lfd_env_reset(other, seed, o));
  }
  return 0;
}
int32_t host_step(const float* act, float* obs, float* reward, uint32_t* flags, void*) {
  g_host.x += act[0];
  obs[0] = g_host.x;
  obs[1] = act[0];
  *reward = -std::fabs(g_host.x);
  *flags = std::fabs(g_host.x) > 5 ? LFD_END_TERMINATED : 0;
  if (g_host.in) {
    const uint32_t what = g_host.in->small(6);
    if (what == 0) {  // step another env from inside this step
      lfd_env* other = g_env.pick(*g_host.in);
      float o[16], r;
      uint32_t f;
      const float a[4] = {0.1f, -0.1f, 0.2f, 0.0f};
      check_status(lfd_env_step(other, a, o, &r, &f));
    } else if (what == 1) {  // destroy one (maybe this env: it must be refused as busy)
      lfd_env** s = g_env.slot(*g_host.in);
      const lfd_status st = lfd_env_destroy(*s);
      check_status(st);
      if (st == LFD_OK) *s = nullptr;
    } else if (what == 2) {
      return 1;  // a failing host step
    }
  }
  return 0;
}
int32_t host_expert(const float* obs, float* act, void*) {
  act[0] = obs[0] > 0 ? -0.5f : 0.5f;
  return 0;
}

lfd_env_callbacks host_callbacks() {
  static const float lo = -1.0f, hi = 1.0f;
  lfd_env_callbacks cb;
  std::memset(&cb, 0, sizeof cb);
  cb.struct_size = sizeof cb;
  cb.obs_dim = 2;
  cb.act_dim = 1;
  cb.action_kind = LFD_SPACE_BOX;
  cb.horizon = 20;
  cb.action_low = &lo;
  cb.action_high = &hi;
  cb.name = "fuzz_host";
  cb.reset = host_reset;
  cb.step = host_step;
  cb.expert_act = host_expert;
  return cb;
}

const char* kSpecs[] = {"builtin:point_reach", "builtin:pendulum",
                        "builtin:mountain_car?actions=continuous", "builtin:point_reach?horizon=5",
                        "builtin:nope", "builtin:point_reach?horizon=x"};
const char* kKeys[] = {"hidden", "steps", "seed", "batch_size", "lr", "loss", "levels", "bogus"};
const char* kValues[] = {"4", "3", "1", "0", "-1", "1e3", "gaussian_nll", "", "none", "4,4",
                         "0.01", "nan", "99999999999999999999"};

template <typename T, typename D>
void destroy_into(T** slot, D destroy) {
  if (*slot && destroy(*slot) == LFD_OK) *slot = nullptr;
}

void run(Input& in) {
  float buf[64], out[64], reward;
  uint32_t flags;
  while (!in.done()) {
    for (float& f : buf) f = 0;
    const uint8_t op = in.byte() % 20;
    switch (op) {
      case 0: {
        lfd_config** s = g_cfg.slot(in);
        if (!*s) check_status(lfd_config_create(s));
        check_status(lfd_config_set(*s, kKeys[in.small(8)], kValues[in.small(13)]));
        break;
      }
      case 1: {
        lfd_env** s = g_env.slot(in);
        if (*s) break;
        if (in.small(3) == 0) {
          lfd_env_callbacks cb = host_callbacks();
          check_status(lfd_env_create_callbacks(&cb, nullptr, s));
        } else {
          check_status(lfd_env_create(kSpecs[in.small(6)], nullptr, s));
        }
        break;
      }
      case 2:
        check_status(lfd_env_reset(g_env.pick(in), in.byte(), out));
        break;
      case 3:
        for (uint32_t i = 0; i < 8; ++i) buf[i] = in.number();
        check_status(lfd_env_step(g_env.pick(in), buf, out, &reward, &flags));
        break;
      case 4: {
        lfd_dataset** s = g_ds.slot(in);
        if (*s) break;
        if (in.small(2))
          check_status(lfd_dataset_create_for_env(g_env.pick(in), s));
        else
          check_status(lfd_dataset_create(in.small(8), in.small(4), s));
        break;
      }
      case 5: {
        lfd_dataset* d = g_ds.pick(in);
        check_status(lfd_dataset_begin_episode(d, static_cast<int32_t>(in.small(4)) - 1));
        for (uint32_t i = 0; i < 8; ++i) buf[i] = in.number();
        check_status(lfd_dataset_add_step(d, buf, buf, in.number()));
        check_status(lfd_dataset_end_episode(d, buf, in.small(16)));
        break;
      }
      case 6: {
        lfd_record_options o = LFD_RECORD_OPTIONS_INIT;
        o.episodes = in.small(3);
        o.noise = in.number();
        o.random_prob = in.small(2) ? 0.0f : 1.0f;
        o.max_steps = in.small(50);
        check_status(lfd_record(g_env.pick(in), g_policy.pick(in), &o, g_ds.pick(in), nullptr,
                                nullptr));
        break;
      }
      case 7: {
        lfd_learner** s = g_learner.slot(in);
        if (*s) break;
        // Offline learners only: an online one trains whole rollouts whatever the budget.
        static const char* algos[] = {"bc", "vins", "sprinql", "dwbc", "nope"};
        check_status(lfd_learner_create(algos[in.small(5)], g_cfg.pick(in), s));
        break;
      }
      case 8:
        check_status(lfd_learner_add_demonstrations(g_learner.pick(in), g_ds.pick(in)));
        break;
      case 9:
        check_status(lfd_learner_set_env(g_learner.pick(in), g_env.pick(in)));
        break;
      case 10:
        // Small budgets only: a default budget (0) could train for long.
        check_status(lfd_learner_train(g_learner.pick(in), 1 + in.small(3), nullptr, nullptr));
        break;
      case 11: {
        lfd_policy** s = g_policy.slot(in);
        if (!*s) check_status(lfd_learner_export_policy(g_learner.pick(in), s));
        break;
      }
      case 12:
        for (uint32_t i = 0; i < 8; ++i) buf[i] = in.number();
        check_status(lfd_policy_act(g_policy.pick(in), buf, out));
        break;
      case 13: {
        lfd_eval_options eo;
        check_status(lfd_eval_options_init(&eo, sizeof eo));
        eo.episodes = in.small(3);
        lfd_eval_result r = LFD_EVAL_RESULT_INIT;
        check_status(lfd_eval(g_policy.pick(in), g_env.pick(in), &eo, &r));
        break;
      }
      case 14: {
        lfd_policy* p = g_policy.pick(in);
        size_t size = 0;
        if (lfd_policy_serialize(p, nullptr, 0, &size) != LFD_OK || size > (1u << 20)) break;
        std::vector<unsigned char> bytes(size);
        check_status(lfd_policy_serialize(p, bytes.data(), bytes.size(), &size));
        if (!bytes.empty()) bytes[in.byte() % bytes.size()] ^= in.byte();
        lfd_policy** s = g_policy.slot(in);
        if (!*s) check_status(lfd_policy_load_memory(bytes.data(), bytes.size(), s));
        break;
      }
      case 15: {
        lfd_vec_env** s = g_venv.slot(in);
        if (!*s) {
          check_status(lfd_vec_env_create(kSpecs[in.small(6)], nullptr, 1 + in.small(3),
                                          in.small(3), s));
        } else if (in.small(2)) {
          check_status(lfd_vec_env_reset(*s, in.byte(), out));
        } else {
          for (uint32_t i = 0; i < 8; ++i) buf[i] = in.number();
          float rew[4];
          uint32_t fl[4];
          check_status(lfd_vec_env_step(*s, buf, out, rew, fl, in.small(2) ? out + 32 : nullptr));
        }
        break;
      }
      case 16: {
        char name[64];
        lfd_episode_info ei = LFD_EPISODE_INFO_INIT;
        check_status(lfd_dataset_episode_at(g_ds.pick(in), in.small(4), &ei));
        check_status(lfd_dataset_field_at(g_ds.pick(in), in.small(3), name, in.small(2) ? 64 : 1,
                                          nullptr, nullptr, nullptr));
        break;
      }
      case 17: {
        double st[32];
        check_status(lfd_env_get_state(g_env.pick(in), st));
        check_status(lfd_env_expert_act(g_env.pick(in), buf, out));
        break;
      }
      case 18:
        switch (in.small(6)) {
          case 0: destroy_into(g_cfg.slot(in), lfd_config_destroy); break;
          case 1: destroy_into(g_env.slot(in), lfd_env_destroy); break;
          case 2: destroy_into(g_ds.slot(in), lfd_dataset_destroy); break;
          case 3: destroy_into(g_learner.slot(in), lfd_learner_destroy); break;
          case 4: destroy_into(g_policy.slot(in), lfd_policy_destroy); break;
          default: destroy_into(g_venv.slot(in), lfd_vec_env_destroy); break;
        }
        break;
      default: {
        // A stale handle: destroy a live one and keep using the old value.
        lfd_policy** s = g_policy.slot(in);
        lfd_policy* stale = *s;
        destroy_into(s, lfd_policy_destroy);
        check_status(lfd_policy_act(stale, buf, out));
        break;
      }
    }
  }
}

void clear_pools() {
  for (size_t i = 0; i < kPool; ++i) {
    destroy_into(&g_venv.h[i], lfd_vec_env_destroy);
    destroy_into(&g_learner.h[i], lfd_learner_destroy);
    destroy_into(&g_policy.h[i], lfd_policy_destroy);
    destroy_into(&g_ds.h[i], lfd_dataset_destroy);
    destroy_into(&g_env.h[i], lfd_env_destroy);
    destroy_into(&g_cfg.h[i], lfd_config_destroy);
    g_venv.h[i] = nullptr;
    g_learner.h[i] = nullptr;
    g_policy.h[i] = nullptr;
    g_ds.h[i] = nullptr;
    g_env.h[i] = nullptr;
    g_cfg.h[i] = nullptr;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4096) return 0;  // long programs add time, not coverage
  Input in{data, size};
  g_host.in = &in;
  run(in);
  g_host.in = nullptr;
  clear_pools();
  return 0;
}
