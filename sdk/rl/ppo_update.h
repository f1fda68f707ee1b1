// The PPO update (Schulman et al., 2017) on a filled RolloutBuffer, as SB3
// implements it: for `epochs` passes over a fresh random permutation, per
// minibatch of B samples (advantages normalized per minibatch when enabled)
//   ratio   = exp(log pi(a|s) - log pi_old(a|s))
//   L_clip  = -mean(min(ratio A, clip(ratio, 1 - eps, 1 + eps) A))
//   L_vf    = mean((R - V)^2), V = V_old + clip(V - V_old, +-clip_vf) when clip_vf > 0
//   L_ent   = -mean(H)
//   L_kl    = mean KL(pi_ref || pi)           (only with a reference, see below)
//   L       = L_clip + vf_coef L_vf + ent_coef L_ent + kl_coef L_kl
// one Adam step on all parameters (policy, log-std, value) with the global
// gradient norm clipped to max_grad_norm. With target_kl > 0 the epochs stop
// (before the step) at the first minibatch whose approximate KL
// mean((ratio - 1) - log ratio) exceeds 1.5 target_kl.
//
// KL penalty hook (IRPO and its fixed / annealed / EMA baselines): a
// reference ActorCritic and a coefficient per update; KlSchedule gives the
// coefficient (fixed, or linear from kl_coef to kl_coef_end over training)
// and, in EMA mode, owns a reference that follows the policy as
// ref <- (1 - tau) ref + tau pi after every update.
#ifndef LFD_SDK_RL_PPO_UPDATE_H_
#define LFD_SDK_RL_PPO_UPDATE_H_

#include <cstdint>
#include <string>

#include "core/collective.h"
#include "core/rng.h"
#include "nn/adam.h"
#include "rl/actor_critic.h"
#include "rl/rollout.h"

namespace lfd::rl {

struct PpoOptions {
  uint32_t epochs = 10;
  uint32_t minibatch = 64;
  float clip = 0.2f;
  float clip_vf = 0.0f;          // 0 = no value clipping
  float vf_coef = 0.5f;
  float ent_coef = 0.0f;
  float max_grad_norm = 0.5f;    // 0 = off
  float target_kl = 0.0f;        // 0 = off
  bool normalize_advantages = true;
  float lr = 3e-4f;              // Adam; the caller sets the decayed rate per update
  float adam_eps = 1e-5f;
  // Value warm-up (IRPO, after behavior cloning): the loss is vf_coef L_vf
  // alone and the policy network and log-std get zero gradients, so with
  // their fresh Adam moments they stay exactly as they were.
  bool actor_frozen = false;
};

struct PpoStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double kl_ref = 0;             // mean KL(ref || pi) (0 without a reference)
  uint32_t epochs_done = 0;      // full or partial epochs run
  uint64_t minibatches = 0;
  bool early_stop = false;
};

// What the KL term pulls towards (not owned); coef 0 or reference null = off.
struct KlPenalty {
  const ActorCritic* reference = nullptr;
  float coef = 0.0f;
};

class KlSchedule {
 public:
  enum class Mode { kFixed, kLinear, kEma };
  KlSchedule() = default;
  // kLinear anneals coef -> coef_end over progress 0..1; kEma keeps coef and
  // moves its own reference with rate tau. Throws LFD_E_INVALID_ARGUMENT for
  // a negative coefficient or tau outside (0, 1].
  KlSchedule(Mode mode, float coef, float coef_end, float tau);
  // Parses "fixed" | "linear" | "ema" (LFD_E_CONFIG naming the choices).
  static Mode parse_mode(const std::string& s);

  Mode mode() const { return mode_; }
  float coef(double progress) const;
  // kEma: starts the reference as a copy of `policy` (once); later calls move
  // it towards `policy`.
  void update_ema(const ActorCritic& policy);
  // The reference to use: `fixed_reference` for kFixed / kLinear, the EMA
  // copy for kEma.
  KlPenalty penalty(const ActorCritic* fixed_reference, double progress) const;
  bool has_ema() const { return has_ema_; }
  const ActorCritic& ema() const { return ema_; }
  void set_ema(const ActorCritic& ema) { ema_ = ema; has_ema_ = true; }

 private:
  Mode mode_ = Mode::kFixed;
  float coef_ = 0.0f, coef_end_ = 0.0f, tau_ = 0.01f;
  ActorCritic ema_;
  bool has_ema_ = false;
};

class PpoUpdater {
 public:
  PpoUpdater() = default;
  // Throws LFD_E_INVALID_ARGUMENT for a zero epoch/minibatch count or a
  // negative coefficient.
  PpoUpdater(const PpoOptions& o, size_t num_params);

  // One PPO update of `ac` on `buf` (advantages computed), at learning rate lr.
  // rng draws the minibatch permutations. Throws LFD_E_NUMERIC when the
  // gradient stops being finite (the parameters of the failing step are left
  // unchanged).
  PpoStats update(ActorCritic& ac, const RolloutBuffer& buf, float lr, Rng& rng,
                  const KlPenalty& kl = KlPenalty());

  // The minibatch loss L of the header comment on the samples idx[0..n) of
  // buf (advantages normalized over them when enabled), its gradient in
  // ActorCritic::get_params layout (when grad is not null), and the parts
  // added into *stats. Exposed for gradient checks.
  double loss(ActorCritic& ac, const RolloutBuffer& buf, const uint32_t* idx, size_t n,
              const KlPenalty& kl, nn::Vector* grad, PpoStats* stats);

  // Data parallelism (core/collective.h; null = one process, not owned):
  // every minibatch's gradient and approximate KL are averaged over the
  // ranks before the early-stop test and the step, so every rank takes the
  // same step and stops at the same minibatch.
  void set_collective(const Collective* c) { coll_ = c; }

  const PpoOptions& options() const { return opt_; }
  nn::Adam& adam() { return adam_; }
  const nn::Adam& adam() const { return adam_; }

 private:
  // Loss on the columns idx[0..n); gradients into ac and log_std_grad_.
  double minibatch(ActorCritic& ac, const RolloutBuffer& buf, const uint32_t* idx, size_t n,
                   const KlPenalty& kl, PpoStats* s, double* approx_kl);
  // The clipped surrogate, entropy and KL terms on the gathered minibatch;
  // gradients into ac.pi() and log_std_grad_. Returns their part of L.
  double policy_terms(ActorCritic& ac, size_t n, const KlPenalty& kl, PpoStats* s,
                      double* approx_kl);

  PpoOptions opt_;
  nn::Adam adam_;
  const Collective* coll_ = nullptr;
  std::vector<float> reduce_;
  // Scratch.
  nn::Vector params_, grads_, log_std_grad_;
  nn::Matrix x_, a_, ref_out_, gout_, gv_;
  nn::RowVector adv_, old_lp_, old_v_, ret_;
  std::vector<uint32_t> perm_;
};

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_PPO_UPDATE_H_
