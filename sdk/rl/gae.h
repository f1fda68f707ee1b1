// Generalized advantage estimation (Schulman et al., 2016) over a rollout of
// T steps x N envs, stored step-major: entry t * N + i is env i at step t.
//
// For step t of env i with value v_t and reward r_t:
//   next = 0                         when the step TERMINATED the episode
//        = final_values[t * N + i]   when it was TRUNCATED (the value of the
//                                    final observation: the return goes on)
//        = values[(t + 1) * N + i]   otherwise (last_values[i] when t = T - 1)
//   delta_t = r_t + gamma * next - v_t
//   A_t     = delta_t + gamma * lambda * A_{t+1}, with A_{t+1} = 0 when step t
//             ended the episode (either way) or t = T - 1
//   R_t     = A_t + v_t  (the value target)
#ifndef LFD_SDK_RL_GAE_H_
#define LFD_SDK_RL_GAE_H_

#include <cstdint>

namespace lfd::rl {

struct GaeInput {
  uint32_t steps = 0, envs = 0;          // T, N
  const float* rewards = nullptr;        // T * N
  const float* values = nullptr;         // T * N
  const uint32_t* end_flags = nullptr;   // T * N, LFD_END_*
  const float* final_values = nullptr;   // T * N; read only where TRUNCATED
  const float* last_values = nullptr;    // N: values after the last step
};

// Writes T * N advantages and returns. Throws LFD_E_INVALID_ARGUMENT for a
// NULL array or gamma/lambda outside [0, 1].
void compute_gae(const GaeInput& in, float gamma, float lambda, float* advantages,
                 float* returns);

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_GAE_H_
