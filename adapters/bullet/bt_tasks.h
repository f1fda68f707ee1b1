// The task suite of liblfd_bullet and its factory. Each task's physics,
// observation, reward and options are documented in docs/envs/bullet.md.
#ifndef LFD_ADAPTERS_BULLET_BT_TASKS_H_
#define LFD_ADAPTERS_BULLET_BT_TASKS_H_

#include <memory>
#include <string>
#include <vector>

#include "adapter_entry.h"
#include "bt_task.h"

namespace lfd_bullet {

// cartpole.cc
std::unique_ptr<BtTask> make_cartpole(lfd_adapter::Options& opts, bool swingup);
// reacher.cc
std::unique_ptr<BtTask> make_reacher(lfd_adapter::Options& opts);
// push.cc
std::unique_ptr<BtTask> make_push(lfd_adapter::Options& opts);

// "cartpole", "cartpole_swingup", "reacher", "push" (exports.cc).
std::vector<lfd_adapter::TaskEntry> tasks();

// A task by name with the options (runs opts.finish()); LFD_E_NOT_FOUND for
// an unknown name. For the tests and benchmark, which need the BtTask.
std::unique_ptr<BtTask> make_task(const std::string& name, lfd_adapter::Options& opts);

}  // namespace lfd_bullet

#endif  // LFD_ADAPTERS_BULLET_BT_TASKS_H_
