#include "nn/categorical.h"

#include <cmath>

#include "core/error.h"
#include "nn/losses.h"

namespace lfd::nn {
namespace {

void check_logits(const Matrix& z, const char* what) {
  if (z.rows() == 0 || z.cols() == 0)
    fail(LFD_E_DIMENSION, "%s: logits are %ldx%ld, expected at least 1x1", what,
         static_cast<long>(z.rows()), static_cast<long>(z.cols()));
}

void check_labels(const Matrix& z, const std::vector<int32_t>& labels, const char* what) {
  if (static_cast<Eigen::Index>(labels.size()) != z.cols())
    fail(LFD_E_DIMENSION, "%s: %zu labels for a batch of %ld", what, labels.size(),
         static_cast<long>(z.cols()));
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] < 0 || labels[i] >= z.rows())
      fail(LFD_E_INVALID_ARGUMENT, "%s: label %zu is %d, expected in [0, %ld)", what, i,
           labels[i], static_cast<long>(z.rows()));
}

}  // namespace

void log_softmax(const Matrix& logits, Matrix* log_probs) {
  check_logits(logits, "log_softmax");
  log_probs->resize(logits.rows(), logits.cols());
  for (Eigen::Index j = 0; j < logits.cols(); ++j) {
    const auto c = logits.col(j);
    const float mx = c.maxCoeff();
    const float lse = std::log((c.array() - mx).exp().sum());
    log_probs->col(j) = (c.array() - (mx + lse)).matrix();
  }
}

void softmax(const Matrix& logits, Matrix* probs) {
  check_logits(logits, "softmax");
  probs->resize(logits.rows(), logits.cols());
  for (Eigen::Index j = 0; j < logits.cols(); ++j) {
    const auto c = logits.col(j);
    auto out = probs->col(j);
    out = (c.array() - c.maxCoeff()).exp().matrix();
    out /= out.sum();
  }
}

RowVector categorical_entropy(const Matrix& logits) {
  Matrix lp;
  log_softmax(logits, &lp);
  return -(lp.array().exp() * lp.array()).colwise().sum().matrix();
}

float categorical_xent(const Matrix& logits, const std::vector<int32_t>& labels, const Vector* w,
                       float entropy_coef, Matrix* grad, CategoricalStats* stats) {
  check_logits(logits, "categorical_xent");
  check_labels(logits, labels, "categorical_xent");
  const RowVector s = sample_scale(w, logits.cols(), "categorical_xent");
  Matrix lp;
  log_softmax(logits, &lp);
  const Eigen::ArrayXXf p = lp.array().exp();
  const RowVector ent = -(p * lp.array()).colwise().sum().matrix();
  float xent = 0.0f;
  for (Eigen::Index j = 0; j < logits.cols(); ++j) xent -= s(j) * lp(labels[j], j);
  const float mean_ent = ent.cwiseProduct(s).sum();
  if (stats) {
    stats->xent = xent;
    stats->entropy = mean_ent;
  }
  if (grad) {
    // (p - onehot) + entropy_coef * p (log p + H), times s.
    *grad = (p + entropy_coef * p * (lp.array().rowwise() + ent.array())).matrix();
    for (Eigen::Index j = 0; j < logits.cols(); ++j) (*grad)(labels[j], j) -= 1.0f;
    grad->array().rowwise() *= s.array();
  }
  return xent - entropy_coef * mean_ent;
}

RowVector categorical_log_prob(const Matrix& logits, const std::vector<int32_t>& actions) {
  check_logits(logits, "categorical_log_prob");
  check_labels(logits, actions, "categorical_log_prob");
  Matrix lp;
  log_softmax(logits, &lp);
  RowVector out(logits.cols());
  for (Eigen::Index j = 0; j < logits.cols(); ++j) out(j) = lp(actions[j], j);
  return out;
}

void categorical_log_prob_backward(const Matrix& logits, const std::vector<int32_t>& actions,
                                   const RowVector& dlogp, Matrix* grad) {
  check_logits(logits, "categorical_log_prob_backward");
  check_labels(logits, actions, "categorical_log_prob_backward");
  if (dlogp.size() != logits.cols())
    fail(LFD_E_DIMENSION,
         "categorical_log_prob_backward: %ld upstream gradients for a batch of %ld",
         static_cast<long>(dlogp.size()), static_cast<long>(logits.cols()));
  softmax(logits, grad);
  *grad = -*grad;
  for (Eigen::Index j = 0; j < logits.cols(); ++j) (*grad)(actions[j], j) += 1.0f;
  grad->array().rowwise() *= dlogp.array();
}

RowVector categorical_kl_per_sample(const Matrix& p_logits, const Matrix& q_logits) {
  check_logits(p_logits, "categorical_kl");
  if (p_logits.rows() != q_logits.rows() || p_logits.cols() != q_logits.cols())
    fail(LFD_E_DIMENSION, "categorical_kl: p logits are %ldx%ld but q logits are %ldx%ld",
         static_cast<long>(p_logits.rows()), static_cast<long>(p_logits.cols()),
         static_cast<long>(q_logits.rows()), static_cast<long>(q_logits.cols()));
  Matrix lp, lq;
  log_softmax(p_logits, &lp);
  log_softmax(q_logits, &lq);
  return (lp.array().exp() * (lp - lq).array()).colwise().sum().matrix();
}

float categorical_kl(const Matrix& p_logits, const Matrix& q_logits, const Vector* w,
                     Matrix* grad_q, Matrix* grad_p) {
  const RowVector kl = categorical_kl_per_sample(p_logits, q_logits);
  const RowVector s = sample_scale(w, p_logits.cols(), "categorical_kl");
  if (grad_q || grad_p) {
    Matrix lp, lq;
    log_softmax(p_logits, &lp);
    log_softmax(q_logits, &lq);
    const Eigen::ArrayXXf p = lp.array().exp();
    if (grad_q) *grad_q = ((lq.array().exp() - p).rowwise() * s.array()).matrix();
    if (grad_p)
      *grad_p = ((p * ((lp - lq).array().rowwise() - kl.array())).rowwise() * s.array()).matrix();
  }
  return kl.cwiseProduct(s).sum();
}

void categorical_sample(const Matrix& logits, Rng& rng, std::vector<int32_t>* actions) {
  Matrix p;
  softmax(logits, &p);
  actions->resize(static_cast<size_t>(logits.cols()));
  for (Eigen::Index j = 0; j < p.cols(); ++j) {
    const float u = static_cast<float>(rng.uniform());
    float acc = 0.0f;
    int32_t k = static_cast<int32_t>(p.rows()) - 1;  // rounding leftovers go to the last
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      acc += p(i, j);
      if (u < acc) {
        k = static_cast<int32_t>(i);
        break;
      }
    }
    (*actions)[static_cast<size_t>(j)] = k;
  }
}

void categorical_mode(const Matrix& logits, std::vector<int32_t>* actions) {
  check_logits(logits, "categorical_mode");
  actions->resize(static_cast<size_t>(logits.cols()));
  for (Eigen::Index j = 0; j < logits.cols(); ++j) {
    Eigen::Index k = 0;
    logits.col(j).maxCoeff(&k);
    (*actions)[static_cast<size_t>(j)] = static_cast<int32_t>(k);
  }
}

}  // namespace lfd::nn
