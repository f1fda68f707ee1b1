// The base of every MuJoCo env: owns or borrows a model and data, runs the
// guarded physics (frame skip, NaN / blow-up / MuJoCo auto-reset detection,
// state get/set), and leaves to the task the hooks that differ: initial
// state, how the action drives the model, the observation, and the reward,
// termination and success.
//
// Contract between the adapter's machinery (mj_env.cc, mj_guard.*,
// mapping.*, exports) and its tasks (locomotion.*, goal_tasks.*). Keep it
// stable: several files implement it.
#ifndef LFD_ADAPTERS_MUJOCO_MJ_ENV_H_
#define LFD_ADAPTERS_MUJOCO_MJ_ENV_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adapter_env.h"
#include "adapter_options.h"
#include "adapter_rng.h"

namespace lfd_mujoco {

class Renderer;

// Loads one of the task suite's models, embedded in the library at build
// time from adapters/mujoco/models/<file> (so tasks need no files at run
// time), guarded: LFD_E_NOT_FOUND for an unknown file, LFD_E_FORMAT with
// MuJoCo's message. The caller owns the result (mj_deleteModel).
mjModel* load_embedded_model(const std::string& file);

// Loads an MJCF file from disk, guarded: LFD_E_IO when it cannot be read,
// LFD_E_FORMAT with MuJoCo's message when MuJoCo refuses it.
mjModel* load_model_file(const std::string& path);

class MjEnv : public lfd_adapter::AdapterEnv {
 public:
  ~MjEnv() override;  // frees model and data only when owned

  const lfd_adapter::EnvShape& shape() const final { return shape_; }
  // mj_resetData, on_reset(rng), mj_forward, observe. Guarded.
  void reset(uint64_t seed, float* obs) final;
  // apply_action, mj_step x frame_skip (guarded), then: if the state is
  // non-finite or beyond kBlowUp, or MuJoCo reset it on bad qacc (its
  // warning counter moved), flags = LFD_END_TRUNCATED | LFD_END_SIM_FAILURE,
  // reward 0, and obs is the (finite) observation of the reset state;
  // otherwise evaluate() and observe().
  void step(const float* act, float* obs, float* reward, uint32_t* end_flags) final;
  // State: time, qpos, qvel, act, mocap_pos, mocap_quat, then the task's
  // extra state (goal, step counter, ...). state_dim is set by init_shape.
  void get_state(double* state) final;
  void set_state(const double* state, float* obs) final;
  // MuJoCo's renderer on the env's own GL context, both made on the first
  // call (mj_render.h). Reads the model and data only.
  void render(uint32_t width, uint32_t height, const char* camera, uint8_t* rgb) final;

  // For tools and benchmarks (a raw loop on the same model, same skip).
  const mjModel* model() const { return m_; }
  int frame_skip() const { return frame_skip_; }

 protected:
  // Takes the model (and data: NULL = make one). owns: free both at the end.
  MjEnv(mjModel* m, mjData* d, bool owns, int frame_skip);

  // The constructor of a task fills shape_ (name, obs_dim, act_dim, low,
  // high, horizon, fields, has_expert) and then calls init_shape(), which
  // sets shape_.state_dim and checks the rest.
  void init_shape();

  // ---- task hooks ----
  // After mj_resetData: set the initial qpos/qvel (with noise from rng),
  // sample goals. mj_forward runs after it.
  virtual void on_reset(lfd_adapter::Rng& rng) = 0;
  // Writes the action into the model (default: ctrl[i] = act[i], i < nu).
  virtual void apply_action(const float* act);
  // Called after apply_action, before the physics steps (snapshots such as
  // the torso position for a velocity reward).
  virtual void before_physics() {}
  // After the physics steps of a normal transition.
  virtual void evaluate(const float* act, float* reward, uint32_t* end_flags) = 0;
  virtual void observe(float* obs) = 0;
  // Task state beyond the physics (goal position, episode step counter).
  virtual uint32_t extra_state_dim() const { return 0; }
  virtual void get_extra_state(double* out) const {}
  virtual void set_extra_state(const double* in) {}
  // Throws for extra state set_extra_state would refuse; called by
  // set_state before anything changes.
  virtual void check_extra_state(const double* in) const {}

  // Guarded mj_forward (for set_state and tasks that need derived
  // quantities mid-hook).
  void forward();
  // True when every qpos, qvel and act value is finite and within kBlowUp
  // (what step() checks after the physics).
  bool state_ok() const;
  // Seconds of simulated time per env step.
  double dt() const { return m_->opt.timestep * frame_skip_; }
  // Steps taken in the current episode (reset sets 0; step adds 1 before
  // calling evaluate; set_state restores it from the task's extra state if
  // the task keeps it there).
  uint32_t steps_ = 0;

  lfd_adapter::EnvShape shape_;
  mjModel* m_;
  mjData* d_;
  int frame_skip_;

 private:
  bool owns_;
  bool made_data_ = false;  // d was NULL: the data is ours whatever owns_ says
  std::vector<int> warning_before_;
  std::unique_ptr<Renderer> renderer_;  // made by the first render()
};

// Largest |qpos|, |qvel| a normal state may have.
constexpr double kBlowUp = 1e6;

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_MJ_ENV_H_
