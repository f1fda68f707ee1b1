#include "nn/losses.h"

#include <cmath>

#include "core/error.h"

namespace lfd::nn {

RowVector sample_scale(const Vector* w, Eigen::Index batch, const char* what) {
  if (batch <= 0) fail(LFD_E_DIMENSION, "%s: the batch is empty, expected >= 1 sample", what);
  if (!w) return RowVector::Constant(batch, 1.0f / static_cast<float>(batch));
  if (w->size() != batch)
    fail(LFD_E_DIMENSION, "%s: %ld sample weights for a batch of %ld", what,
         static_cast<long>(w->size()), static_cast<long>(batch));
  double sum = 0.0;
  for (Eigen::Index i = 0; i < batch; ++i) {
    const float wi = (*w)(i);
    if (!std::isfinite(wi) || wi < 0.0f)
      fail(LFD_E_INVALID_ARGUMENT, "%s: sample weight %ld is %g, expected finite and >= 0",
           what, static_cast<long>(i), static_cast<double>(wi));
    sum += wi;
  }
  if (!(sum > 0.0))
    fail(LFD_E_INVALID_ARGUMENT, "%s: the sample weights sum to 0, expected > 0", what);
  return (w->transpose() * static_cast<float>(1.0 / sum)).eval();
}

double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }

float bce_with_logits(const Matrix& logits, const RowVector& labels, const Vector* w,
                      Matrix* grad) {
  if (logits.rows() != 1 || logits.cols() != labels.size())
    fail(LFD_E_DIMENSION, "bce_with_logits: logits are %ldx%ld, labels 1x%ld (need 1 x B)",
         static_cast<long>(logits.rows()), static_cast<long>(logits.cols()),
         static_cast<long>(labels.size()));
  const RowVector s = sample_scale(w, logits.cols(), "bce_with_logits");
  if (grad) grad->resize(1, logits.cols());
  double loss = 0;
  for (Eigen::Index i = 0; i < logits.cols(); ++i) {
    const double z = logits(0, i), y = labels[i];
    loss += s[i] * (y * softplus(-z) + (1 - y) * softplus(z));
    if (grad) (*grad)(0, i) = static_cast<float>(s[i] * (1.0 / (1.0 + std::exp(-z)) - y));
  }
  return static_cast<float>(loss);
}

float mse_loss(const Matrix& pred, const Matrix& target, const Vector* w, Matrix* grad) {
  if (pred.rows() != target.rows() || pred.cols() != target.cols())
    fail(LFD_E_DIMENSION, "mse_loss: prediction is %ldx%ld but target is %ldx%ld",
         static_cast<long>(pred.rows()), static_cast<long>(pred.cols()),
         static_cast<long>(target.rows()), static_cast<long>(target.cols()));
  if (pred.rows() == 0) fail(LFD_E_DIMENSION, "mse_loss: prediction has 0 rows");
  const float inv_d = 1.0f / static_cast<float>(pred.rows());
  if (!w) {
    // Uniform weights: one pass, no per-sample row.
    const float scale = inv_d / static_cast<float>(pred.cols());
    if (grad) {
      grad->resize(pred.rows(), pred.cols());
      grad->array() = pred.array() - target.array();
      const float loss = grad->squaredNorm() * scale;
      *grad *= 2.0f * scale;
      return loss;
    }
    return (pred - target).squaredNorm() * scale;
  }
  const RowVector s = sample_scale(w, pred.cols(), "mse_loss");
  const Matrix diff = pred - target;
  const float loss = (diff.colwise().squaredNorm().cwiseProduct(s)).sum() * inv_d;
  if (grad) *grad = (diff.array().rowwise() * (s.array() * (2.0f * inv_d))).matrix();
  return loss;
}

float l2_norm_loss(const Matrix& pred, const Matrix& target, const Vector* w, Matrix* grad) {
  if (pred.rows() != target.rows() || pred.cols() != target.cols())
    fail(LFD_E_DIMENSION, "l2_norm_loss: prediction is %ldx%ld but target is %ldx%ld",
         static_cast<long>(pred.rows()), static_cast<long>(pred.cols()),
         static_cast<long>(target.rows()), static_cast<long>(target.cols()));
  if (pred.rows() == 0) fail(LFD_E_DIMENSION, "l2_norm_loss: prediction has 0 rows");
  const RowVector s = sample_scale(w, pred.cols(), "l2_norm_loss");
  if (grad) grad->resize(pred.rows(), pred.cols());
  double loss = 0.0;
  for (Eigen::Index i = 0; i < pred.cols(); ++i) {
    const float n = (pred.col(i) - target.col(i)).norm();
    loss += static_cast<double>(s[i]) * n;
    if (grad) {
      if (n > 0.0f)
        grad->col(i) = (pred.col(i) - target.col(i)) * (s[i] / n);
      else
        grad->col(i).setZero();
    }
  }
  return static_cast<float>(loss);
}

}  // namespace lfd::nn
