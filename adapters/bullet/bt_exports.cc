// The exported calls of liblfd_bullet.so (lfd_bullet.h) and its lfd_adapter
// entry.
#include "lfd/lfd_bullet.h"

#include <memory>
#include <string>

#include "adapter_entry.h"
#include "adapter_env.h"
#include "adapter_error.h"
#include "adapter_options.h"
#include "adapter_recorder.h"
#include "attached_env.h"
#include "bt_recorder.h"
#include "bt_tasks.h"

namespace lfd_bullet {

std::vector<lfd_adapter::TaskEntry> tasks() {
  using lfd_adapter::Options;
  return {
      {"cartpole",
       [](Options& o) -> std::unique_ptr<lfd_adapter::AdapterEnv> {
         return make_cartpole(o, false);
       }},
      {"cartpole_swingup",
       [](Options& o) -> std::unique_ptr<lfd_adapter::AdapterEnv> {
         return make_cartpole(o, true);
       }},
      {"reacher",
       [](Options& o) -> std::unique_ptr<lfd_adapter::AdapterEnv> { return make_reacher(o); }},
      {"push", [](Options& o) -> std::unique_ptr<lfd_adapter::AdapterEnv> { return make_push(o); }},
  };
}

std::unique_ptr<BtTask> make_task(const std::string& name, lfd_adapter::Options& opts) {
  std::unique_ptr<lfd_adapter::AdapterEnv> env =
      lfd_adapter::create_task(tasks(), "bullet", name, opts);
  return std::unique_ptr<BtTask>(static_cast<BtTask*>(env.release()));
}

namespace {

// The host's world behind a void*. Every Bullet world derives from
// btDynamicsWorld by single inheritance, so the pointer converts as is; only
// the discrete (rigid-body) family (discrete, soft-rigid, multibody, soft-
// and deformable-multibody) can be stepped and inspected the way the
// attached env and the recorder do.
btDiscreteDynamicsWorld* as_world(void* world) {
  if (world == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'world' is NULL");
  const int type = static_cast<btDynamicsWorld*>(world)->getWorldType();
  if (type != BT_DISCRETE_DYNAMICS_WORLD && type != BT_SOFT_RIGID_DYNAMICS_WORLD &&
      type != BT_SOFT_MULTIBODY_DYNAMICS_WORLD && type != BT_DEFORMABLE_MULTIBODY_DYNAMICS_WORLD)
    lfd_adapter::raise(LFD_E_INVALID_ARGUMENT,
                       "argument 'world' is a Bullet world of type %d; expected a "
                       "btDiscreteDynamicsWorld or btMultiBodyDynamicsWorld",
                       type);
  return static_cast<btDiscreteDynamicsWorld*>(static_cast<btDynamicsWorld*>(world));
}

}  // namespace

}  // namespace lfd_bullet

LFD_DEFINE_ADAPTER_ENTRY("bullet", lfd_bullet::tasks)

extern "C" {

LFD_BULLET_API lfd_status lfd_bullet_env_create(const char* task, const lfd_config* cfg,
                                                lfd_env** out) {
  return lfd_adapter::exported("lfd_bullet_env_create", [&] {
    if (task == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'task' is NULL");
    if (out == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'out' is NULL");
    lfd_adapter::Options opts = lfd_adapter::Options::from_config(cfg);
    // "push?reward=dense&horizon=50": the keys after '?' win over cfg's.
    std::string name = task;
    const size_t q = name.find('?');
    if (q != std::string::npos) {
      const std::string query = name.substr(q + 1);
      name.resize(q);
      size_t start = 0;
      while (start <= query.size()) {
        size_t end = query.find_first_of("&;", start);
        if (end == std::string::npos) end = query.size();
        const std::string pair = query.substr(start, end - start);
        if (!pair.empty()) {
          const size_t eq = pair.find('=');
          if (eq == std::string::npos || eq == 0)
            lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "task '%s': option '%s' is not key=value",
                               task, pair.c_str());
          opts.set(pair.substr(0, eq), pair.substr(eq + 1));
        }
        start = end + 1;
      }
    }
    lfd_adapter::make_env_handle(
        lfd_adapter::create_task(lfd_bullet::tasks(), "bullet", name, opts), out);
  });
}

LFD_BULLET_API lfd_status lfd_bullet_env_attach(void* world, const char* mapping,
                                                const lfd_config* cfg, lfd_env** out) {
  return lfd_adapter::exported("lfd_bullet_env_attach", [&] {
    btDiscreteDynamicsWorld* w = lfd_bullet::as_world(world);
    if (mapping == nullptr)
      lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'mapping' is NULL");
    if (out == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'out' is NULL");
    lfd_adapter::Options opts = lfd_adapter::Options::from_config(cfg);
    opts.set_owner("bullet:attached");
    std::unique_ptr<lfd_adapter::AdapterEnv> env = lfd_bullet::make_attached_env(w, mapping, opts);
    opts.finish();
    lfd_adapter::make_env_handle(std::move(env), out);
  });
}

LFD_BULLET_API lfd_status lfd_bullet_env_set_goal(lfd_env* env, const char* name,
                                                  const double* values, uint32_t n,
                                                  float* obs_out) {
  return lfd_adapter::exported("lfd_bullet_env_set_goal", [&] {
    lfd_adapter::set_env_goal(env, "lfd_bullet_env_attach", name, values, n, obs_out);
  });
}

LFD_BULLET_API lfd_status lfd_bullet_recorder_create(void* world, const char* mapping,
                                                     const lfd_config* cfg, lfd_dataset* ds,
                                                     lfd_bullet_recorder** out) {
  return lfd_adapter::exported("lfd_bullet_recorder_create", [&] {
    btDiscreteDynamicsWorld* w = lfd_bullet::as_world(world);
    if (mapping == nullptr)
      lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'mapping' is NULL");
    if (out == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'out' is NULL");
    lfd_adapter::Options opts = lfd_adapter::Options::from_config(cfg);
    opts.set_owner("bullet recorder");
    std::unique_ptr<lfd_adapter::Recorder> rec = lfd_bullet::make_recorder(w, mapping, opts, ds);
    opts.finish();
    *out = static_cast<lfd_bullet_recorder*>(lfd_adapter::add_recorder(std::move(rec), 'B'));
  });
}

LFD_BULLET_API lfd_status lfd_bullet_recorder_begin(lfd_bullet_recorder* rec,
                                                    int32_t quality_level) {
  return lfd_adapter::exported("lfd_bullet_recorder_begin", [&] {
    lfd_adapter::RecorderUse(rec)->begin(quality_level);
  });
}

LFD_BULLET_API lfd_status lfd_bullet_recorder_step(lfd_bullet_recorder* rec, const float* act,
                                                   float* reward_out, uint32_t* end_flags_out) {
  return lfd_adapter::exported("lfd_bullet_recorder_step", [&] {
    lfd_adapter::RecorderUse(rec)->step(act, reward_out, end_flags_out);
  });
}

LFD_BULLET_API lfd_status lfd_bullet_recorder_end(lfd_bullet_recorder* rec,
                                                  uint32_t end_flags) {
  return lfd_adapter::exported("lfd_bullet_recorder_end",
                               [&] { lfd_adapter::RecorderUse(rec)->end(end_flags); });
}

LFD_BULLET_API lfd_status lfd_bullet_recorder_set_goal(lfd_bullet_recorder* rec,
                                                       const char* name, const double* values,
                                                       uint32_t n) {
  return lfd_adapter::exported("lfd_bullet_recorder_set_goal", [&] {
    lfd_adapter::RecorderUse(rec)->set_goal(name, values, n);
  });
}

LFD_BULLET_API lfd_status lfd_bullet_recorder_destroy(lfd_bullet_recorder* rec) {
  return lfd_adapter::exported("lfd_bullet_recorder_destroy",
                               [&] { lfd_adapter::destroy_recorder(rec); });
}

}  // extern "C"
