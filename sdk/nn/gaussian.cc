#include "nn/gaussian.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "nn/losses.h"

namespace lfd::nn {
namespace {

constexpr float kHalfLog2Pi = 0.91893853320467274f;  // log(2 pi) / 2
constexpr float kSquashEps = 1e-6f;

void check_same(const Matrix& a, const Matrix& b, const char* what, const char* na,
                const char* nb) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    fail(LFD_E_DIMENSION, "%s: %s is %ldx%ld but %s is %ldx%ld", what, na,
         static_cast<long>(a.rows()), static_cast<long>(a.cols()), nb,
         static_cast<long>(b.rows()), static_cast<long>(b.cols()));
}

void check_params(const GaussianParams& p, const char* what) {
  check_same(p.mean, p.log_std, what, "mean", "log_std");
  if (p.mean.rows() == 0 || p.mean.cols() == 0)
    fail(LFD_E_DIMENSION, "%s: empty Gaussian parameters (%ldx%ld)", what,
         static_cast<long>(p.mean.rows()), static_cast<long>(p.mean.cols()));
}

// u = atanh(clip(a)) and the squash correction sum_d log(1 - a^2 + eps) per sample.
Matrix unsquash(const Matrix& a, RowVector* correction) {
  const Eigen::ArrayXXf ac = a.array().max(-1.0f + kSquashEps).min(1.0f - kSquashEps);
  if (correction) *correction = (1.0f - ac.square() + kSquashEps).log().colwise().sum().matrix();
  return (0.5f * ((1.0f + ac) / (1.0f - ac)).log()).matrix();
}

}  // namespace

void gaussian_params(const GaussianSpec& s, const Matrix& out, const Vector* free_log_std,
                     GaussianParams* p) {
  if (s.act_dim == 0) fail(LFD_E_INVALID_ARGUMENT, "gaussian_params: act_dim is 0");
  if (!(s.log_std_min <= s.log_std_max))
    fail(LFD_E_INVALID_ARGUMENT, "gaussian_params: log_std_min %g > log_std_max %g",
         static_cast<double>(s.log_std_min), static_cast<double>(s.log_std_max));
  if (out.rows() != s.net_output_dim())
    fail(LFD_E_DIMENSION, "gaussian_params: network output has %ld rows, expected %u",
         static_cast<long>(out.rows()), s.net_output_dim());
  const Eigen::Index a = s.act_dim, b = out.cols();
  p->mean = out.topRows(a);
  if (s.state_dependent_std && s.tanh_log_std) {
    const float half = 0.5f * (s.log_std_max - s.log_std_min);
    p->log_std = (s.log_std_min + half * (out.bottomRows(a).array().tanh() + 1.0f)).matrix();
  } else if (s.state_dependent_std) {
    p->log_std = out.bottomRows(a).cwiseMax(s.log_std_min).cwiseMin(s.log_std_max);
  } else {
    if (!free_log_std || free_log_std->size() != a)
      fail(LFD_E_DIMENSION, "gaussian_params: free log_std has %ld entries, expected %ld",
           free_log_std ? static_cast<long>(free_log_std->size()) : 0L, static_cast<long>(a));
    p->log_std = free_log_std->cwiseMax(s.log_std_min).cwiseMin(s.log_std_max).replicate(1, b);
  }
}

void gaussian_backward(const GaussianSpec& s, const Matrix& out, const Vector* free_log_std,
                       const GaussianParams& grad, Matrix* grad_out, Vector* grad_free_log_std) {
  const Eigen::Index a = s.act_dim, b = out.cols();
  if (grad.mean.rows() != a || grad.mean.cols() != b || grad.log_std.rows() != a ||
      grad.log_std.cols() != b || out.rows() != s.net_output_dim())
    fail(LFD_E_DIMENSION, "gaussian_backward: gradients are %ldx%ld for an output of %ldx%ld",
         static_cast<long>(grad.mean.rows()), static_cast<long>(grad.mean.cols()),
         static_cast<long>(out.rows()), static_cast<long>(out.cols()));
  const float lo = s.log_std_min, hi = s.log_std_max;
  if (s.state_dependent_std) {
    if (grad_out) {
      grad_out->resize(2 * a, b);
      grad_out->topRows(a) = grad.mean;
      const auto raw = out.bottomRows(a).array();
      if (s.tanh_log_std) {
        const float half = 0.5f * (hi - lo);
        grad_out->bottomRows(a) = (grad.log_std.array() * half * (1.0f - raw.tanh().square())).matrix();
      } else {
        grad_out->bottomRows(a) =
            ((raw >= lo) && (raw <= hi)).select(grad.log_std.array(), 0.0f).matrix();
      }
    }
    if (grad_free_log_std) grad_free_log_std->resize(0);
    return;
  }
  if (!free_log_std || free_log_std->size() != a)
    fail(LFD_E_DIMENSION, "gaussian_backward: free log_std has %ld entries, expected %ld",
         free_log_std ? static_cast<long>(free_log_std->size()) : 0L, static_cast<long>(a));
  if (grad_out) *grad_out = grad.mean;
  if (grad_free_log_std) {
    const Vector sum = grad.log_std.rowwise().sum();
    const auto raw = free_log_std->array();
    *grad_free_log_std = ((raw >= lo) && (raw <= hi)).select(sum.array(), 0.0f).matrix();
  }
}

RowVector gaussian_log_prob_u(const GaussianParams& p, const Matrix& u, bool tanh_squash) {
  check_params(p, "gaussian_log_prob");
  check_same(u, p.mean, "gaussian_log_prob", "actions", "mean");
  const Eigen::ArrayXXf z = (u - p.mean).array() * (-p.log_std.array()).exp();
  RowVector lp = -(0.5f * z.square() + p.log_std.array() + kHalfLog2Pi).colwise().sum().matrix();
  if (tanh_squash)
    lp -= (1.0f - u.array().tanh().square() + kSquashEps).log().colwise().sum().matrix();
  return lp;
}

RowVector gaussian_log_prob(const GaussianParams& p, const Matrix& actions, bool tanh_squash) {
  check_params(p, "gaussian_log_prob");
  check_same(actions, p.mean, "gaussian_log_prob", "actions", "mean");
  if (!tanh_squash) return gaussian_log_prob_u(p, actions, false);
  RowVector corr;
  const Matrix u = unsquash(actions, &corr);
  return gaussian_log_prob_u(p, u, false) - corr;
}

void gaussian_log_prob_backward(const GaussianParams& p, const Matrix& actions, bool tanh_squash,
                                const RowVector& dlogp, GaussianParams* grad) {
  check_params(p, "gaussian_log_prob_backward");
  check_same(actions, p.mean, "gaussian_log_prob_backward", "actions", "mean");
  if (dlogp.size() != p.mean.cols())
    fail(LFD_E_DIMENSION, "gaussian_log_prob_backward: %ld upstream gradients for a batch of %ld",
         static_cast<long>(dlogp.size()), static_cast<long>(p.mean.cols()));
  const Matrix u = tanh_squash ? unsquash(actions, nullptr) : actions;
  const Eigen::ArrayXXf inv_std = (-p.log_std.array()).exp();
  const Eigen::ArrayXXf z = (u - p.mean).array() * inv_std;
  // d logp / d mean = z / std ; d logp / d log_std = z^2 - 1.
  grad->mean = ((z * inv_std).rowwise() * dlogp.array()).matrix();
  grad->log_std = ((z.square() - 1.0f).rowwise() * dlogp.array()).matrix();
}

RowVector gaussian_entropy(const GaussianParams& p) {
  check_params(p, "gaussian_entropy");
  return (p.log_std.array() + (0.5f + kHalfLog2Pi)).colwise().sum().matrix();
}

float gaussian_nll(const GaussianParams& p, const Matrix& actions, bool tanh_squash,
                   const Vector* w, float entropy_coef, GaussianParams* grad,
                   GaussianStats* stats) {
  check_params(p, "gaussian_nll");
  check_same(actions, p.mean, "gaussian_nll", "actions", "mean");
  const RowVector s = sample_scale(w, p.mean.cols(), "gaussian_nll");
  RowVector corr;
  const Matrix u = tanh_squash ? unsquash(actions, &corr) : actions;
  const Eigen::ArrayXXf inv_std = (-p.log_std.array()).exp();
  const Eigen::ArrayXXf z = (u - p.mean).array() * inv_std;
  RowVector nll = (0.5f * z.square() + p.log_std.array() + kHalfLog2Pi).colwise().sum().matrix();
  if (tanh_squash) nll += corr;
  const RowVector ent = gaussian_entropy(p);
  const float mean_nll = nll.cwiseProduct(s).sum();
  const float mean_ent = ent.cwiseProduct(s).sum();
  if (stats) {
    stats->nll = mean_nll;
    stats->entropy = mean_ent;
  }
  if (grad) {
    // d nll / d mean = -z / std ; d nll / d log_std = 1 - z^2 ; d H / d log_std = 1.
    grad->mean = ((-z * inv_std).rowwise() * s.array()).matrix();
    grad->log_std = ((1.0f - entropy_coef - z.square()).rowwise() * s.array()).matrix();
  }
  return mean_nll - entropy_coef * mean_ent;
}

float gaussian_nll_loss(const GaussianSpec& spec, const Matrix& out, const Vector* free_log_std,
                        const Matrix& actions, const Vector* w, float entropy_coef,
                        Matrix* grad_out, Vector* grad_free_log_std, GaussianStats* stats) {
  GaussianParams p;
  gaussian_params(spec, out, free_log_std, &p);
  const bool want_grad = grad_out || grad_free_log_std;
  GaussianParams g;
  const float loss =
      gaussian_nll(p, actions, spec.tanh_squash, w, entropy_coef, want_grad ? &g : nullptr, stats);
  if (want_grad) gaussian_backward(spec, out, free_log_std, g, grad_out, grad_free_log_std);
  return loss;
}

RowVector gaussian_kl_per_sample(const GaussianParams& p, const GaussianParams& q) {
  check_params(p, "gaussian_kl");
  check_params(q, "gaussian_kl");
  check_same(p.mean, q.mean, "gaussian_kl", "p", "q");
  const Eigen::ArrayXXf inv_var_q = (-2.0f * q.log_std.array()).exp();
  const Eigen::ArrayXXf var_p = (2.0f * p.log_std.array()).exp();
  const Eigen::ArrayXXf d = (p.mean - q.mean).array();
  return (q.log_std.array() - p.log_std.array() + 0.5f * (var_p + d.square()) * inv_var_q - 0.5f)
      .colwise()
      .sum()
      .matrix();
}

float gaussian_kl(const GaussianParams& p, const GaussianParams& q, const Vector* w,
                  GaussianParams* grad_q, GaussianParams* grad_p) {
  const RowVector kl = gaussian_kl_per_sample(p, q);
  const RowVector s = sample_scale(w, p.mean.cols(), "gaussian_kl");
  if (grad_q || grad_p) {
    const Eigen::ArrayXXf inv_var_q = (-2.0f * q.log_std.array()).exp();
    const Eigen::ArrayXXf var_p = (2.0f * p.log_std.array()).exp();
    const Eigen::ArrayXXf d = (p.mean - q.mean).array();  // mp - mq
    if (grad_q) {
      grad_q->mean = ((-d * inv_var_q).rowwise() * s.array()).matrix();
      grad_q->log_std =
          ((1.0f - (var_p + d.square()) * inv_var_q).rowwise() * s.array()).matrix();
    }
    if (grad_p) {
      grad_p->mean = ((d * inv_var_q).rowwise() * s.array()).matrix();
      grad_p->log_std = ((var_p * inv_var_q - 1.0f).rowwise() * s.array()).matrix();
    }
  }
  return kl.cwiseProduct(s).sum();
}

void gaussian_sample(const GaussianParams& p, bool tanh_squash, Rng& rng, Matrix* actions,
                     Matrix* pre_tanh) {
  check_params(p, "gaussian_sample");
  Matrix u(p.mean.rows(), p.mean.cols());
  for (Eigen::Index j = 0; j < u.cols(); ++j)
    for (Eigen::Index i = 0; i < u.rows(); ++i)
      u(i, j) = p.mean(i, j) + std::exp(p.log_std(i, j)) * static_cast<float>(rng.normal());
  *actions = tanh_squash ? Matrix(u.array().tanh().matrix()) : u;
  if (pre_tanh) *pre_tanh = std::move(u);
}

void gaussian_mode(const GaussianParams& p, bool tanh_squash, Matrix* actions) {
  check_params(p, "gaussian_mode");
  *actions = tanh_squash ? Matrix(p.mean.array().tanh().matrix()) : p.mean;
}

void gaussian_rsample(const GaussianParams& p, const Matrix& eps, bool tanh_squash,
                      Matrix* actions, RowVector* log_prob) {
  check_params(p, "gaussian_rsample");
  check_same(eps, p.mean, "gaussian_rsample", "eps", "mean");
  const Eigen::ArrayXXf u = p.mean.array() + p.log_std.array().exp() * eps.array();
  RowVector lp = -(0.5f * eps.array().square() + p.log_std.array() + kHalfLog2Pi)
                      .colwise()
                      .sum()
                      .matrix();
  if (tanh_squash) {
    // log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), softplus(x) = max(x,0) + log1p(e^-|x|).
    const Eigen::ArrayXXf m2u = -2.0f * u;
    const Eigen::ArrayXXf softplus = m2u.max(0.0f) + (-m2u.abs()).exp().log1p();
    lp -= (2.0f * (std::log(2.0f) - u - softplus)).colwise().sum().matrix();
    *actions = u.tanh().matrix();
  } else {
    *actions = u.matrix();
  }
  *log_prob = std::move(lp);
}

void gaussian_rsample_backward(const GaussianParams& p, const Matrix& eps, bool tanh_squash,
                               const Matrix& actions, const Matrix& dactions,
                               const RowVector& dlog_prob, GaussianParams* grad) {
  check_params(p, "gaussian_rsample_backward");
  check_same(eps, p.mean, "gaussian_rsample_backward", "eps", "mean");
  check_same(dactions, p.mean, "gaussian_rsample_backward", "dactions", "mean");
  if (dlog_prob.size() != p.mean.cols())
    fail(LFD_E_DIMENSION, "gaussian_rsample_backward: %ld upstream gradients for a batch of %ld",
         static_cast<long>(dlog_prob.size()), static_cast<long>(p.mean.cols()));
  // log p = sum[-eps^2/2 - log_std - log(2 pi)/2] - sum log(1 - tanh(u)^2), eps fixed:
  // d log p / du = 2 tanh(u) (squashed), d u / d mean = 1, d u / d log_std = std * eps,
  // and log p has a direct -1 per log_std.
  Eigen::ArrayXXf du = dactions.array();
  if (tanh_squash) {
    const Eigen::ArrayXXf a = actions.array();
    du = du * (1.0f - a.square()) + (2.0f * a).rowwise() * dlog_prob.array();
  }
  grad->mean = du.matrix();
  grad->log_std = (du * p.log_std.array().exp() * eps.array()).matrix();
  grad->log_std.array().rowwise() -= dlog_prob.array();
}

}  // namespace lfd::nn
