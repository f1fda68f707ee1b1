// The critics of the soft actor-critic learners: K Q-networks Q_k(s, a) on
// [normalized observation; action in [-1, 1]] with a target copy each, kept
// by Polyak averaging (SAC's double Q for K = 2).
#ifndef LFD_SDK_RL_Q_ENSEMBLE_H_
#define LFD_SDK_RL_Q_ENSEMBLE_H_

#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "data/state_archive.h"
#include "nn/mlp.h"

namespace lfd::rl {

struct QEnsembleSpec {
  uint32_t obs_dim = 0, act_dim = 0;
  uint32_t heads = 2;
  std::vector<uint32_t> hidden = {256, 256};
  Activation activation = Activation::kRelu;
};

class QEnsemble {
 public:
  QEnsemble() = default;
  // Orthogonal init; the targets start equal to the online heads.
  QEnsemble(const QEnsembleSpec& spec, Rng& rng);

  size_t size() const { return heads_.size(); }
  nn::Mlp& head(size_t k) { return heads_[k]; }
  const nn::Mlp& head(size_t k) const { return heads_[k]; }
  const nn::Mlp& target(size_t k) const { return targets_[k]; }
  uint32_t input_dim() const { return heads_.empty() ? 0 : heads_[0].input_dim(); }

  // min_k of the target heads (1 x B) on inputs sa ((obs_dim + act_dim) x B).
  void target_min(const nn::Matrix& sa, nn::RowVector* out) const;
  // min_k of the online heads, without gradient.
  void online_min(const nn::Matrix& sa, nn::RowVector* out) const;
  // targets <- targets + tau (heads - targets).
  void polyak(float tau);

  // Networks "<prefix>q<k>" and "<prefix>q<k>_target". Loading: into an
  // ensemble built with the same spec.
  void describe(StateArchive& ar, const std::string& prefix);

 private:
  std::vector<nn::Mlp> heads_, targets_;
};

// [obs; act] stacked per column ((obs rows + act rows) x B).
void stack_rows(const nn::Matrix& top, const nn::Matrix& bottom, nn::Matrix* out);

// The conservative (CQL(H), importance-sampled) penalty's log-sum-exp part
// for B states as SPRINQL and IQ-Learn write it: `entries` (M x B) hold, per
// state, Q(s, a_j) - temperature * log density(a_j) for its M sampled
// actions (uniform and policy), and the result is
//   temperature * mean_s logsumexp_j(entries / temperature).
// Writes its gradient w.r.t. the entries (softmax weights / B) when
// dentries is not null. The caller subtracts mean Q(s, a_data).
double cql_logsumexp(const nn::Matrix& entries, float temperature, nn::Matrix* dentries);

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_Q_ENSEMBLE_H_
