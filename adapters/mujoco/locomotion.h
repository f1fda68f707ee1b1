// The five Gymnasium-MuJoCo-v4 style locomotion tasks (hopper, walker2d,
// halfcheetah, ant, inverted_double_pendulum) and their reward variants.
// Only locomotion_tasks() (tasks.h) is the interface; the task classes live
// in locomotion.cc.
#ifndef LFD_ADAPTERS_MUJOCO_LOCOMOTION_H_
#define LFD_ADAPTERS_MUJOCO_LOCOMOTION_H_

#include "mj_tasks.h"

#endif  // LFD_ADAPTERS_MUJOCO_LOCOMOTION_H_
