// The adapter's exported calls: the lfd_mujoco_* functions of
// include/lfd/lfd_mujoco.h and the lfd_adapter entry the core's loader uses.
// Every body runs inside lfd_adapter::exported (exceptions become a status
// and an lfd_last_error() message).
#include <memory>
#include <string>
#include <vector>

#include "adapter_entry.h"
#include "adapter_env.h"
#include "adapter_error.h"
#include "adapter_options.h"
#include "attach.h"
#include "file_env.h"
#include "lfd/lfd_mujoco.h"
#include "recorder.h"
#include "mj_tasks.h"

namespace lfd_mujoco {
namespace {

using lfd_adapter::Options;
using lfd_adapter::raise;

std::vector<lfd_adapter::TaskEntry> all_tasks() {
  std::vector<lfd_adapter::TaskEntry> tasks = locomotion_tasks();
  for (lfd_adapter::TaskEntry& t : goal_tasks()) tasks.push_back(std::move(t));
  return tasks;
}

const std::vector<lfd_adapter::TaskEntry>& task_table() {
  static const auto* tasks = new std::vector<lfd_adapter::TaskEntry>(all_tasks());
  return *tasks;
}

// "hopper?reward=dense&horizon=500": the task name, and its options set
// over those of cfg (the spec's win, as in lfd_env_create).
std::string split_spec(const std::string& spec, Options* opts) {
  const size_t q = spec.find('?');
  if (q == std::string::npos) return spec;
  size_t p = q + 1;
  while (p < spec.size()) {
    size_t amp = spec.find('&', p);
    if (amp == std::string::npos) amp = spec.size();
    const std::string kv = spec.substr(p, amp - p);
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      raise(LFD_E_INVALID_ARGUMENT, "option '%s' in '%s' is not key=value", kv.c_str(),
            spec.c_str());
    opts->set(kv.substr(0, eq), kv.substr(eq + 1));
    p = amp + 1;
  }
  return spec.substr(0, q);
}

void need(const void* p, const char* name) {
  if (p == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument '%s' is NULL", name);
}

}  // namespace
}  // namespace lfd_mujoco

using lfd_adapter::exported;
using lfd_adapter::Options;
using lfd_adapter::RecorderUse;
using namespace lfd_mujoco;  // NOLINT: the exported bodies only

extern "C" {

LFD_MUJOCO_API lfd_status lfd_mujoco_env_create(const char* task, const lfd_config* cfg,
                                                lfd_env** out) {
  return exported("lfd_mujoco_env_create", [&] {
    need(task, "task");
    need(out, "out");
    Options opts = Options::from_config(cfg);
    const std::string name = split_spec(task, &opts);
    std::unique_ptr<lfd_adapter::AdapterEnv> env =
        lfd_adapter::create_task(task_table(), "mujoco", name, opts);
    lfd_adapter::make_env_handle(std::move(env), out);
  });
}

LFD_MUJOCO_API lfd_status lfd_mujoco_env_create_from_file(const char* mjcf_path,
                                                          const char* mapping,
                                                          const lfd_config* cfg,
                                                          lfd_env** out) {
  return exported("lfd_mujoco_env_create_from_file", [&] {
    need(mjcf_path, "mjcf_path");
    need(mapping, "mapping");
    need(out, "out");
    Options opts = Options::from_config(cfg);
    opts.set_owner(file_env_name(mjcf_path));
    std::unique_ptr<MappedEnv> env = make_file_env(mjcf_path, mapping, opts);
    opts.finish();
    lfd_adapter::make_env_handle(std::move(env), out);
  });
}

LFD_MUJOCO_API lfd_status lfd_mujoco_env_attach(struct mjModel_* model, struct mjData_* data,
                                                const char* mapping, const lfd_config* cfg,
                                                lfd_env** out) {
  return exported("lfd_mujoco_env_attach", [&] {
    need(model, "model");
    need(data, "data");
    need(mapping, "mapping");
    need(out, "out");
    Options opts = Options::from_config(cfg);
    opts.set_owner("mujoco:attached");
    std::unique_ptr<MappedEnv> env = make_attached_env(model, data, mapping, opts);
    opts.finish();
    lfd_adapter::make_env_handle(std::move(env), out);
  });
}

LFD_MUJOCO_API lfd_status lfd_mujoco_env_set_goal(lfd_env* env, const char* name,
                                                  const double* values, uint32_t n,
                                                  float* obs_out) {
  return exported("lfd_mujoco_env_set_goal", [&] {
    lfd_adapter::set_env_goal(env, "lfd_mujoco_env_attach or lfd_mujoco_env_create_from_file",
                              name, values, n, obs_out);
  });
}

LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_create(const struct mjModel_* model,
                                                     struct mjData_* data, const char* mapping,
                                                     const lfd_config* cfg, lfd_dataset* ds,
                                                     lfd_mujoco_recorder** out) {
  return exported("lfd_mujoco_recorder_create", [&] {
    need(model, "model");
    need(data, "data");
    need(mapping, "mapping");
    need(out, "out");
    Options opts = Options::from_config(cfg);
    opts.set_owner("mujoco recorder");
    std::unique_ptr<lfd_adapter::Recorder> rec = make_recorder(model, data, mapping, opts, ds);
    opts.finish();
    *out = static_cast<lfd_mujoco_recorder*>(lfd_adapter::add_recorder(std::move(rec), 'M'));
  });
}

LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_begin(lfd_mujoco_recorder* rec,
                                                    int32_t quality_level) {
  return exported("lfd_mujoco_recorder_begin", [&] { RecorderUse(rec)->begin(quality_level); });
}

LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_step(lfd_mujoco_recorder* rec, const float* act,
                                                   float* reward_out, uint32_t* end_flags_out) {
  return exported("lfd_mujoco_recorder_step",
                  [&] { RecorderUse(rec)->step(act, reward_out, end_flags_out); });
}

LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_end(lfd_mujoco_recorder* rec,
                                                  uint32_t end_flags) {
  return exported("lfd_mujoco_recorder_end", [&] { RecorderUse(rec)->end(end_flags); });
}

LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_set_goal(lfd_mujoco_recorder* rec,
                                                       const char* name, const double* values,
                                                       uint32_t n) {
  return exported("lfd_mujoco_recorder_set_goal",
                  [&] { RecorderUse(rec)->set_goal(name, values, n); });
}

LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_destroy(lfd_mujoco_recorder* rec) {
  return exported("lfd_mujoco_recorder_destroy", [&] { lfd_adapter::destroy_recorder(rec); });
}

}  // extern "C"

LFD_DEFINE_ADAPTER_ENTRY("mujoco", lfd_mujoco::all_tasks)
