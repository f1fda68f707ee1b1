// Manipulation goal tasks in the style of the Gymnasium-Robotics Fetch
// tasks: a position-controlled two-finger gripper above a table (reach,
// push, pick_and_place). See docs/envs/mujoco_goal.md.
#ifndef LFD_ADAPTERS_MUJOCO_GOAL_TASKS_H_
#define LFD_ADAPTERS_MUJOCO_GOAL_TASKS_H_

#include <vector>

#include "adapter_entry.h"

namespace lfd_mujoco {

// Declared in tasks.h too; repeated here so goal_tasks.cc's users need only
// this header.
std::vector<lfd_adapter::TaskEntry> goal_tasks();

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_GOAL_TASKS_H_
