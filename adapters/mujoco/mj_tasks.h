// The MuJoCo task suite, as lfd_adapter task entries (names and creators).
// exports.cc joins these lists into the adapter's table.
#ifndef LFD_ADAPTERS_MUJOCO_MJ_TASKS_H_
#define LFD_ADAPTERS_MUJOCO_MJ_TASKS_H_

#include <vector>

#include "adapter_entry.h"

namespace lfd_mujoco {

// hopper, walker2d, halfcheetah, ant, inverted_double_pendulum (locomotion.cc).
std::vector<lfd_adapter::TaskEntry> locomotion_tasks();
// reach, push, pick_and_place (goal_tasks.cc).
std::vector<lfd_adapter::TaskEntry> goal_tasks();

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_MJ_TASKS_H_
