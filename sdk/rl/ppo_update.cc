#include "rl/ppo_update.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "nn/categorical.h"
#include "nn/gaussian.h"

namespace lfd::rl {

namespace {

template <typename Src, typename Dst>
void gather(const Src& src, const uint32_t* idx, size_t n, Dst* dst) {
  dst->resize(src.rows(), static_cast<Eigen::Index>(n));
  for (size_t j = 0; j < n; ++j) dst->col(static_cast<Eigen::Index>(j)) = src.col(idx[j]);
}

void gather_row(const std::vector<float>& src, const uint32_t* idx, size_t n, nn::RowVector* dst) {
  dst->resize(static_cast<Eigen::Index>(n));
  for (size_t j = 0; j < n; ++j) (*dst)[static_cast<Eigen::Index>(j)] = src[idx[j]];
}

}  // namespace

// ---- KlSchedule

KlSchedule::KlSchedule(Mode mode, float coef, float coef_end, float tau)
    : mode_(mode), coef_(coef), coef_end_(coef_end), tau_(tau) {
  if (!(coef >= 0.0f) || !(coef_end >= 0.0f))
    fail(LFD_E_INVALID_ARGUMENT, "KL coefficient (%g -> %g) must be >= 0",
         static_cast<double>(coef), static_cast<double>(coef_end));
  if (!(tau > 0.0f && tau <= 1.0f))
    fail(LFD_E_INVALID_ARGUMENT, "KL EMA rate tau is %g; expected (0, 1]",
         static_cast<double>(tau));
}

KlSchedule::Mode KlSchedule::parse_mode(const std::string& s) {
  if (s == "fixed") return Mode::kFixed;
  if (s == "linear") return Mode::kLinear;
  if (s == "ema") return Mode::kEma;
  fail(LFD_E_CONFIG, "KL schedule '%s' is unknown; expected fixed, linear or ema", s.c_str());
}

float KlSchedule::coef(double progress) const {
  if (mode_ != Mode::kLinear) return coef_;
  const double p = std::min(1.0, std::max(0.0, progress));
  return static_cast<float>(coef_ + (coef_end_ - coef_) * p);
}

void KlSchedule::update_ema(const ActorCritic& policy) {
  if (!has_ema_) {
    ema_ = policy;
    has_ema_ = true;
    return;
  }
  nn::Vector e, p;
  ema_.get_params(&e);
  policy.get_params(&p);
  if (e.size() != p.size())
    fail(LFD_E_DIMENSION, "KL EMA reference has %lld parameters, the policy %lld",
         static_cast<long long>(e.size()), static_cast<long long>(p.size()));
  e = (1.0f - tau_) * e + tau_ * p;
  ema_.set_params(e);
}

KlPenalty KlSchedule::penalty(const ActorCritic* fixed_reference, double progress) const {
  KlPenalty k;
  k.coef = coef(progress);
  k.reference = mode_ == Mode::kEma ? (has_ema_ ? &ema_ : nullptr) : fixed_reference;
  return k;
}

// ---- PpoUpdater

PpoUpdater::PpoUpdater(const PpoOptions& o, size_t num_params) : opt_(o) {
  if (o.epochs == 0 || o.minibatch == 0)
    fail(LFD_E_INVALID_ARGUMENT, "PPO: epochs (%u) and minibatch (%u) must be > 0", o.epochs,
         o.minibatch);
  if (!(o.clip > 0.0f) || !(o.clip_vf >= 0.0f) || !(o.vf_coef >= 0.0f) ||
      !(o.ent_coef >= 0.0f) || !(o.target_kl >= 0.0f) || !(o.max_grad_norm >= 0.0f))
    fail(LFD_E_INVALID_ARGUMENT, "PPO: clip must be > 0 and clip_vf, vf_coef, ent_coef, "
         "target_kl, max_grad_norm >= 0");
  nn::Adam::Options ao;
  ao.lr = o.lr;
  ao.eps = o.adam_eps;
  ao.max_grad_norm = o.max_grad_norm;
  adam_ = nn::Adam(num_params, ao);
}

double PpoUpdater::policy_terms(ActorCritic& ac, size_t n, const KlPenalty& kl, PpoStats* s,
                                double* approx_kl) {
  const float inv_n = 1.0f / static_cast<float>(n);
  const bool use_kl = kl.reference != nullptr && kl.coef > 0.0f;
  if (use_kl) kl.reference->pi().infer_batch(x_, ref_out_);

  const nn::Matrix& out = ac.pi().forward(x_);
  nn::RowVector logp;
  nn::GaussianParams p;
  std::vector<int32_t> labels;
  const nn::GaussianSpec gs = ac.gaussian_spec();
  if (ac.discrete()) {
    labels.resize(n);
    for (size_t j = 0; j < n; ++j) labels[j] = static_cast<int32_t>(a_(0, static_cast<Eigen::Index>(j)));
    logp = nn::categorical_log_prob(out, labels);
  } else {
    nn::gaussian_params(gs, out, &ac.log_std(), &p);
    logp = nn::gaussian_log_prob(p, a_, false);
  }

  // Clipped surrogate and its gradient w.r.t. log pi.
  nn::RowVector dlogp(static_cast<Eigen::Index>(n));
  double surr = 0, kl_approx = 0, clipped = 0;
  const float lo = 1.0f - opt_.clip, hi = 1.0f + opt_.clip;
  for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(n); ++j) {
    const float log_ratio = logp[j] - old_lp_[j];
    const float ratio = std::exp(log_ratio);
    const float a = adv_[j];
    const float rc = std::min(hi, std::max(lo, ratio));
    const float u = ratio * a, c = rc * a;
    surr += std::min(u, c);
    // The unclipped term carries the gradient unless the clipped one is the
    // minimum and the ratio is outside the clip range.
    const bool grad = u <= c || (ratio >= lo && ratio <= hi);
    dlogp[j] = grad ? -a * ratio * inv_n : 0.0f;
    kl_approx += (ratio - 1.0f) - log_ratio;
    if (std::fabs(ratio - 1.0f) > opt_.clip) clipped += 1;
  }
  const double dn = static_cast<double>(n);
  double total = -surr / dn;
  s->policy_loss += -surr / dn;
  s->clip_fraction += clipped / dn;
  *approx_kl = kl_approx / dn;
  s->approx_kl += *approx_kl;

  if (ac.discrete()) {
    nn::categorical_log_prob_backward(out, labels, dlogp, &gout_);
    nn::Matrix prob, lp;
    nn::softmax(out, &prob);
    nn::log_softmax(out, &lp);
    const nn::RowVector h = -(prob.array() * lp.array()).colwise().sum().matrix();
    s->entropy += h.mean();
    total -= opt_.ent_coef * static_cast<double>(h.mean());
    if (opt_.ent_coef > 0.0f) {
      // d(-c mean H)/dz_k = c / n * p_k (log p_k + H)
      for (Eigen::Index j = 0; j < out.cols(); ++j)
        gout_.col(j).array() += opt_.ent_coef * inv_n * prob.col(j).array() *
                                (lp.col(j).array() + h[j]);
    }
    if (use_kl) {
      nn::Matrix gq;
      const double k = nn::categorical_kl(ref_out_, out, nullptr, &gq);
      s->kl_ref += k;
      total += kl.coef * k;
      gout_ += kl.coef * gq;
    }
  } else {
    nn::GaussianParams g;
    nn::gaussian_log_prob_backward(p, a_, false, dlogp, &g);
    const double h = nn::gaussian_entropy(p).mean();
    s->entropy += h;
    total -= opt_.ent_coef * h;
    // H = sum_d log_std_d + const per sample.
    g.log_std.array() -= opt_.ent_coef * inv_n;
    if (use_kl) {
      nn::GaussianParams pr, gq;
      pr.mean = ref_out_;
      pr.log_std = kl.reference->log_std().replicate(1, static_cast<Eigen::Index>(n));
      const double k = nn::gaussian_kl(pr, p, nullptr, &gq);
      s->kl_ref += k;
      total += kl.coef * k;
      g.mean += kl.coef * gq.mean;
      g.log_std += kl.coef * gq.log_std;
    }
    nn::gaussian_backward(gs, out, &ac.log_std(), g, &gout_, &log_std_grad_);
  }
  ac.pi().zero_grad();
  ac.pi().backward(gout_);
  return total;
}

double PpoUpdater::minibatch(ActorCritic& ac, const RolloutBuffer& buf, const uint32_t* idx,
                             size_t n, const KlPenalty& kl, PpoStats* s, double* approx_kl) {
  const float inv_n = 1.0f / static_cast<float>(n);
  gather(buf.obs, idx, n, &x_);
  gather(buf.act, idx, n, &a_);
  gather_row(buf.advantage, idx, n, &adv_);
  gather_row(buf.log_prob, idx, n, &old_lp_);
  gather_row(buf.value, idx, n, &old_v_);
  gather_row(buf.ret, idx, n, &ret_);
  if (opt_.normalize_advantages && n > 1) {
    const float mean = adv_.mean();
    const float var = (adv_.array() - mean).square().sum() / static_cast<float>(n - 1);
    adv_ = ((adv_.array() - mean) / (std::sqrt(var) + 1e-8f)).matrix();
  }
  double total = 0;
  if (opt_.actor_frozen) {
    ac.pi().zero_grad();
    log_std_grad_.setZero();
    *approx_kl = 0;
  } else {
    total = policy_terms(ac, n, kl, s, approx_kl);
  }

  // Value loss.
  const double dn = static_cast<double>(n);
  const nn::Matrix& v = ac.vf().forward(x_);
  gv_.resize(1, static_cast<Eigen::Index>(n));
  double vloss = 0;
  for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(n); ++j) {
    float pred = v(0, j);
    bool pass = true;
    if (opt_.clip_vf > 0.0f) {
      const float d = pred - old_v_[j];
      const float dc = std::min(opt_.clip_vf, std::max(-opt_.clip_vf, d));
      pass = d == dc;
      pred = old_v_[j] + dc;
    }
    const float err = pred - ret_[j];
    vloss += static_cast<double>(err) * err;
    gv_(0, j) = pass ? opt_.vf_coef * 2.0f * err * inv_n : 0.0f;
  }
  s->value_loss += vloss / dn;
  ac.vf().zero_grad();
  ac.vf().backward(gv_);
  return total + opt_.vf_coef * vloss / dn;
}

double PpoUpdater::loss(ActorCritic& ac, const RolloutBuffer& buf, const uint32_t* idx, size_t n,
                        const KlPenalty& kl, nn::Vector* grad, PpoStats* stats) {
  if (!ac.discrete()) log_std_grad_ = nn::Vector::Zero(ac.log_std().size());
  else log_std_grad_.resize(0);
  PpoStats local;
  double akl = 0;
  const double l = minibatch(ac, buf, idx, n, kl, stats ? stats : &local, &akl);
  if (grad) ac.get_grads(log_std_grad_, grad);
  return l;
}

PpoStats PpoUpdater::update(ActorCritic& ac, const RolloutBuffer& buf, float lr, Rng& rng,
                            const KlPenalty& kl) {
  const size_t total = buf.size();
  if (total == 0 || buf.advantage.size() != total || buf.ret.size() != total)
    fail(LFD_E_STATE, "PPO update: the rollout buffer is empty or has no advantages");
  if (adam_.size() != ac.num_params())
    fail(LFD_E_DIMENSION, "PPO update: optimizer for %zu parameters, policy has %zu",
         adam_.size(), ac.num_params());
  adam_.set_lr(lr);
  if (!ac.discrete()) log_std_grad_ = nn::Vector::Zero(ac.log_std().size());
  else log_std_grad_.resize(0);
  PpoStats s;
  perm_.resize(total);
  for (uint32_t e = 0; e < opt_.epochs && !s.early_stop; ++e) {
    std::iota(perm_.begin(), perm_.end(), 0u);
    rng.shuffle(perm_);
    ++s.epochs_done;
    for (size_t b = 0; b < total; b += opt_.minibatch) {
      const size_t n = std::min<size_t>(opt_.minibatch, total - b);
      double akl = 0;
      minibatch(ac, buf, perm_.data() + b, n, kl, &s, &akl);
      ++s.minibatches;
      const bool dist = coll_ != nullptr && coll_->distributed();
      if (dist) {
        ac.get_grads(log_std_grad_, &grads_);
        const size_t p = static_cast<size_t>(grads_.size());
        reduce_.assign(grads_.data(), grads_.data() + p);
        reduce_.push_back(static_cast<float>(akl));
        coll_->sum(reduce_.data(), reduce_.size(), "ppo gradients");
        const float inv = 1.0f / static_cast<float>(coll_->size());
        for (size_t i = 0; i < p; ++i) grads_[static_cast<Eigen::Index>(i)] = reduce_[i] * inv;
        akl = static_cast<double>(reduce_[p] * inv);
      }
      if (opt_.target_kl > 0.0f && akl > 1.5 * opt_.target_kl) {
        s.early_stop = true;
        break;
      }
      ac.get_params(&params_);
      if (!dist) ac.get_grads(log_std_grad_, &grads_);
      adam_.step(params_, grads_);
      ac.set_params(params_);
    }
  }
  const double m = static_cast<double>(std::max<uint64_t>(1, s.minibatches));
  s.policy_loss /= m;
  s.value_loss /= m;
  s.entropy /= m;
  s.approx_kl /= m;
  s.clip_fraction /= m;
  s.kl_ref /= m;
  return s;
}

}  // namespace lfd::rl
