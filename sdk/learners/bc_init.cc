#include "learners/bc_init.h"

#include <algorithm>
#include <numeric>

#include "core/error.h"
#include "core/rng.h"
#include "nn/adam.h"
#include "nn/categorical.h"
#include "nn/losses.h"

namespace lfd {
namespace {

// Keeps the cloning's minibatch order apart from the learner's own streams
// (init, actions), so bc_init changes no other random draw.
constexpr uint64_t kBcInitSalt = 0x3c6ef372fe94f82bull;

// Loss (and, when grad is not null, dL/d(output)) of the policy output.
double output_loss(const nn::Matrix& out, const nn::Matrix& act,
                   const std::vector<int32_t>& labels, bool discrete, nn::Matrix* grad) {
  if (discrete) return nn::categorical_xent(out, labels, nullptr, 0.0f, grad);
  return nn::mse_loss(out, act, nullptr, grad);
}

}  // namespace

BcInitOptions read_bc_init_options(ConfigReader& r) {
  BcInitOptions o;
  o.steps = static_cast<uint64_t>(r.get_int("bc_init_steps", 0, 0, int64_t{1} << 40));
  o.lr = static_cast<float>(r.get_double("bc_init_lr", 1e-3, 1e-8, 1.0));
  o.batch = static_cast<uint32_t>(r.get_int("bc_init_batch", 256, 1, 1 << 24));
  return o;
}

void check_bc_init_demos(const std::vector<Dataset>& demos, uint32_t obs_dim,
                         const ActionSpace& act_space, const std::string& env_name,
                         const char* owner) {
  if (demos.empty())
    fail(LFD_E_STATE, "%s: 'bc_init_steps' > 0 needs demonstrations; call "
         "lfd_learner_add_demonstrations before training (or set bc_init_steps=0)", owner);
  for (const Dataset& ds : demos) {
    if (ds.obs_dim() != obs_dim || !ds.action_space().compatible(act_space))
      fail(LFD_E_DIMENSION, "%s: demonstrations have %u observation values and %s actions; env "
           "'%s' has %u and %s", owner, ds.obs_dim(), ds.action_space().describe().c_str(),
           env_name.c_str(), obs_dim, act_space.describe().c_str());
  }
}

BcInitData bc_init_data(const Transitions& t, const ActionSpace& act_space,
                        const RunningNormalizer* norm) {
  BcInitData d;
  d.discrete = act_space.is_discrete();
  d.obs = t.obs;
  if (norm)
    for (Eigen::Index c = 0; c < d.obs.cols(); ++c)
      norm->apply(d.obs.col(c).data(), d.obs.col(c).data());
  const Eigen::Index n = t.obs.cols();
  if (d.discrete) {
    d.labels.resize(static_cast<size_t>(n));
    for (Eigen::Index c = 0; c < n; ++c)
      d.labels[static_cast<size_t>(c)] = static_cast<int32_t>(t.act(0, c));
  } else {
    // The env clips what it is given, so a demonstrated action beyond the
    // bounds acts as the bound: clone that.
    d.act = t.act;
    for (Eigen::Index c = 0; c < n; ++c) act_space.clip(d.act.col(c).data());
  }
  return d;
}

double bc_init_loss(const rl::ActorCritic& ac, const BcInitData& d) {
  const Eigen::Index n = static_cast<Eigen::Index>(d.size());
  if (n == 0) return NAN;
  // In chunks, so a large demonstration set needs no large activations.
  const Eigen::Index chunk = 4096;
  double sum = 0;
  nn::Matrix out, act;
  std::vector<int32_t> labels;
  for (Eigen::Index s = 0; s < n; s += chunk) {
    const Eigen::Index m = std::min(chunk, n - s);
    ac.pi().infer_batch(d.obs.middleCols(s, m), out);
    if (d.discrete)
      labels.assign(d.labels.begin() + s, d.labels.begin() + s + m);
    else
      act = d.act.middleCols(s, m);
    sum += output_loss(out, act, labels, d.discrete, nullptr) * static_cast<double>(m);
  }
  return sum / static_cast<double>(n);
}

BcInitStats bc_init_train(const BcInitOptions& o, const BcInitData& d, uint64_t seed,
                          rl::ActorCritic* ac, const char* owner) {
  BcInitStats st;
  st.transitions = d.size();
  if (d.size() == 0)
    fail(LFD_E_STATE, "%s: the demonstrations hold no transition to clone", owner);
  st.loss_before = bc_init_loss(*ac, d);
  nn::Mlp& pi = ac->pi();
  const nn::Vector start = pi.params();
  nn::Adam::Options ao;
  ao.lr = o.lr;
  nn::Adam adam(pi.num_params(), ao);
  Rng rng(seed ^ kBcInitSalt);
  std::vector<uint32_t> pool(d.size());
  std::iota(pool.begin(), pool.end(), 0u);
  EpochSampler sampler(std::move(pool));
  sampler.shuffle(rng);
  nn::Matrix xb, ab, grad;
  std::vector<int32_t> labels;
  for (uint64_t step = 0; step < o.steps; ++step) {
    if (sampler.epoch_done()) sampler.shuffle(rng);
    const uint32_t* idx;
    const size_t n = sampler.next(o.batch, &idx);
    gather_columns(d.obs, idx, n, xb);
    if (d.discrete) {
      labels.resize(n);
      for (size_t i = 0; i < n; ++i) labels[i] = d.labels[idx[i]];
    } else {
      gather_columns(d.act, idx, n, ab);
    }
    const nn::Matrix& out = pi.forward(xb);
    const double loss = output_loss(out, ab, labels, d.discrete, &grad);
    if (!std::isfinite(loss)) {
      pi.params() = start;
      fail(LFD_E_NUMERIC, "%s: behavior-cloning loss became %g at step %llu of 'bc_init_steps'; "
           "try a lower 'bc_init_lr'", owner, loss, static_cast<unsigned long long>(step));
    }
    pi.zero_grad();
    pi.backward(grad);
    try {
      adam.step(pi.params(), pi.grads());
    } catch (...) {
      pi.params() = start;
      throw;
    }
  }
  st.steps = o.steps;
  st.loss_after = bc_init_loss(*ac, d);
  st.done = true;
  return st;
}

}  // namespace lfd
