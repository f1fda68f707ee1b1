// Where the committed expert snapshots live and how a task maps to its file.
// An expert file is the PPO policy `lfd expert train` saved for a task, named
// after the task without options ("mujoco:hopper?reward=sparse_progress" ->
// "mujoco_hopper.lfdp"; reward variants share the dense-reward expert), with
// "@STEPS" before the extension for the earlier snapshots it kept.
#ifndef LFD_SDK_CLI_EXPERTS_H_
#define LFD_SDK_CLI_EXPERTS_H_

#include <cstdint>
#include <string>

namespace lfd::cli {

// $LFD_EXPERTS_DIR if set; else ../share/lfd/experts relative to this
// executable (an install's; in a build tree, a link to the checkout's
// experts/), so a moved install keeps its experts.
std::string default_experts_dir();

// "mujoco:hopper?x=1" -> "mujoco_hopper.lfdp"; at_steps > 0 ->
// "mujoco_hopper@200000.lfdp".
std::string expert_file_name(const std::string& env_spec, uint64_t at_steps = 0);

// dir/expert_file_name(...) if that file exists, else "".
std::string find_expert(const std::string& dir, const std::string& env_spec,
                        uint64_t at_steps = 0);

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_EXPERTS_H_
