// The C++ side of an adapter env, and its conversion to the public
// lfd_env_callbacks. An adapter task derives from AdapterEnv; make_env_handle
// (for the adapter's own exported calls) and fill_callbacks (for the
// lfd_adapter entry) hand it to liblfd, which owns it from then on and
// destroys it through the callbacks' destroy. Exceptions thrown by the
// virtual methods become a non-zero callback status with the message passed
// on through lfd_set_error, so the host sees LFD_E_CALLBACK and the
// adapter's own words.
#ifndef LFD_ADAPTERS_COMMON_ADAPTER_ENV_H_
#define LFD_ADAPTERS_COMMON_ADAPTER_ENV_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lfd/lfd.h"

namespace lfd_adapter {

struct Field {
  std::string name;
  uint32_t offset = 0;
  uint32_t size = 0;
};

struct EnvShape {
  std::string name;           // canonical spec: "mujoco:hopper"
  uint32_t obs_dim = 0;
  uint32_t act_dim = 0;       // box actions only
  std::vector<float> low;     // act_dim bounds, or empty (unbounded)
  std::vector<float> high;
  uint32_t horizon = 0;       // liblfd truncates here; 0 = never
  uint32_t state_dim = 0;     // 0 = no get/set state
  std::vector<Field> fields;  // named observation parts
  bool has_expert = false;    // expert_act implemented
  bool has_render = false;    // render implemented
};

class AdapterEnv {
 public:
  virtual ~AdapterEnv() = default;
  // Valid from construction on, and unchanged after.
  virtual const EnvShape& shape() const = 0;
  // The methods below throw AdapterError. liblfd has already checked the
  // action (finite, clipped to the bounds) and the episode state.
  virtual void reset(uint64_t seed, float* obs) = 0;
  // Writes the next observation, the reward and LFD_END_* flags.
  virtual void step(const float* act, float* obs, float* reward, uint32_t* end_flags) = 0;
  virtual void get_state(double* state);
  virtual void set_state(const double* state, float* obs);
  virtual void expert_act(const float* obs, float* act);
  // Sets the mapping's goal `name` to n values (adapter_goals.h's
  // Goals::set) and, when obs is not NULL, writes the observation with it.
  // Default: LFD_E_UNSUPPORTED (a task, not a mapping).
  virtual void set_goal(const char* name, const double* values, uint32_t n, float* obs);
  // Draws the current state: width x height x 3 bytes, rows from the top
  // (liblfd has checked the sizes and the buffer). camera: nullptr for the
  // default view. Throws AdapterError; LFD_E_UNSUPPORTED, LFD_E_NOT_FOUND
  // and LFD_E_OUT_OF_MEMORY reach the host as they are (lfd_env_render).
  virtual void render(uint32_t width, uint32_t height, const char* camera, uint8_t* rgb);
};

// Fills *cb for env and returns the callbacks' user pointer, which now owns
// env (cb->destroy(user) deletes it; the pointers in *cb live as long as
// it). The caller passes both to liblfd, or calls cb->destroy(user) itself.
void* fill_callbacks(std::unique_ptr<AdapterEnv> env, lfd_env_callbacks* cb);

// Wraps env as an lfd_env through lfd_env_create_callbacks. On failure env
// is destroyed and AdapterError carries liblfd's message. The handle is
// remembered (until the env is destroyed) for set_env_goal.
void make_env_handle(std::unique_ptr<AdapterEnv> env, lfd_env** out);

// AdapterEnv::set_goal on the env behind `env`, an lfd_env that this
// library's make_env_handle made. LFD_E_INVALID_HANDLE (NULL, destroyed or
// not an env), LFD_E_UNSUPPORTED (an env made otherwise: `made_by` names
// the call that makes the right kind), LFD_E_BUSY (an lfd call on the env
// is running on another thread), and set_goal's own errors.
void set_env_goal(lfd_env* env, const char* made_by, const char* name, const double* values,
                  uint32_t n, float* obs);

// Runs body for an exported call: LFD_OK, or the status of the exception it
// threw with its message (prefixed with "fn: " unless fn is NULL) set
// through lfd_set_error. Never throws.
template <typename F>
lfd_status exported(const char* fn, F&& body) noexcept;

// Implementation detail of exported().
lfd_status report_current_exception(const char* fn) noexcept;

template <typename F>
lfd_status exported(const char* fn, F&& body) noexcept {
  try {
    body();
    return LFD_OK;
  } catch (...) {
    return report_current_exception(fn);
  }
}

}  // namespace lfd_adapter

#endif  // LFD_ADAPTERS_COMMON_ADAPTER_ENV_H_
