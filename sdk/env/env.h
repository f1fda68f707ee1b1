// The C++ environment interface. Public methods (reset/step/...) hold the
// checks every env needs -- action validation and clipping, NaN detection,
// horizon truncation, step-after-end -- and call the do_* hooks that each
// task implements.
#ifndef LFD_SDK_ENV_ENV_H_
#define LFD_SDK_ENV_ENV_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/space.h"

namespace lfd {

struct EnvSpec {
  std::string name;              // canonical spec, "builtin:point_reach"
  uint32_t obs_dim = 0;
  ActionSpace act_space;
  uint32_t horizon = 0;          // 0 = no limit
  std::vector<ObsField> fields;
  uint32_t state_dim = 0;        // 0 = no get/set state
  bool has_expert = false;
};

struct StepResult {
  float reward = 0.0f;
  uint32_t end_flags = 0;        // LFD_END_*
};

class Env {
 public:
  virtual ~Env() = default;
  const EnvSpec& spec() const { return spec_; }

  // Starts an episode; writes obs_dim floats. Throws lfd::Error.
  void reset(uint64_t seed, float* obs);
  // Validates (LFD_E_NUMERIC / LFD_E_INVALID_ARGUMENT), clips box actions,
  // steps, checks the observation and reward are finite (else ends the
  // episode with LFD_END_TRUNCATED | LFD_END_SIM_FAILURE), and adds
  // LFD_END_TRUNCATED at the horizon. LFD_E_STATE if not reset or ended.
  StepResult step(const float* act, float* obs);
  // The scripted expert (noise-free). LFD_E_UNSUPPORTED when there is none.
  void expert_act(const float* obs, float* act);
  void get_state(double* state);
  void set_state(const double* state, float* obs);

  uint32_t steps_in_episode() const { return t_; }
  // Sets how many steps the current episode has run, so the horizon counts
  // from there: for a caller that restored an episode's state with set_state
  // (which restarts the count unless the task's state holds it) and knows how
  // far in it was. LFD_E_STATE without an active episode,
  // LFD_E_INVALID_ARGUMENT when t is not below the horizon.
  void continue_episode_at(uint32_t t);
  bool episode_active() const { return active_; }
  // An independent copy of this env (same task, its own state, not reset),
  // or nullptr when the env cannot copy itself; online learners copy envs
  // made from a spec by their spec instead. Throws what the copy raised.
  virtual std::unique_ptr<Env> clone() { return nullptr; }
  // Draws the current state as width x height RGB pixels, rows from the top
  // (lfd_env_render, which has checked the arguments). camera: nullptr for
  // the default view. The default throws LFD_E_UNSUPPORTED naming the envs
  // that render; a callback env with a render callback overrides it.
  virtual void render(uint32_t width, uint32_t height, const char* camera, uint8_t* rgb);

 protected:
  explicit Env(EnvSpec spec) : spec_(std::move(spec)) {}
  virtual void do_reset(uint64_t seed, float* obs) = 0;
  // `act` is already validated and clipped.
  virtual StepResult do_step(const float* act, float* obs) = 0;
  virtual void do_expert_act(const float* obs, float* act);
  virtual void do_get_state(double* state);
  virtual void do_set_state(const double* state, float* obs);
  // For do_set_state: a task whose state holds the step counter restores it
  // here (set_state otherwise starts counting the horizon from 0 again).
  void restore_steps_in_episode(uint32_t t) { t_ = t; }
  EnvSpec spec_;

 private:
  bool active_ = false;
  uint32_t t_ = 0;
  std::vector<float> act_buf_;
  bool step_failed_ = false;     // the last step threw: LFD_E_STATE until reset
  bool has_state_ = false;       // reset or set_state has succeeded once
};

// Creates an env from "prefix:name?key=value&..." merged over cfg (the
// spec's keys win). Knows the "builtin" prefix; other prefixes go to the
// adapter loader. Throws LFD_E_NOT_FOUND listing the known tasks,
// LFD_E_CONFIG for unknown keys.
std::unique_ptr<Env> make_env(const std::string& spec, const Config& cfg);

// Names ("builtin:point_reach", ...) of the built-in tasks.
std::vector<std::string> builtin_env_names();
// The built-in names, then "prefix:task" for every task of every adapter
// library that loads.
std::vector<std::string> env_names();
// The option description of a task (lfd_env_describe); the spec's options
// are ignored.
std::string describe_env(const std::string& spec);

}  // namespace lfd

#endif  // LFD_SDK_ENV_ENV_H_
