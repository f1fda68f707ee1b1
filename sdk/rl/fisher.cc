#include "rl/fisher.h"

#include <cmath>

#include "core/error.h"
#include "nn/categorical.h"
#include "nn/kernels.h"

namespace lfd::rl {
namespace {

using nn::Matrix;
using nn::RowVector;
using nn::Vector;

bool has_free_log_std(const PolicyHead& h) {
  return !h.categorical && !h.gaussian.state_dependent_std;
}

void check_obs(const PolicyRef& p, const Matrix& obs, const char* what) {
  if (obs.rows() != p.net->input_dim() || obs.cols() == 0)
    fail(LFD_E_DIMENSION, "%s: observations are %ldx%ld, expected %u rows and >= 1 column", what,
         static_cast<long>(obs.rows()), static_cast<long>(obs.cols()), p.net->input_dim());
}

// theta-gradient from a gradient w.r.t. the network output (and free log-std).
// Overwrites net->grads().
Vector assemble_grad(const PolicyRef& p, const Matrix& grad_out, const Vector* grad_log_std) {
  p.net->zero_grad();
  p.net->backward(grad_out);
  const Eigen::Index n_net = static_cast<Eigen::Index>(p.net->num_params());
  Vector g(static_cast<Eigen::Index>(policy_num_params(p)));
  g.head(n_net) = p.net->grads();
  if (grad_log_std) g.tail(grad_log_std->size()) = *grad_log_std;
  return g;
}

// Mean of a 1 x B row accumulated in double (the batch may be large).
double row_mean(const RowVector& r) {
  double s = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) s += static_cast<double>(r(i));
  return s / static_cast<double>(r.size());
}

}  // namespace

void check_policy(const PolicyRef& p, const char* what) {
  if (!p.net || p.net->empty()) fail(LFD_E_INVALID_ARGUMENT, "%s: the policy has no network", what);
  if (p.head.categorical) {
    if (p.log_std)
      fail(LFD_E_INVALID_ARGUMENT, "%s: a categorical head takes no log_std vector", what);
    return;
  }
  const nn::GaussianSpec& s = p.head.gaussian;
  if (s.act_dim == 0) fail(LFD_E_INVALID_ARGUMENT, "%s: Gaussian head with act_dim 0", what);
  if (p.net->output_dim() != s.net_output_dim())
    fail(LFD_E_DIMENSION, "%s: the network outputs %u rows, the Gaussian head needs %u", what,
         p.net->output_dim(), s.net_output_dim());
  if (s.state_dependent_std) {
    if (p.log_std)
      fail(LFD_E_INVALID_ARGUMENT, "%s: a state-dependent std takes no free log_std vector", what);
  } else if (!p.log_std || p.log_std->size() != static_cast<Eigen::Index>(s.act_dim)) {
    fail(LFD_E_DIMENSION, "%s: the free log_std vector has %ld entries, expected %u", what,
         p.log_std ? static_cast<long>(p.log_std->size()) : 0L, s.act_dim);
  }
}

size_t policy_num_params(const PolicyRef& p) {
  return p.net->num_params() + (p.log_std ? static_cast<size_t>(p.log_std->size()) : 0);
}

Vector policy_get_params(const PolicyRef& p) {
  check_policy(p, "policy_get_params");
  Vector theta(static_cast<Eigen::Index>(policy_num_params(p)));
  const Eigen::Index n_net = static_cast<Eigen::Index>(p.net->num_params());
  theta.head(n_net) = p.net->params();
  if (p.log_std) theta.tail(p.log_std->size()) = *p.log_std;
  return theta;
}

void policy_set_params(const PolicyRef& p, const Vector& theta) {
  check_policy(p, "policy_set_params");
  if (theta.size() != static_cast<Eigen::Index>(policy_num_params(p)))
    fail(LFD_E_DIMENSION, "policy_set_params: theta has %ld values, expected %zu",
         static_cast<long>(theta.size()), policy_num_params(p));
  const Eigen::Index n_net = static_cast<Eigen::Index>(p.net->num_params());
  p.net->params() = theta.head(n_net);
  if (p.log_std) *p.log_std = theta.tail(p.log_std->size());
}

PolicyDist policy_distribution(const PolicyRef& p, const Matrix& obs) {
  check_policy(p, "policy_distribution");
  check_obs(p, obs, "policy_distribution");
  PolicyDist d;
  Matrix out;
  p.net->infer_batch(obs, out);
  if (p.head.categorical) {
    d.logits = std::move(out);
  } else {
    nn::gaussian_params(p.head.gaussian, out, p.log_std, &d.gaussian);
  }
  return d;
}

RowVector policy_log_prob(const PolicyRef& p, const SurrogateBatch& b) {
  const PolicyDist d = policy_distribution(p, b.obs);
  if (p.head.categorical) return nn::categorical_log_prob(d.logits, b.discrete_actions);
  return nn::gaussian_log_prob(d.gaussian, b.actions, p.head.gaussian.tanh_squash);
}

double policy_mean_kl(const PolicyRef& p, const Matrix& obs, const PolicyDist& old, Vector* grad) {
  check_policy(p, "policy_mean_kl");
  check_obs(p, obs, "policy_mean_kl");
  if (!grad) {
    const PolicyDist q = policy_distribution(p, obs);
    if (p.head.categorical) return row_mean(nn::categorical_kl_per_sample(old.logits, q.logits));
    if (old.gaussian.mean.cols() != obs.cols())
      fail(LFD_E_DIMENSION, "policy_mean_kl: old distribution has %ld samples, obs has %ld",
           static_cast<long>(old.gaussian.mean.cols()), static_cast<long>(obs.cols()));
    return row_mean(nn::gaussian_kl_per_sample(old.gaussian, q.gaussian));
  }
  const Matrix& out = p.net->forward(obs);
  if (p.head.categorical) {
    Matrix gq;
    const float kl = nn::categorical_kl(old.logits, out, nullptr, &gq);
    *grad = assemble_grad(p, gq, nullptr);
    return kl;
  }
  const nn::GaussianSpec& s = p.head.gaussian;
  nn::GaussianParams q, gq;
  nn::gaussian_params(s, out, p.log_std, &q);
  const float kl = nn::gaussian_kl(old.gaussian, q, nullptr, &gq);
  Matrix gout;
  Vector gls;
  nn::gaussian_backward(s, out, p.log_std, gq, &gout, p.log_std ? &gls : nullptr);
  *grad = assemble_grad(p, gout, p.log_std ? &gls : nullptr);
  return kl;
}

double policy_surrogate(const PolicyRef& p, const SurrogateBatch& b, Vector* grad) {
  check_policy(p, "policy_surrogate");
  check_obs(p, b.obs, "policy_surrogate");
  const Eigen::Index n = b.obs.cols();
  if (b.old_log_prob.size() != n || b.advantages.size() != n)
    fail(LFD_E_DIMENSION,
         "policy_surrogate: %ld old log-probs and %ld advantages for %ld "
         "observations",
         static_cast<long>(b.old_log_prob.size()), static_cast<long>(b.advantages.size()),
         static_cast<long>(n));
  Matrix inferred;
  if (!grad) p.net->infer_batch(b.obs, inferred);
  const Matrix& out = grad ? p.net->forward(b.obs) : inferred;
  nn::GaussianParams q;
  RowVector logp;
  if (p.head.categorical) {
    logp = nn::categorical_log_prob(out, b.discrete_actions);
  } else {
    nn::gaussian_params(p.head.gaussian, out, p.log_std, &q);
    logp = nn::gaussian_log_prob(q, b.actions, p.head.gaussian.tanh_squash);
  }
  const RowVector ratio = (logp - b.old_log_prob).array().exp().matrix();
  const RowVector weighted = b.advantages.cwiseProduct(ratio);
  const double value = row_mean(weighted);
  if (grad) {
    const RowVector dlogp = weighted / static_cast<float>(n);
    if (p.head.categorical) {
      Matrix gout;
      nn::categorical_log_prob_backward(out, b.discrete_actions, dlogp, &gout);
      *grad = assemble_grad(p, gout, nullptr);
    } else {
      nn::GaussianParams gq;
      nn::gaussian_log_prob_backward(q, b.actions, p.head.gaussian.tanh_squash, dlogp, &gq);
      Matrix gout;
      Vector gls;
      nn::gaussian_backward(p.head.gaussian, out, p.log_std, gq, &gout, p.log_std ? &gls : nullptr);
      *grad = assemble_grad(p, gout, p.log_std ? &gls : nullptr);
    }
  }
  return value;
}

FisherVectorProduct::FisherVectorProduct(const PolicyRef& policy, const Matrix& obs,
                                         float damping) {
  check_policy(policy, "FisherVectorProduct");
  check_obs(policy, obs, "FisherVectorProduct");
  if (!(damping >= 0.0f) || !std::isfinite(damping))
    fail(LFD_E_INVALID_ARGUMENT, "FisherVectorProduct: damping is %g, expected finite >= 0",
         static_cast<double>(damping));
  net_ = *policy.net;
  head_ = policy.head;
  free_log_std_ = has_free_log_std(head_);
  if (free_log_std_) log_std_ = *policy.log_std;
  num_params_ = policy_num_params(policy);
  damping_ = damping;
  obs_ = obs;
  out_ = net_.forward(obs_);  // the copy's cache serves every J^T u below

  // The primal values the tangent pass needs, per layer (same maths as Mlp).
  const auto& layers = net_.layers();
  const Eigen::Index bsz = obs.cols();
  act_.resize(layers.size());
  zhat_.resize(layers.size());
  rstd_.resize(layers.size());
  const float* prm = net_.params().data();
  for (size_t k = 0; k < layers.size(); ++k) {
    const nn::Mlp::Layer& l = layers[k];
    const Matrix& in = k == 0 ? obs_ : act_[k - 1];
    Matrix z = net_.weight(k) * in;
    z.colwise() += net_.bias(k);
    if (l.layer_norm) {
      const Eigen::Map<const Vector> gain(prm + l.gain, l.out), beta(prm + l.beta, l.out);
      const float inv_n = 1.0f / static_cast<float>(l.out);
      zhat_[k].resize(l.out, bsz);
      rstd_[k].resize(bsz);
      for (Eigen::Index j = 0; j < bsz; ++j) {
        auto c = z.col(j);
        c.array() -= c.sum() * inv_n;
        const float r = 1.0f / std::sqrt(c.squaredNorm() * inv_n + 1e-5f);
        zhat_[k].col(j) = r * c;
        rstd_[k](j) = r;
        c = zhat_[k].col(j).cwiseProduct(gain) + beta;
      }
    }
    switch (l.activation) {
      case Activation::kTanh:
        z = z.array().tanh().matrix();
        break;
      case Activation::kRelu:
        z = z.cwiseMax(0.0f);
        break;
      case Activation::kIdentity:
        break;
    }
    act_[k] = std::move(z);
  }

  if (head_.categorical) {
    old_.logits = out_;
  } else {
    const nn::GaussianSpec& s = head_.gaussian;
    nn::gaussian_params(s, out_, free_log_std_ ? &log_std_ : nullptr, &old_.gaussian);
    // Fisher of N(mean, exp(log_std)^2) in (mean, log_std): diag(1/sigma^2, 2).
    fisher_weight_ = (-2.0f * old_.gaussian.log_std.array()).exp().matrix();
    if (free_log_std_) {
      const auto raw = log_std_.array();
      log_std_mask_ = ((raw >= s.log_std_min) && (raw <= s.log_std_max))
                          .select(Eigen::ArrayXf::Ones(raw.size()), 0.0f)
                          .matrix();
    }
  }
}

PolicyDist FisherVectorProduct::jvp(const Vector& v) const {
  if (v.size() != static_cast<Eigen::Index>(num_params_))
    fail(LFD_E_DIMENSION, "FisherVectorProduct: v has %ld values, expected %zu",
         static_cast<long>(v.size()), num_params_);
  const auto& layers = net_.layers();
  const float* prm = net_.params().data();
  const float* tv = v.data();
  const nn::internal::Kernels& kern = nn::internal::kernels();
  const Eigen::Index bsz = obs_.cols();
  Matrix da;  // tangent of the previous layer's output (the input has none)
  Matrix wda;
  for (size_t k = 0; k < layers.size(); ++k) {
    const nn::Mlp::Layer& l = layers[k];
    const Matrix& in = k == 0 ? obs_ : act_[k - 1];
    // z = W a + b  =>  dz = dW a + W da + db
    // The two products go through nn's run-time-dispatched kernels (the Mlp's
    // own), which are several times faster than generic-flag Eigen here.
    Matrix dz(l.out, bsz);
    kern.gemm_nn(l.out, bsz, l.in, tv + l.w, in.data(), dz.data());
    if (k > 0) {
      wda.resize(l.out, bsz);
      kern.gemm_nn(l.out, bsz, l.in, prm + l.w, da.data(), wda.data());
      dz += wda;
    }
    dz.colwise() += Eigen::Map<const Vector>(tv + l.b, l.out);
    if (l.layer_norm) {
      // y = g * zhat + beta, zhat = (z - mu) r:
      // dzhat = r (dz - mean(dz) - zhat mean(zhat dz)); dy = dg zhat + g dzhat + dbeta
      const Eigen::Map<const Vector> gain(prm + l.gain, l.out);
      const Eigen::Map<const Vector> dgain(tv + l.gain, l.out), dbeta(tv + l.beta, l.out);
      const Matrix& zh = zhat_[k];
      const float inv_n = 1.0f / static_cast<float>(l.out);
      for (Eigen::Index j = 0; j < dz.cols(); ++j) {
        auto c = dz.col(j);
        const float m1 = c.sum() * inv_n;
        const float m2 = c.dot(zh.col(j)) * inv_n;
        const Vector dzh = rstd_[k](j) * (c.array() - m1 - zh.col(j).array() * m2).matrix();
        c = gain.cwiseProduct(dzh) + dgain.cwiseProduct(zh.col(j)) + dbeta;
      }
    }
    const Matrix& a = act_[k];
    switch (l.activation) {
      case Activation::kTanh:
        dz.array() *= 1.0f - a.array().square();
        break;
      case Activation::kRelu:
        dz = (a.array() > 0.0f).select(dz.array(), 0.0f).matrix();
        break;
      case Activation::kIdentity:
        break;
    }
    da = std::move(dz);
  }
  PolicyDist t;
  if (head_.categorical) {
    t.logits = std::move(da);
    return t;
  }
  const nn::GaussianSpec& s = head_.gaussian;
  const Eigen::Index na = s.act_dim;
  t.gaussian.mean = da.topRows(na);
  if (s.state_dependent_std) {
    const auto raw = out_.bottomRows(na).array();
    t.gaussian.log_std = ((raw >= s.log_std_min) && (raw <= s.log_std_max))
                             .select(da.bottomRows(na).array(), 0.0f)
                             .matrix();
  } else {
    const Vector dls = v.tail(na).cwiseProduct(log_std_mask_);
    t.gaussian.log_std = dls.replicate(1, bsz);
  }
  return t;
}

Vector FisherVectorProduct::fisher(const Vector& v) {
  const PolicyDist t = jvp(v);
  const float inv_b = 1.0f / static_cast<float>(obs_.cols());
  Matrix gout;
  Vector gls;
  if (head_.categorical) {
    // (diag(p) - p p^T) u per sample.
    Matrix p;
    nn::softmax(old_.logits, &p);
    const RowVector pu = p.cwiseProduct(t.logits).colwise().sum();
    gout = (p.cwiseProduct(t.logits) - p * pu.asDiagonal()) * inv_b;
  } else {
    nn::GaussianParams g;
    g.mean = fisher_weight_.cwiseProduct(t.gaussian.mean) * inv_b;
    g.log_std = t.gaussian.log_std * (2.0f * inv_b);
    nn::gaussian_backward(head_.gaussian, out_, free_log_std_ ? &log_std_ : nullptr, g, &gout,
                          free_log_std_ ? &gls : nullptr);
  }
  net_.zero_grad();
  net_.backward(gout);
  Vector fv(static_cast<Eigen::Index>(num_params_));
  const Eigen::Index n_net = static_cast<Eigen::Index>(net_.num_params());
  fv.head(n_net) = net_.grads();
  if (free_log_std_) fv.tail(gls.size()) = gls;
  return fv;
}

Vector FisherVectorProduct::apply(const Vector& v) {
  Vector fv = fisher(v);
  if (damping_ != 0.0f) fv += damping_ * v;
  return fv;
}

}  // namespace lfd::rl
