#include "learners/bc_init.h"

#include <algorithm>
#include <numeric>

#include "core/error.h"
#include "core/rng.h"
#include "nn/adam.h"
#include "nn/categorical.h"
#include "nn/gaussian.h"
#include "nn/losses.h"

namespace lfd {
namespace {

// Keeps the cloning's minibatch order apart from the learner's own streams
// (init, actions), so bc_init changes no other random draw.
constexpr uint64_t kBcInitSalt = 0x3c6ef372fe94f82bull;

// Loss (and, when grad_out is not null, dL/d(output) and, for the
// likelihood, dL/d(log_std) into *grad_log_std) of the policy output.
double output_loss(const rl::ActorCritic& ac, const BcInitOptions& o, const nn::Matrix& out,
                   const nn::Matrix& act, const std::vector<int32_t>& labels, bool discrete,
                   nn::Matrix* grad_out, nn::Vector* grad_log_std) {
  if (discrete) return nn::categorical_xent(out, labels, nullptr, 0.0f, grad_out);
  if (o.loss == BcInitOptions::Loss::kNll)
    return nn::gaussian_nll_loss(ac.gaussian_spec(), out, &ac.log_std(), act, nullptr,
                                 static_cast<float>(o.entropy_coef), grad_out,
                                 grad_log_std);
  return nn::mse_loss(out, act, nullptr, grad_out);
}

// The columns idx[0..n) of d into xb / ab / labels.
void gather_batch(const BcInitData& d, const uint32_t* idx, size_t n, nn::Matrix* xb,
                  nn::Matrix* ab, std::vector<int32_t>* labels) {
  gather_columns(d.obs, idx, n, *xb);
  if (d.discrete) {
    labels->resize(n);
    for (size_t i = 0; i < n; ++i) (*labels)[i] = d.labels[idx[i]];
  } else {
    gather_columns(d.act, idx, n, *ab);
  }
}

}  // namespace

BcInitOptions read_bc_init_options(ConfigReader& r, const BcInitOptions& def, bool likelihood) {
  BcInitOptions o = def;
  o.steps = static_cast<uint64_t>(
      r.get_int("bc_init_steps", static_cast<int64_t>(def.steps), 0, int64_t{1} << 40));
  o.lr = r.get_double("bc_init_lr", def.lr, 1e-8, 1.0);
  o.batch = static_cast<uint32_t>(r.get_int("bc_init_batch", def.batch, 1, 1 << 24));
  if (!likelihood) return o;
  o.loss = r.get_choice("bc_init_loss", def.loss == BcInitOptions::Loss::kNll ? "nll" : "mse",
                        {"nll", "mse"}) == "nll"
               ? BcInitOptions::Loss::kNll
               : BcInitOptions::Loss::kMse;
  o.entropy_coef = r.get_double("bc_init_entropy", def.entropy_coef, 0.0, 10.0);
  o.val_fraction = r.get_double("bc_init_val_fraction", def.val_fraction, 0.0, 0.5);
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

double bc_init_loss(const rl::ActorCritic& ac, const BcInitData& d, const BcInitOptions& o) {
  std::vector<uint32_t> all(d.size());
  std::iota(all.begin(), all.end(), 0u);
  return bc_init_loss(ac, d, o, all.data(), all.size());
}

double bc_init_loss(const rl::ActorCritic& ac, const BcInitData& d, const BcInitOptions& o,
                    const uint32_t* idx, size_t n) {
  if (n == 0) return NAN;
  // In chunks, so a large demonstration set needs no large activations.
  const size_t chunk = 4096;
  double sum = 0;
  nn::Matrix xb, out, act;
  std::vector<int32_t> labels;
  for (size_t s = 0; s < n; s += chunk) {
    const size_t m = std::min(chunk, n - s);
    gather_batch(d, idx + s, m, &xb, &act, &labels);
    ac.pi().infer_batch(xb, out);
    sum += output_loss(ac, o, out, act, labels, d.discrete, nullptr, nullptr) *
           static_cast<double>(m);
  }
  return sum / static_cast<double>(n);
}

BcInitStats bc_init_train(const BcInitOptions& o, const BcInitData& d, uint64_t seed,
                          rl::ActorCritic* ac, const char* owner) {
  BcInitStats st;
  st.transitions = d.size();
  if (d.size() == 0)
    fail(LFD_E_STATE, "%s: the demonstrations hold no transition to clone", owner);
  const bool nll = o.loss == BcInitOptions::Loss::kNll && !d.discrete;
  st.loss_before = bc_init_loss(*ac, d, o);
  nn::Mlp& pi = ac->pi();
  const nn::Vector start = pi.params(), start_log_std = ac->log_std();
  nn::Adam::Options ao;
  ao.lr = static_cast<float>(o.lr);
  nn::Adam adam(pi.num_params(), ao);
  nn::Adam adam_log_std(static_cast<size_t>(ac->log_std().size()), ao);
  Rng rng(seed ^ kBcInitSalt);
  std::vector<uint32_t> pool(d.size());
  std::iota(pool.begin(), pool.end(), 0u);
  // The validation split: a random val_fraction of the samples (at least one
  // when asked for, never all), drawn before the training order.
  std::vector<uint32_t> val;
  if (o.val_fraction > 0 && d.size() > 1) {
    rng.shuffle(pool);
    const size_t nv = std::min(pool.size() - 1, std::max<size_t>(
        1, static_cast<size_t>(o.val_fraction * static_cast<double>(pool.size()))));
    val.assign(pool.end() - static_cast<std::ptrdiff_t>(nv), pool.end());
    pool.resize(pool.size() - nv);
  }
  EpochSampler sampler(std::move(pool));
  sampler.shuffle(rng);
  nn::Vector best = start, best_log_std = start_log_std;
  double best_val = val.empty() ? NAN : bc_init_loss(*ac, d, o, val.data(), val.size());
  const auto restore = [&] {
    pi.params() = start;
    ac->log_std() = start_log_std;
  };
  nn::Matrix xb, ab, grad;
  nn::Vector grad_log_std;
  std::vector<int32_t> labels;
  for (uint64_t step = 0; step < o.steps; ++step) {
    if (sampler.epoch_done()) sampler.shuffle(rng);
    const uint32_t* idx;
    const size_t n = sampler.next(o.batch, &idx);
    gather_batch(d, idx, n, &xb, &ab, &labels);
    const nn::Matrix& out = pi.forward(xb);
    const double loss = output_loss(*ac, o, out, ab, labels, d.discrete, &grad, &grad_log_std);
    if (!std::isfinite(loss)) {
      restore();
      fail(LFD_E_NUMERIC, "%s: behavior-cloning loss became %g at step %llu of 'bc_init_steps'; "
           "try a lower 'bc_init_lr'", owner, loss, static_cast<unsigned long long>(step));
    }
    pi.zero_grad();
    pi.backward(grad);
    try {
      adam.step(pi.params(), pi.grads());
      if (nll) adam_log_std.step(ac->log_std(), grad_log_std);
    } catch (...) {
      restore();
      throw;
    }
    // Best-validation selection after every epoch (and at the last step).
    if (!val.empty() && (sampler.epoch_done() || step + 1 == o.steps)) {
      const double v = bc_init_loss(*ac, d, o, val.data(), val.size());
      if (std::isfinite(v) && !(v >= best_val)) {
        best_val = v;
        best = pi.params();
        best_log_std = ac->log_std();
      }
    }
  }
  if (!val.empty()) {
    pi.params() = best;
    ac->log_std() = best_log_std;
    st.best_val_loss = best_val;
  }
  st.steps = o.steps;
  st.loss_after = bc_init_loss(*ac, d, o);
  st.done = true;
  return st;
}

}  // namespace lfd
