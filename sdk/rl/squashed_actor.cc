#include "rl/squashed_actor.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace lfd::rl {

SquashedGaussianActor::SquashedGaussianActor(const SquashedActorSpec& spec, Rng& rng) {
  if (spec.obs_dim == 0 || spec.act_dim == 0)
    fail(LFD_E_INVALID_ARGUMENT, "squashed actor: dimensions %u -> %u", spec.obs_dim,
         spec.act_dim);
  if (!(spec.log_std_min < spec.log_std_max))
    fail(LFD_E_INVALID_ARGUMENT, "squashed actor: log_std_min %g must be below log_std_max %g",
         static_cast<double>(spec.log_std_min), static_cast<double>(spec.log_std_max));
  nn::MlpSpec ms;
  ms.input_dim = spec.obs_dim;
  ms.hidden = spec.hidden;
  ms.activation = spec.activation;
  ms.output_dim = 2 * spec.act_dim;
  net_ = nn::Mlp(ms, rng);
  head_.act_dim = spec.act_dim;
  head_.state_dependent_std = true;
  head_.tanh_squash = true;
  head_.tanh_log_std = true;
  head_.log_std_min = spec.log_std_min;
  head_.log_std_max = spec.log_std_max;
}

void SquashedGaussianActor::rsample(const nn::Matrix& x, Rng& rng, nn::Matrix* a,
                                    nn::RowVector* log_prob) {
  const nn::Matrix& out = net_.forward(x);
  nn::gaussian_params(head_, out, nullptr, &p_);
  eps_.resize(head_.act_dim, x.cols());
  for (Eigen::Index j = 0; j < eps_.cols(); ++j)
    for (Eigen::Index i = 0; i < eps_.rows(); ++i) eps_(i, j) = static_cast<float>(rng.normal());
  nn::gaussian_rsample(p_, eps_, true, &a_, log_prob);
  *a = a_;
  pending_rsample_ = true;
  pending_log_prob_ = false;
}

void SquashedGaussianActor::rsample_backward(const nn::Matrix& dactions,
                                             const nn::RowVector& dlog_prob) {
  if (!pending_rsample_) fail(LFD_E_STATE, "squashed actor: rsample_backward without rsample");
  nn::GaussianParams g;
  nn::gaussian_rsample_backward(p_, eps_, true, a_, dactions, dlog_prob, &g);
  nn::gaussian_backward(head_, net_.forward_output(), nullptr, g, &grad_out_, nullptr);
  net_.backward(grad_out_);
  pending_rsample_ = false;
}

void SquashedGaussianActor::params(const nn::Matrix& x, nn::GaussianParams* p) const {
  nn::Matrix out;
  net_.infer_batch(x, out, &ws_);
  nn::gaussian_params(head_, out, nullptr, p);
}

void SquashedGaussianActor::sample(const nn::Matrix& x, Rng& rng, nn::Matrix* a,
                                   nn::RowVector* log_prob) const {
  nn::GaussianParams p;
  params(x, &p);
  nn::Matrix eps(head_.act_dim, x.cols());
  for (Eigen::Index j = 0; j < eps.cols(); ++j)
    for (Eigen::Index i = 0; i < eps.rows(); ++i) eps(i, j) = static_cast<float>(rng.normal());
  nn::gaussian_rsample(p, eps, true, a, log_prob);
}

void SquashedGaussianActor::mode(const nn::Matrix& x, nn::Matrix* a) const {
  nn::GaussianParams p;
  params(x, &p);
  nn::gaussian_mode(p, true, a);
}

nn::RowVector SquashedGaussianActor::log_prob(const nn::Matrix& x, const nn::Matrix& a,
                                              nn::Matrix* per_dim) {
  const nn::Matrix& out = net_.forward(x);
  nn::gaussian_params(head_, out, nullptr, &p_);
  a_ = a;
  pending_log_prob_ = true;
  pending_rsample_ = false;
  if (per_dim) {
    // Per coordinate: the same closed form as gaussian_log_prob, one row each.
    per_dim->resize(a.rows(), a.cols());
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      nn::GaussianParams one;
      one.mean = p_.mean.row(i);
      one.log_std = p_.log_std.row(i);
      per_dim->row(i) = nn::gaussian_log_prob(one, a.row(i), true);
    }
  }
  return nn::gaussian_log_prob(p_, a, true);
}

void SquashedGaussianActor::log_prob_backward(const nn::RowVector& dlog_prob) {
  if (!pending_log_prob_) fail(LFD_E_STATE, "squashed actor: log_prob_backward without log_prob");
  nn::GaussianParams g;
  nn::gaussian_log_prob_backward(p_, a_, true, dlog_prob, &g);
  nn::gaussian_backward(head_, net_.forward_output(), nullptr, g, &grad_out_, nullptr);
  net_.backward(grad_out_);
  pending_log_prob_ = false;
}

void actions_to_unit(const std::vector<float>& low, const std::vector<float>& high,
                     nn::Matrix* actions) {
  for (Eigen::Index i = 0; i < actions->rows(); ++i) {
    const float lo = low[static_cast<size_t>(i)], span = high[static_cast<size_t>(i)] - lo;
    actions->row(i) = ((actions->row(i).array() - lo) * (2.0f / span) - 1.0f).matrix();
  }
}

void actions_from_unit(const std::vector<float>& low, const std::vector<float>& high,
                       nn::Matrix* actions) {
  for (Eigen::Index i = 0; i < actions->rows(); ++i) {
    const float lo = low[static_cast<size_t>(i)], span = high[static_cast<size_t>(i)] - lo;
    actions->row(i) = (lo + 0.5f * (actions->row(i).array() + 1.0f) * span).matrix();
  }
}

}  // namespace lfd::rl
